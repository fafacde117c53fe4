#include "planning/rooms.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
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

// order_visits as it was, each step's distances from a search of the whole graph: the searches
// that stop early must choose the same nodes, ties included.
std::vector<RoomVisit> order_visits_whole_graph(const GraphIndex& graph,
                                                const std::vector<std::vector<std::size_t>>& todo,
                                                std::size_t start) {
  std::vector<bool> done(todo.size());
  for (std::size_t r = 0; r < todo.size(); ++r) done[r] = todo[r].empty();
  std::vector<RoomVisit> out;
  std::size_t current = start;
  for (;;) {
    const auto dist = graph.path_distances(current);
    std::size_t best_room = todo.size();
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t r = 0; r < todo.size(); ++r) {
      if (done[r]) continue;
      for (std::size_t n : todo[r]) {
        if (dist[n] < best) {
          best = dist[n];
          best_room = r;
        }
      }
    }
    if (best_room == todo.size()) break;
    done[best_room] = true;
    RoomVisit visit{static_cast<int>(best_room), {}};
    std::vector<std::size_t> left = todo[best_room];
    auto d = dist;
    while (!left.empty()) {
      auto it = std::min_element(left.begin(), left.end(), [&](std::size_t a, std::size_t b) {
        return d[a] < d[b] || (d[a] == d[b] && a < b);
      });
      if (!std::isfinite(d[*it])) break;
      current = *it;
      visit.nodes.push_back(current);
      left.erase(it);
      d = graph.path_distances(current);
    }
    visit.nodes.insert(visit.nodes.end(), left.begin(), left.end());
    out.push_back(std::move(visit));
  }
  for (std::size_t r = 0; r < todo.size(); ++r)
    if (!done[r]) out.push_back(RoomVisit{static_cast<int>(r), todo[r]});
  return out;
}

TEST(RoomsTest, VisitsOrderedByNearSearchesAsByWholeGraphSearches) {
  // Lattices of rooms (unit edges: many equal distances), some doors, some nodes cut off, rooms
  // visiting some of their nodes, in shuffled order; starts anywhere.
  std::mt19937 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const int w = 3 + trial % 7, h = 2 + trial % 5;
    NavigationGraph graph;
    std::bernoulli_distribution door(0.15), cut(0.05), diagonal(0.2);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) graph.nodes.push_back(node(y * w + x, x, y, door(rng)));
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const int id = y * w + x;
        if (x + 1 < w && !cut(rng)) graph.edges.push_back({id, id + 1});
        if (y + 1 < h && !cut(rng)) graph.edges.push_back({id, id + w});
        if (x + 1 < w && y + 1 < h && diagonal(rng)) graph.edges.push_back({id, id + w + 1});
      }
    }
    if (std::none_of(graph.nodes.begin(), graph.nodes.end(), [](auto& n) { return !n.is_door; }))
      graph.nodes[0].is_door = false;
    // Node order unrelated to place, so a room's number says nothing of its nodes' positions.
    std::shuffle(graph.nodes.begin(), graph.nodes.end(), rng);
    const GraphIndex g(graph);
    const RoomSegmentation seg = split_rooms(g);
    std::vector<std::vector<std::size_t>> todo(seg.rooms.size());
    std::bernoulli_distribution keep(0.7);
    for (const Room& room : seg.rooms) {
      for (std::size_t n : room.nodes)
        if (keep(rng)) todo[static_cast<std::size_t>(room.id)].push_back(n);
      std::shuffle(todo[static_cast<std::size_t>(room.id)].begin(),
                   todo[static_cast<std::size_t>(room.id)].end(), rng);
    }
    const std::size_t start = std::uniform_int_distribution<std::size_t>(0, g.size() - 1)(rng);
    const auto want = order_visits_whole_graph(g, todo, start);
    const auto got = order_visits(g, todo, start);
    ASSERT_EQ(got.size(), want.size()) << "trial " << trial;
    for (std::size_t k = 0; k < want.size(); ++k) {
      EXPECT_EQ(got[k].room, want[k].room) << "trial " << trial << " visit " << k;
      EXPECT_EQ(got[k].nodes, want[k].nodes) << "trial " << trial << " visit " << k;
    }
  }
}

TEST(RoomsTest, ShortestPathStopsAtItsEndWithTheWholeSearchsDistance) {
  // A ladder with equal rungs: the path's length is the path distance, its steps are edges.
  NavigationGraph graph;
  for (int i = 0; i < 20; ++i) {
    graph.nodes.push_back(node(i, i / 2, i % 2));
    if (i >= 2) graph.edges.push_back({i - 2, i});
    if (i % 2 == 1) graph.edges.push_back({i - 1, i});
  }
  graph.nodes.push_back(node(99, 50, 50));  // unreachable
  const GraphIndex g(graph);
  for (std::size_t from = 0; from < 20; ++from) {
    const auto dist = g.path_distances(from);
    for (std::size_t to = 0; to < 20; ++to) {
      const auto path = g.shortest_path(from, to);
      ASSERT_FALSE(path.empty());
      EXPECT_EQ(path.front(), from);
      EXPECT_EQ(path.back(), to);
      double len = 0.0;
      for (std::size_t k = 1; k < path.size(); ++k)
        len += (g.node(path[k]).position() - g.node(path[k - 1]).position()).norm();
      EXPECT_NEAR(len, dist[to], 1e-9) << from << " -> " << to;
    }
    EXPECT_TRUE(g.shortest_path(from, g.index_of(99)).empty());
    EXPECT_TRUE(std::isinf(dist[g.index_of(99)]));
  }
}

}  // namespace
}  // namespace lookout::planning
