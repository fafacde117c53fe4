// The fleet benchmark's vision oracle (oracle_vision.hpp): from the world's ground truth it finds
// an object in the view's frame, in range, facing the camera and unoccluded, at its front face's
// true centre, and not one behind a wall, facing away, out of the frame or out of range.
#include "tests/bench/fleet/oracle_vision.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "drivers/sim/world.hpp"
#include "tools/eval/search_eval.hpp"

namespace lookout::bench {
namespace {

// One room; the rice stands on a table at x = 3 with its front face toward -x (to node 1). A
// free-standing wall hides it from node 4; node 2 stands behind it.
sim::World room() {
  return sim::parse_world(
      "name: oracle_test\n"
      "texture_dir: /usr/share/doc/opencv-doc/examples/data\n"
      "walls:\n"
      "  - {id: s, from: [0, 0], to: [6, 0]}\n"
      "  - {id: e, from: [6, 0], to: [6, 4]}\n"
      "  - {id: n, from: [6, 4], to: [0, 4]}\n"
      "  - {id: w, from: [0, 4], to: [0, 0]}\n"
      "  - {id: screen, from: [1.6, 0.8], to: [2.0, 1.6]}\n"
      "furniture:\n"
      "  - {id: table, position: [3.0, 2.0, 0], yaw_deg: 180, width: 1.2, depth: 0.6, "
      "height: 0.75}\n"
      "nodes:\n"
      "  - {id: 1, position: [1, 2]}\n"
      "  - {id: 2, position: [4.5, 2]}\n"
      "  - {id: 4, position: [1.2, 0.8]}\n"
      "edges: [[1, 2], [1, 4]]\n"
      "objects:\n"
      "  - {name: rice, texture: box.png, width: 0.3, height: 0.2, depth: 0.07,\n"
      "     position: [2.75, 2.0, 0.75], yaw_deg: 180}\n"
      "start: {node: 1, yaw_deg: 0}\n",
      "/tmp/oracle_test.yaml");
}

// The rice's front face's centre: 0.035 m before its centre, 0.1 m above the table. Its size
// gives it 0.34 to 2.42 m of range (the planner's interval with the shipped options).
const Eigen::Vector3d kFace(2.715, 2.0, 0.85);

struct Aim {
  Eigen::Vector3d camera;
  double pan, tilt;
};
// A camera at (x, y), 1 m high (the world's), aimed at the rice's face.
Aim aim_from(double x, double y) {
  const Eigen::Vector3d camera(x, y, 1.0);
  const Eigen::Vector3d d = kFace - camera;
  return {camera, std::atan2(d.y(), d.x()), std::atan2(d.z(), d.head<2>().norm())};
}

tools::Sight sight_of_rice(const VisionOracle& oracle, const Aim& a) {
  const auto seen = oracle.look(a.camera, a.pan, a.tilt, {"rice"});
  EXPECT_EQ(seen.size(), 1u);
  return seen.empty() ? tools::Sight::kRange : seen[0].sight;
}

TEST(VisionOracle, FindsAVisibleObjectAtItsTruePosition) {
  const VisionOracle oracle(room(), "", tools::shipped_search_planner_options());
  const auto seen =
      oracle.look(aim_from(1, 2).camera, aim_from(1, 2).pan, aim_from(1, 2).tilt, {"rice", "cup"});
  ASSERT_EQ(seen.size(), 1u);  // the cup is sought but not in the world
  EXPECT_EQ(seen[0].object, "rice");
  EXPECT_EQ(seen[0].sight, tools::Sight::kSeen) << tools::name_of(seen[0].sight);
  EXPECT_NEAR((seen[0].position - kFace).norm(), 0.0, 1e-9);
  EXPECT_NEAR(seen[0].distance, (kFace - Eigen::Vector3d(1, 2, 1)).norm(), 1e-9);
  // Not sought: not answered.
  EXPECT_TRUE(oracle.look(aim_from(1, 2).camera, 0.0, 0.0, {"cup"}).empty());
}

TEST(VisionOracle, DoesNotFindAnObjectBehindAWall) {
  const VisionOracle oracle(room(), "", tools::shipped_search_planner_options());
  EXPECT_EQ(sight_of_rice(oracle, aim_from(1.2, 0.8)), tools::Sight::kOccluded);
}

TEST(VisionOracle, DoesNotFindAnObjectFacingAway) {
  const VisionOracle oracle(room(), "", tools::shipped_search_planner_options());
  EXPECT_EQ(sight_of_rice(oracle, aim_from(4.5, 2)), tools::Sight::kAngle);
}

TEST(VisionOracle, DoesNotFindAnObjectOutOfTheFrame) {
  const VisionOracle oracle(room(), "", tools::shipped_search_planner_options());
  Aim a = aim_from(1, 2);
  a.pan += std::numbers::pi / 3;  // 60 deg to the left: the 47.5 deg frame leaves it out
  EXPECT_EQ(sight_of_rice(oracle, a), tools::Sight::kFrustum);
  a = aim_from(1, 2);
  a.tilt += 0.6;  // looking up past it
  EXPECT_EQ(sight_of_rice(oracle, a), tools::Sight::kFrustum);
}

TEST(VisionOracle, DoesNotFindAnObjectOutOfRange) {
  const VisionOracle oracle(room(), "", tools::shipped_search_planner_options());
  // 20 cm from the face: too close to fit in the frame at 1x.
  EXPECT_EQ(sight_of_rice(oracle, aim_from(2.5, 2)), tools::Sight::kRange);
}

TEST(VisionOracle, PlacesTheCameraAtTheNodeAheadOfTheBase) {
  sim::World w = room();
  w.camera.mount_forward = 0.2;
  const VisionOracle oracle(std::move(w), "", tools::shipped_search_planner_options());
  const Eigen::Vector3d c = oracle.camera_at(1, 2, std::numbers::pi / 2, 1.1);
  EXPECT_NEAR((c - Eigen::Vector3d(1, 2.2, 1.1)).norm(), 0.0, 1e-12);
  ASSERT_TRUE(oracle.node_position(4));
  EXPECT_NEAR((*oracle.node_position(4) - Eigen::Vector2d(1.2, 0.8)).norm(), 0.0, 1e-12);
  EXPECT_FALSE(oracle.node_position(3));
  EXPECT_TRUE(oracle.knows("rice"));
  EXPECT_FALSE(oracle.knows("cup"));
}

}  // namespace
}  // namespace lookout::bench
