#include "planning/rooms.hpp"

#include <gtest/gtest.h>

#include <random>

#include "tests/planning/test_maps.hpp"

namespace lookout::planning {
namespace {

using testing::node;

// Three rooms in a row, A (x 0..4), B (x 5..9), C (x 10..14), joined by door nodes 10 and 20.
NavigationGraph three_rooms() {
  return NavigationGraph{{node(1, 1, 1), node(2, 3, 1), node(10, 4.5, 1, true), node(3, 6, 1),
                          node(4, 8, 1), node(20, 9.5, 1, true), node(5, 11, 1), node(6, 13, 1)},
                         {{1, 2}, {2, 10}, {10, 3}, {3, 4}, {4, 20}, {20, 5}, {5, 6}}};
}

std::vector<int> ids(const GraphIndex& g, const std::vector<std::size_t>& nodes) {
  std::vector<int> out;
  for (std::size_t n : nodes) out.push_back(g.node(n).id);
  return out;
}

TEST(RoomsTest, DoorNodesSplitTheGraph) {
  const GraphIndex g(three_rooms());
  const RoomSegmentation seg = split_rooms(g);
  ASSERT_EQ(seg.rooms.size(), 3u);
  EXPECT_EQ(ids(g, seg.rooms[0].nodes), (std::vector<int>{1, 2}));
  EXPECT_EQ(ids(g, seg.rooms[1].nodes), (std::vector<int>{3, 4}));
  EXPECT_EQ(ids(g, seg.rooms[2].nodes), (std::vector<int>{5, 6}));
  EXPECT_EQ(seg.room_of_node[g.index_of(10)], -1);
  EXPECT_EQ(seg.room_of_node[g.index_of(4)], 1);
}

TEST(RoomsTest, WithoutDoorsOneRoom) {
  NavigationGraph graph = three_rooms();
  for (auto& n : graph.nodes) n.is_door = false;
  EXPECT_EQ(split_rooms(GraphIndex(graph)).rooms.size(), 1u);
  for (auto& n : graph.nodes) n.is_door = true;
  EXPECT_THROW(split_rooms(GraphIndex(graph)), std::invalid_argument);
}

TEST(RoomsTest, FeaturesAndCellsGoToTheNearestNodesRoom) {
  const GraphIndex g(three_rooms());
  const RoomSegmentation seg = split_rooms(g);
  LineMap map;
  map.segments.push_back({{0, 0}, {0, 2}});      // west wall of A
  map.segments.push_back({{4.6, 0}, {4.6, 2}});  // near the door, nearest non-door node is 3
  map.segments.push_back({{14, 0}, {14, 2}});    // east wall of C
  EXPECT_EQ(assign_features(map, g, seg), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(room_of_point(g, seg, {9.4, 1}), 1);
  EXPECT_EQ(room_of_point(g, seg, {9.6, 1}), 2);
}

TEST(RoomsTest, CellAssignmentEqualsBruteForce) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 30.0);
  NavigationGraph graph;
  for (int i = 0; i < 150; ++i) graph.nodes.push_back(node(i, u(rng), u(rng) * 0.5, i % 7 == 3));
  for (int i = 1; i < 150; ++i) graph.edges.push_back({i - 1, i});
  const GraphIndex g(graph);
  const RoomSegmentation seg = split_rooms(g);
  const OccupancyGrid grid(BoundingBox{{-3, -2}, {33, 17}}, 0.5, CellState::kFree);
  const auto rooms = assign_cells(grid, g, seg);
  for (std::size_t c = 0; c < grid.size(); ++c) {
    EXPECT_EQ(rooms[c], seg.room_of_node[g.nearest_node(grid.centre(c), true)]) << c;
  }
}

TEST(RoomsTest, NextClosestRoomFirst) {
  const GraphIndex g(three_rooms());
  const RoomSegmentation seg = split_rooms(g);
  // From node 4 (east end of B): B ends at node 3, from where A (3 m) beats C (5 m).
  auto order = order_rooms(g, seg, g.index_of(4));
  ASSERT_EQ(order.size(), 3u);
  EXPECT_EQ(order[0].room, 1);
  EXPECT_EQ(ids(g, order[0].nodes), (std::vector<int>{4, 3}));
  EXPECT_EQ(order[1].room, 0);
  EXPECT_EQ(ids(g, order[1].nodes), (std::vector<int>{2, 1}));
  EXPECT_EQ(order[2].room, 2);
  EXPECT_EQ(ids(g, order[2].nodes), (std::vector<int>{5, 6}));
  // From node 3 (west end of B): B ends at 4, from where C is closer than A.
  order = order_rooms(g, seg, g.index_of(3));
  EXPECT_EQ(order[0].room, 1);
  EXPECT_EQ(order[1].room, 2);
  EXPECT_EQ(order[2].room, 0);
  // From node 1 (in A): A, B, C.
  order = order_rooms(g, seg, g.index_of(1));
  EXPECT_EQ(order[0].room, 0);
  EXPECT_EQ(order[1].room, 1);
  EXPECT_EQ(order[2].room, 2);
}

TEST(RoomsTest, NearestNodeFirstAndRoomsWithoutNodesSkipped) {
  // A star of nodes around 0: visiting order follows path distance from the current node.
  NavigationGraph graph{{node(0, 5, 5), node(1, 6, 5), node(2, 8, 5), node(3, 5, 3.5)},
                        {{0, 1}, {1, 2}, {0, 3}}};
  const GraphIndex g(graph);
  const auto order =
      order_visits(g, {{g.index_of(2), g.index_of(3), g.index_of(1)}, {}}, g.index_of(0));
  ASSERT_EQ(order.size(), 1u);
  // From 0: 1 (1 m), then from 1: 2 (2 m) before 3 (2.5 m), then 3.
  EXPECT_EQ(ids(g, order[0].nodes), (std::vector<int>{1, 2, 3}));
}

TEST(RoomsTest, UnreachableRoomsComeLast) {
  NavigationGraph graph{{node(0, 0, 0), node(1, 1, 0), node(2, 9, 9)}, {{0, 1}}};
  const GraphIndex g(graph);
  const RoomSegmentation seg = split_rooms(g);
  ASSERT_EQ(seg.rooms.size(), 2u);
  const auto order = order_rooms(g, seg, g.index_of(1));
  ASSERT_EQ(order.size(), 2u);
  EXPECT_EQ(order[0].room, 0);
  EXPECT_EQ(order[1].room, 1);
}

}  // namespace
}  // namespace lookout::planning
