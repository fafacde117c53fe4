// The map a mapping robot builds with its laser (drivers/sim/laser_map.hpp): free around every
// node, occupied where the beams end on walls and boxes crossing the laser's height, unknown
// behind walls and inside boxes.
#include "drivers/sim/laser_map.hpp"
#include "drivers/sim/world.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using namespace lookout::sim;

namespace {

// A 4 x 3 m room whose east part (x > 3) is closed off by a wall no beam gets past; a table
// (0..0.7 m, across the laser's 0.30 m), an object standing on the floor (a 0.5 m bin, taller
// than the laser's height), a lamp hanging above the laser, and a low wall under it.
World room() {
  return parse_world(
      "texture_dir: /usr/share/doc/opencv-doc/examples/data\n"
      "walls:\n"
      "  - {id: s, from: [0, 0], to: [4, 0]}\n"
      "  - {id: e, from: [4, 0], to: [4, 3]}\n"
      "  - {id: n, from: [4, 3], to: [0, 3]}\n"
      "  - {id: w, from: [0, 3], to: [0, 0]}\n"
      "  - {id: partition, from: [3, 0], to: [3, 3]}\n"
      "  - {id: kerb, from: [0.5, 0.2], to: [1.5, 0.2], height: 0.1}\n"
      "furniture:\n"
      "  - {id: table, position: [2.0, 2.5, 0], width: 0.6, depth: 0.6, height: 0.7}\n"
      "  - {id: lamp, position: [0.5, 2.5, 1.0], width: 0.2, depth: 0.2, height: 0.3}\n"
      "objects:\n"
      "  - {name: bin, texture: box.png, width: 0.3, height: 0.5, depth: 0.3,\n"
      "     position: [2.5, 0.5, 0]}\n"
      "nodes:\n"
      "  - {id: 1, position: [1, 1]}\n"
      "  - {id: 2, position: [2, 1.5]}\n"
      "edges: [[1, 2]]\n"
      "start: {node: 1}\n",
      "/tmp/laser_map_room.yaml");
}

}  // namespace

TEST(LaserMapTest, FreeAroundTheNodesOccupiedOnSeenWallsUnknownBehindThem) {
  const World w = room();
  const LaserMap m = build_laser_map(w, 0.05);
  EXPECT_DOUBLE_EQ(m.resolution, 0.05);
  ASSERT_EQ(m.cells.size(), static_cast<std::size_t>(m.width) * m.height);
  // Free all around each node, within half a metre.
  for (const auto& n : w.graph.nodes) {
    for (int k = 0; k < 16; ++k) {
      const double a = k * 2 * 3.14159265358979 / 16;
      for (double r : {0.0, 0.2, 0.4}) {
        const Eigen::Vector2d p = n.position + r * Eigen::Vector2d(std::cos(a), std::sin(a));
        EXPECT_EQ(m.at(p), 0) << "node " << n.id << " at " << p.transpose();
      }
    }
  }
  // The walls the laser sees: south, west and north of the west part, and the partition.
  EXPECT_EQ(m.at({1.5, 0.0}), 100);
  EXPECT_EQ(m.at({0.0, 1.5}), 100);
  EXPECT_EQ(m.at({1.5, 3.0}), 100);
  EXPECT_EQ(m.at({3.0, 1.5}), 100);
  // Behind walls: outside the room and the closed-off east part.
  EXPECT_EQ(m.at({-0.07, 1.5}), -1);
  EXPECT_EQ(m.at({1.5, 3.07}), -1);
  EXPECT_EQ(m.at({3.5, 1.5}), -1);
  EXPECT_EQ(m.at({3.95, 1.5}), -1);  // the east wall, never seen
  // The table's faces towards the nodes are occupied; its inside is unknown.
  EXPECT_EQ(m.at({2.0, 2.2 + 0.01}), 100);
  EXPECT_EQ(m.at({2.0, 2.5}), -1);
  // The bin, taller than the laser's height, is occupied where the laser meets it.
  EXPECT_EQ(m.at({2.35 + 0.01, 0.5}), 100);
  // The lamp hangs above the laser and the kerb is below it: both are free floor.
  EXPECT_EQ(m.at({0.5, 2.5}), 0);
  EXPECT_EQ(m.at({1.0, 0.2}), 0);
  EXPECT_THROW(build_laser_map(w, 0.0), std::invalid_argument);
}

TEST(LaserMapTest, TheShippedOfficeIsClosedAndMostlyFree) {
  const World w =
      load_world(std::string(LOOKOUT_SOURCE_DIR) + "/launch_scripts/worlds/office_room.yaml");
  const LaserMap m = build_laser_map(w, 0.05);
  std::size_t free = 0;
  for (int8_t v : m.cells) free += v == 0;
  // The room is 6 x 5.5 m: the free floor seen is most of it, and nothing leaks outside.
  const double free_area = static_cast<double>(free) * 0.05 * 0.05;
  EXPECT_GT(free_area, 24.0);
  EXPECT_LT(free_area, 33.0);
  EXPECT_EQ(m.at({-0.1, 2.0}), -1);
  EXPECT_EQ(m.at({6.1, 2.0}), -1);
}

TEST(LaserMapTest, NoBeamLeavesTheShippedRoomsThroughACorner) {
  // A beam aimed exactly at two walls' shared corner (occluded_room's node 4 at 135 degrees)
  // hits it: nothing outside the walls is free.
  for (const char* name : {"office_room.yaml", "occluded_room.yaml", "three_rooms.yaml"}) {
    const World w = load_world(std::string(LOOKOUT_SOURCE_DIR) + "/launch_scripts/worlds/" + name);
    Eigen::Vector2d lo = w.walls.front().a, hi = lo;
    for (const auto& wall : w.walls) {
      for (const auto& p : {wall.a, wall.b}) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
    }
    const LaserMap m = build_laser_map(w, 0.05);
    std::size_t outside = 0;
    for (int y = 0; y < m.height; ++y) {
      for (int x = 0; x < m.width; ++x) {
        const Eigen::Vector2d c = m.origin + m.resolution * Eigen::Vector2d(x + 0.5, y + 0.5);
        const bool in = c.x() > lo.x() - m.resolution && c.x() < hi.x() + m.resolution &&
                        c.y() > lo.y() - m.resolution && c.y() < hi.y() + m.resolution;
        if (!in && m.cells[static_cast<std::size_t>(y) * m.width + x] == 0) ++outside;
      }
    }
    EXPECT_EQ(outside, 0u) << name;
  }
}
