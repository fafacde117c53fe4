// planning/graph_from_map.hpp on hand-made maps: two rooms and a doorway give two rooms and one
// door node in the doorway; a table in a room with narrow gaps around it leaves one room; every
// node and edge keeps the robot's clearance, the graph is connected and the same map gives the
// same graph; bad maps and options are refused naming what is wrong. (Shipped and generated
// worlds: tests/sim/graph_from_map_worlds_test.cpp.)
#include "planning/graph_from_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "planning/rooms.hpp"

namespace planning = lookout::planning;
using planning::CellState;

namespace {

constexpr double kRes = 0.05;

// A w x h m map, free inside, with a one-cell wall all round (unknown outside it).
planning::OccupancyGrid walled(double w, double h) {
  const int cw = static_cast<int>(std::lround(w / kRes)) + 4;
  const int ch = static_cast<int>(std::lround(h / kRes)) + 4;
  planning::OccupancyGrid g({-2 * kRes, -2 * kRes}, kRes, cw, ch, CellState::kUnknown);
  for (int j = 1; j < ch - 1; ++j)
    for (int i = 1; i < cw - 1; ++i)
      g.set_state(g.index(i, j), i == 1 || j == 1 || i == cw - 2 || j == ch - 2
                                     ? CellState::kOccupied
                                     : CellState::kFree);
  return g;
}

// Occupied cells whose centres lie in [x0, x1] x [y0, y1].
void block(planning::OccupancyGrid& g, double x0, double y0, double x1, double y1,
           CellState s = CellState::kOccupied) {
  for (std::size_t c = 0; c < g.size(); ++c) {
    const Eigen::Vector2d p = g.centre(c);
    if (p.x() >= x0 && p.x() <= x1 && p.y() >= y0 && p.y() <= y1) g.set_state(c, s);
  }
}

// Two 5 x 4 m rooms side by side, a 0.1 m wall at x = 5 with a 1 m doorway at y 1.5-2.5.
planning::OccupancyGrid two_rooms() {
  planning::OccupancyGrid g = walled(10.0, 4.0);
  block(g, 4.95, -0.1, 5.05, 1.5);
  block(g, 4.95, 2.5, 5.05, 4.1);
  return g;
}

void expect_clear_and_connected(const planning::OccupancyGrid& g, const planning::MapGraph& m,
                                double radius) {
  const auto clear = planning::clearance(g);
  const planning::GraphIndex index(m.graph);
  for (const auto& n : m.graph.nodes) {
    const auto c = g.cell_at(n.position());
    ASSERT_TRUE(c);
    EXPECT_EQ(g.state(*c), CellState::kFree) << "node " << n.id;
    EXPECT_GE(clear[*c], radius) << "node " << n.id;
  }
  for (const auto& e : m.graph.edges)
    for (std::size_t c : g.traverse(m.graph.nodes[index.index_of(e.from)].position(),
                                    m.graph.nodes[index.index_of(e.to)].position()))
      EXPECT_GE(clear[c], radius) << "edge " << e.from << "-" << e.to;
  const auto d = index.path_distances(0);
  for (std::size_t k = 0; k < d.size(); ++k)
    EXPECT_TRUE(std::isfinite(d[k])) << "node " << index.node(k).id << " is not reachable";
}

std::string error_of(const planning::OccupancyGrid& g, const planning::GraphFromMapOptions& o) {
  try {
    planning::graph_from_map(g, o);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Clearance, DistanceToTheNearestObstacleLessHalfACell) {
  const planning::OccupancyGrid g = walled(2.0, 2.0);
  const auto clear = planning::clearance(g);
  // The cell centred at (1.025, 1.025): the nearest wall cell's centre is 1.0 m away (x = 2.025),
  // its edge half a cell nearer.
  const auto c = g.cell_at({1.01, 1.01});
  ASSERT_TRUE(c);
  EXPECT_NEAR(clear[*c], 0.975, 1e-9);
  EXPECT_EQ(clear[*g.cell_at({-0.01, 1.0})], 0.0);  // the wall itself
}

TEST(GraphFromMap, TwoRoomsAndADoorInTheDoorway) {
  const planning::OccupancyGrid g = two_rooms();
  const planning::GraphFromMapOptions o;
  const planning::MapGraph m = planning::graph_from_map(g, o);
  EXPECT_EQ(m.regions, 1u);
  EXPECT_EQ(m.rooms, 2u);
  ASSERT_EQ(m.doors, 1u);
  for (const auto& n : m.graph.nodes) {
    if (!n.is_door) continue;
    EXPECT_NEAR(n.x, 5.0, 0.15);
    EXPECT_NEAR(n.y, 2.0, 0.1);
  }
  const planning::GraphIndex index(m.graph);
  const auto rooms = planning::split_rooms(index);
  ASSERT_EQ(rooms.rooms.size(), 2u);
  for (std::size_t k = 0; k < index.size(); ++k) {
    if (index.node(k).is_door) continue;
    // Room of the left half and room of the right half.
    const int left = rooms.room_of_node[index.nearest_node({2.5, 2.0}, true)];
    EXPECT_EQ(rooms.room_of_node[k] == left, index.node(k).x < 5.0) << "node " << index.node(k).id;
  }
  expect_clear_and_connected(g, m, o.robot_radius);
  // About one node per square metre of the rooms' navigable area (2 x 4.4 x 3.4 m^2).
  EXPECT_GT(m.graph.nodes.size(), 20u);
  EXPECT_LT(m.graph.nodes.size(), 45u);
}

TEST(GraphFromMap, SameMapSameGraph) {
  const auto a = planning::graph_from_map(two_rooms());
  const auto b = planning::graph_from_map(two_rooms());
  ASSERT_EQ(a.graph.nodes.size(), b.graph.nodes.size());
  ASSERT_EQ(a.graph.edges.size(), b.graph.edges.size());
  for (std::size_t k = 0; k < a.graph.nodes.size(); ++k) {
    EXPECT_EQ(a.graph.nodes[k].x, b.graph.nodes[k].x);
    EXPECT_EQ(a.graph.nodes[k].y, b.graph.nodes[k].y);
    EXPECT_EQ(a.graph.nodes[k].is_door, b.graph.nodes[k].is_door);
  }
  for (std::size_t k = 0; k < a.graph.edges.size(); ++k) {
    EXPECT_EQ(a.graph.edges[k].from, b.graph.edges[k].from);
    EXPECT_EQ(a.graph.edges[k].to, b.graph.edges[k].to);
  }
}

TEST(GraphFromMap, ATableWithNarrowGapsAroundItLeavesOneRoom) {
  // A 6 x 5 m room; a 4 x 3 m table in the middle leaves 1 m gaps on all sides: narrower than
  // a door, but the gaps go round the table and join the same open area.
  planning::OccupancyGrid g = walled(6.0, 5.0);
  block(g, 1.0, 1.0, 5.0, 4.0);
  const planning::GraphFromMapOptions o;
  const auto m = planning::graph_from_map(g, o);
  EXPECT_EQ(m.doors, 0u) << "a gap round a table is no door";
  EXPECT_EQ(planning::split_rooms(planning::GraphIndex(m.graph)).rooms.size(), 1u);
  expect_clear_and_connected(g, m, o.robot_radius);
}

TEST(GraphFromMap, ACorridorBetweenRoomsGetsADoorAndEveryNodeIsReachable) {
  // Two 4 x 4 m rooms 3 m apart, joined by a 0.9 m wide corridor with a bend-free length of 3 m.
  planning::OccupancyGrid g = walled(11.0, 4.0);
  block(g, 4.0, -0.1, 7.0, 1.55);
  block(g, 4.0, 2.45, 7.0, 4.1);
  const planning::GraphFromMapOptions o;
  const auto m = planning::graph_from_map(g, o);
  EXPECT_EQ(m.rooms, 2u);
  EXPECT_GE(m.doors, 1u);
  EXPECT_EQ(planning::split_rooms(planning::GraphIndex(m.graph)).rooms.size(), 2u);
  expect_clear_and_connected(g, m, o.robot_radius);
}

TEST(GraphFromMap, SeparateRegionsAreEachConnectedAndPocketsAreLeftOut) {
  planning::OccupancyGrid g = walled(9.0, 4.0);
  block(g, 4.0, -0.1, 5.0, 4.1);                   // a solid wall: two regions
  block(g, 4.3, 1.8, 4.7, 2.2, CellState::kFree);  // a free speck inside it
  const auto m = planning::graph_from_map(g);
  EXPECT_EQ(m.regions, 2u);
  EXPECT_EQ(m.doors, 0u);
  const planning::GraphIndex index(m.graph);
  EXPECT_EQ(planning::split_rooms(index).rooms.size(), 2u);
  for (const auto& n : m.graph.nodes) EXPECT_FALSE(n.x > 4.0 && n.x < 5.0) << "node " << n.id;
}

TEST(GraphFromMap, BadMapsAreRefused) {
  const planning::GraphFromMapOptions o;
  EXPECT_EQ(error_of(planning::OccupancyGrid{}, o), "graph from map: the map is empty");
  planning::OccupancyGrid solid({0, 0}, kRes, 40, 40, CellState::kOccupied);
  EXPECT_EQ(error_of(solid, o), "graph from map: the map has no free cells");
  planning::OccupancyGrid unknown({0, 0}, kRes, 40, 40, CellState::kUnknown);
  EXPECT_EQ(error_of(unknown, o), "graph from map: the map has no free cells");
  // A 0.4 m wide room: no cell is 0.3 m from its walls.
  const std::string narrow = error_of(walled(0.4, 3.0), o);
  EXPECT_NE(narrow.find("no free cell is robot_radius 0.3"), std::string::npos) << narrow;
  // A 1 x 0.8 m room: room for the robot, but less than min_region_area of it.
  const std::string small = error_of(walled(1.0, 0.8), o);
  EXPECT_NE(small.find("no navigable region covers min_region_area"), std::string::npos) << small;
}

TEST(GraphFromMap, BadOptionsAreRefused) {
  const planning::OccupancyGrid g = two_rooms();
  auto with = [&](auto set) {
    planning::GraphFromMapOptions o;
    set(o);
    return error_of(g, o);
  };
  EXPECT_NE(with([](auto& o) { o.spacing = 0; }).find("spacing 0.000000 m must be > 0"),
            std::string::npos);
  EXPECT_NE(
      with([](auto& o) { o.spacing = std::numeric_limits<double>::quiet_NaN(); }).find("spacing"),
      std::string::npos);
  EXPECT_NE(with([](auto& o) { o.spacing = 0.01; }).find("below the map's resolution"),
            std::string::npos);
  EXPECT_NE(with([](auto& o) { o.robot_radius = -0.1; }).find("robot_radius"), std::string::npos);
  EXPECT_NE(with([](auto& o) { o.door_width = 0.5; }).find("door_width 0.500000 m must be more"),
            std::string::npos);
  EXPECT_NE(with([](auto& o) { o.max_edge_length = 0.5; }).find("max_edge_length"),
            std::string::npos);
  EXPECT_NE(with([](auto& o) { o.min_room_area = -1; }).find("min_room_area"), std::string::npos);
}
