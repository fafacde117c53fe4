// The map and graph messages as the planner reads them (a robot without a world file).
#include "components/search/conversions.hpp"

#include <gtest/gtest.h>

#include <string>

namespace lookout::search {
namespace {

// A 2 x 1 m map of 0.1 m cells from (1, 2): a wall cell at x = 1.25, unknown at x = 2.85.
nav_msgs::msg::OccupancyGrid small_map() {
  nav_msgs::msg::OccupancyGrid m;
  m.info.resolution = 0.1f;
  m.info.width = 20;
  m.info.height = 10;
  m.info.origin.position.x = 1.0;
  m.info.origin.position.y = 2.0;
  m.info.origin.orientation.w = 1.0;
  m.data.assign(200, 0);
  m.data[5 * 20 + 2] = 100;
  m.data[5 * 20 + 18] = -1;
  return m;
}

std::string error_of(const nav_msgs::msg::OccupancyGrid& m) {
  try {
    to_planning_grid(m, 0.5);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ConversionsTest, MapCellsFoldIntoPlannerCellsOccupiedFirst) {
  const planning::OccupancyGrid g = to_planning_grid(small_map(), 0.5);
  EXPECT_DOUBLE_EQ(g.resolution(), 0.5);
  const auto wall = g.cell_at({1.25, 2.55});
  ASSERT_TRUE(wall);
  EXPECT_EQ(g.state(*wall), planning::CellState::kOccupied);
  // A cell with one unknown map cell and free ones is free.
  const auto mixed = g.cell_at({2.85, 2.55});
  ASSERT_TRUE(mixed);
  EXPECT_EQ(g.state(*mixed), planning::CellState::kFree);
  // The grid's margin, beyond the map: unknown.
  const auto outside = g.cell_at({0.5, 1.5});
  ASSERT_TRUE(outside);
  EXPECT_EQ(g.state(*outside), planning::CellState::kUnknown);
  EXPECT_EQ(g.occupied_cells().size(), 1u);
}

TEST(ConversionsTest, MalformedMapsAreClearErrors) {
  auto m = small_map();
  m.data.pop_back();
  EXPECT_NE(error_of(m).find("/map: 199 cells for 20 x 10"), std::string::npos) << error_of(m);
  m = small_map();
  m.info.resolution = 0.0f;
  EXPECT_NE(error_of(m).find("resolution"), std::string::npos);
  m = small_map();
  m.info.width = 0;
  EXPECT_NE(error_of(m).find("empty"), std::string::npos);
  m = small_map();
  m.info.origin.orientation.z = 0.7071;
  m.info.origin.orientation.w = 0.7071;
  EXPECT_NE(error_of(m).find("rotated"), std::string::npos);
}

TEST(ConversionsTest, GraphNodesAndEdgesAsTheyAre) {
  lookout_msgs::msg::NavGraph g;
  g.nodes.resize(2);
  g.nodes[0].id = 4;
  g.nodes[0].x = 1.5;
  g.nodes[1].id = 7;
  g.nodes[1].is_door = true;
  g.edges.resize(1);
  g.edges[0].source = 4;
  g.edges[0].target = 7;
  const planning::NavigationGraph p = to_planning_graph(g);
  ASSERT_EQ(p.nodes.size(), 2u);
  EXPECT_EQ(p.nodes[0].id, 4);
  EXPECT_DOUBLE_EQ(p.nodes[0].x, 1.5);
  EXPECT_TRUE(p.nodes[1].is_door);
  ASSERT_EQ(p.edges.size(), 1u);
  EXPECT_EQ(p.edges[0].from, 4);
  EXPECT_EQ(p.edges[0].to, 7);
}

}  // namespace
}  // namespace lookout::search
