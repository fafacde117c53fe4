// The simulated base drives along graph edges; its modeled time is path length / speed, and it
// rejects goals it cannot reach.
#include "drivers/sim/base.hpp"
#include "drivers/sim/world.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

using namespace lookout::sim;

namespace {

// Nodes 1-2-3 in an L (3 m then 4 m), a shortcut-free graph, and node 4 unconnected.
World graph_world() {
  return parse_world(
      "walls:\n"
      "  - {id: s, from: [-1, -1], to: [10, -1]}\n"
      "nodes:\n"
      "  - {id: 1, position: [0, 0]}\n"
      "  - {id: 2, position: [3, 0]}\n"
      "  - {id: 3, position: [3, 4]}\n"
      "  - {id: 4, position: [8, 8]}\n"
      "edges: [[1, 2], [2, 3]]\n"
      "start: {node: 1, yaw_deg: 90}\n",
      "/tmp/graph.yaml");
}

}  // namespace

TEST(BaseTest, ModeledTimeIsPathLengthOverSpeed) {
  const World w = graph_world();
  SimBase base(w, w.base);
  EXPECT_DOUBLE_EQ(base.pose().theta, std::numbers::pi / 2);
  const GoalResult r = base.drive_to(3);
  ASSERT_TRUE(r.accepted) << r.error;
  EXPECT_EQ(r.path, (std::vector<int>{1, 2, 3}));
  EXPECT_NEAR(r.length, 7.0, 1e-12);
  EXPECT_NEAR(r.duration, 7.0 / 0.5, 1e-12);
  EXPECT_NEAR(base.modeled_time(), 14.0, 1e-9);
  EXPECT_NEAR(base.distance_travelled(), 7.0, 1e-9);
  EXPECT_EQ(base.current_node(), 3);
  EXPECT_FALSE(base.moving());
  EXPECT_NEAR(base.pose().x, 3.0, 1e-9);
  EXPECT_NEAR(base.pose().y, 4.0, 1e-9);
  EXPECT_NEAR(base.pose().theta, std::numbers::pi / 2, 1e-9);  // heading of the last edge
}

TEST(BaseTest, PoseIsInterpolatedAlongTheEdgeWhileDriving) {
  const World w = graph_world();
  SimBase base(w, w.base);
  ASSERT_TRUE(base.set_goal(3).accepted);
  base.advance(2.0);  // 1 m along the first edge
  EXPECT_TRUE(base.moving());
  EXPECT_NEAR(base.pose().x, 1.0, 1e-9);
  EXPECT_NEAR(base.pose().y, 0.0, 1e-9);
  EXPECT_NEAR(base.pose().theta, 0.0, 1e-9);
  EXPECT_NEAR(base.time_to_arrival(), 12.0, 1e-9);
  base.advance(6.0);  // 3 m more: 1 m up the second edge
  EXPECT_EQ(base.current_node(), 2);
  EXPECT_NEAR(base.pose().x, 3.0, 1e-9);
  EXPECT_NEAR(base.pose().y, 1.0, 1e-9);
  EXPECT_EQ(base.goal(), 3);
}

TEST(BaseTest, RejectsUnreachableAndUnknownGoals) {
  const World w = graph_world();
  SimBase base(w, w.base);
  GoalResult r = base.set_goal(4);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.error.find("not reachable"), std::string::npos) << r.error;
  EXPECT_EQ(base.error(), r.error);
  EXPECT_FALSE(base.moving());
  r = base.set_goal(42);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.error.find("not in the navigation graph"), std::string::npos) << r.error;
  EXPECT_TRUE(base.set_goal(2).accepted);
  EXPECT_TRUE(base.error().empty());
}

TEST(BaseTest, ShippedOfficeRoomIsConnected) {
  const char* dir = std::getenv("LOOKOUT_SOURCE_DIR");
  const World w =
      load_world(std::filesystem::path(dir ? dir : ".") / "launch_scripts/worlds/office_room.yaml");
  const SimBase base(w, w.base);
  for (const auto& n : w.graph.nodes) {
    EXPECT_TRUE(base.shortest_path(w.start_node, n.id)) << "node " << n.id;
  }
}
