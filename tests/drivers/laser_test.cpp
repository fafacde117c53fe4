// The simulated laser measures known walls and low furniture, and passes under high boxes.
#include "drivers/sim/laser.hpp"
#include "drivers/sim/world.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace lookout::sim;

namespace {

// A 4 x 3 m room; a table (0..0.7 m high) and a poster high on the east wall.
World room() {
  return parse_world(
      "walls:\n"
      "  - {id: s, from: [0, 0], to: [4, 0]}\n"
      "  - {id: e, from: [4, 0], to: [4, 3]}\n"
      "  - {id: n, from: [4, 3], to: [0, 3]}\n"
      "  - {id: w, from: [0, 3], to: [0, 0]}\n"
      "furniture:\n"
      "  - {id: table, position: [1.0, 2.5, 0], width: 0.8, depth: 0.4, height: 0.7}\n"
      "  - {id: poster, position: [3.99, 1.0, 1.0], yaw_deg: 180, width: 0.8, depth: 0.01, "
      "height: 0.5}\n"
      "nodes:\n"
      "  - {id: 1, position: [1, 1]}\n"
      "start: {node: 1}\n",
      "/tmp/laser_room.yaml");
}

}  // namespace

TEST(LaserTest, MeasuresKnownWallsWithin1cm) {
  const World w = room();
  LaserOptions o = w.laser;
  o.noise_sigma = 0;
  const LaserScanner laser(w, o);
  ASSERT_EQ(laser.options().beams, 361);
  EXPECT_NEAR(laser.angle_min(), -std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(laser.angle_min() + 360 * laser.angle_increment(), std::numbers::pi / 2, 1e-12);
  const auto r = laser.scan({1, 1, 0});
  EXPECT_NEAR(r[180], 3.0, 0.01);  // straight ahead: east wall (under the poster)
  EXPECT_NEAR(r[0], 1.0, 0.01);    // right: south wall
  // 45 degrees right: the south wall at 1 / sin 45.
  EXPECT_NEAR(r[90], std::sqrt(2.0), 0.01);
  // Left (north): the table's near face at y = 2.1 (width 0.8 along y).
  EXPECT_NEAR(r[360], 1.1, 0.01);
}

TEST(LaserTest, NoiseStaysWithinACentimetreMostly) {
  const World w = room();
  const LaserScanner laser(w, w.laser);
  const auto r = laser.scan({1, 1, std::numbers::pi / 2}, 3);
  // Heading north: straight ahead is the table at 1.1 m, right is the east wall at 3 m.
  EXPECT_NEAR(r[180], 1.1, 0.03);
  EXPECT_NEAR(r[0], 3.0, 0.03);
  const auto again = laser.scan({1, 1, std::numbers::pi / 2}, 3);
  EXPECT_EQ(r, again);
}

TEST(LaserTest, NoReturnBeyondMaximumRange) {
  const World w = room();
  LaserOptions o = w.laser;
  o.range_max = 2.0;
  o.noise_sigma = 0;
  const LaserScanner laser(w, o);
  const auto r = laser.scan({1, 1, 0});
  EXPECT_TRUE(std::isinf(r[180]));
  EXPECT_NEAR(r[0], 1.0, 0.01);
}

TEST(LaserTest, RejectsInvalidOptions) {
  const World w = room();
  LaserOptions o = w.laser;
  o.beams = 1;
  EXPECT_THROW(LaserScanner(w, o), std::invalid_argument);
}
