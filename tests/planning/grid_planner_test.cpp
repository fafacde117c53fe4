#include "planning/grid_planner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "planning/exhaustive_planner.hpp"
#include "tests/planning/generated_maps.hpp"
#include "tests/planning/test_maps.hpp"

namespace lookout::planning {
namespace {

using testing::node;
using testing::object_in;
using testing::polygon;

std::set<int> nodes_used(const ViewPlan& plan) {
  std::set<int> out;
  for (std::size_t v : plan.active_views()) out.insert(plan.views()[v].node_id);
  return out;
}

// The 4 m square room with one node in the middle, 4 pan directions and a 100 degree field of
// view: each wall needs the view facing it, and nothing else is needed.
PlanningProblem square_room() {
  PlanningProblem p;
  p.map = polygon({{0, 0}, {4, 0}, {4, 4}, {0, 4}});
  p.graph.nodes = {node(1, 2, 2)};
  p.objects = {object_in("book", 0.5, 10.0)};
  return p;
}

PlannerOptions square_options() {
  PlannerOptions o;
  o.pan_directions = 4;
  o.horizontal_fov = 100.0 * std::numbers::pi / 180.0;
  return o;
}

TEST(GridPlannerTest, SquareRoomNeedsOneViewPerWall) {
  const GridPlan gp = plan_views(square_room(), square_options());
  const ViewPlan& plan = gp.plan;
  ASSERT_EQ(plan.views().size(), 4u);
  std::vector<double> pans;
  for (const View& v : plan.views()) {
    EXPECT_EQ(v.node_id, 1);
    EXPECT_EQ(v.objects, (std::vector<int>{0}));
    EXPECT_DOUBLE_EQ(v.tilt, 0.0);
    pans.push_back(v.pan);
  }
  std::sort(pans.begin(), pans.end());
  const double pi = std::numbers::pi;
  EXPECT_NEAR(pans[0], -pi / 2, 1e-12);
  EXPECT_NEAR(pans[1], 0.0, 1e-12);
  EXPECT_NEAR(pans[2], pi / 2, 1e-12);
  EXPECT_NEAR(pans[3], pi, 1e-12);
  EXPECT_TRUE(plan.uncovered.empty());
  ASSERT_EQ(plan.room_stats.size(), 1u);
  EXPECT_EQ(plan.room_stats[0].pairs, 32);
  EXPECT_EQ(plan.room_stats[0].searches, 4);
  EXPECT_EQ(plan.room_stats[0].nodes_used, 1);
  EXPECT_EQ(plan.room_stats[0].tilt_views, 0);  // the nearest wall cell is exactly 2 m away
  // 49 free cells plus half of the 32 wall cells, 0.25 m2 each.
  EXPECT_DOUBLE_EQ(plan.room_stats[0].area, (49 + 16) * 0.25);
  // Every pair of the plan is a wall cell seen by its view.
  std::size_t covered = 0;
  for (const View& v : plan.views()) {
    covered += v.pairs.size();
    for (const auto& p : v.pairs) {
      EXPECT_TRUE(gp.grid.occupied(p.cell));
      EXPECT_TRUE(in_field_of_view({2, 2}, v.pan, square_options().horizontal_fov / 2,
                                   gp.grid.centre(p.cell)));
    }
  }
  EXPECT_EQ(covered, 32u);
}

TEST(GridPlannerTest, TiltViewsOnlyForCellsWithinTheTiltDistance) {
  PlannerOptions o = square_options();
  o.tilt_distance = 2.3;  // mid-wall cells (2 to 2.24 m) are near, corners (2.83 m) are not
  o.image_height = 100;   // vertical field of view 40.8 degrees
  const GridPlan gp = plan_views(square_room(), o);
  int tilt_views = 0;
  for (const View& v : gp.plan.views()) {
    if (!v.tilt_view) continue;
    ++tilt_views;
    EXPECT_NE(v.tilt, 0.0);
    for (const auto& p : v.pairs)
      EXPECT_LT((gp.grid.centre(p.cell) - Eigen::Vector2d(2, 2)).norm(), 2.3);
  }
  // Each wall view gets one view up and one down (bounds at about +-25 degrees, v/2 = 20.4).
  EXPECT_EQ(tilt_views, 8);
  EXPECT_EQ(gp.plan.room_stats[0].searches, 12);
  EXPECT_EQ(gp.plan.room_stats[0].tilt_views, 8);
  // Views of one node stay together, sorted by pan.
  const auto order = gp.plan.node_order();
  EXPECT_EQ(order, (std::vector<int>{1}));
}

TEST(GridPlannerTest, CorridorWithTwoNodes) {
  // 10 x 2 m corridor, walls on cell centres: 48 wall cells. An object seen up to 3 m.
  PlanningProblem p;
  p.map = polygon({{0, 0}, {10, 0}, {10, 2}, {0, 2}});
  p.graph.nodes = {node(1, 2.5, 1), node(2, 7.5, 1)};
  p.graph.edges = {{1, 2}};
  p.objects = {object_in("box", 0.1, 3.0)};
  GridPlan gp = plan_views(p);
  EXPECT_TRUE(gp.plan.uncovered.empty());
  EXPECT_EQ(nodes_used(gp.plan), (std::set<int>{1, 2}));
  EXPECT_EQ(gp.plan.node_order(), (std::vector<int>{1, 2}));
  EXPECT_EQ(gp.plan.room_stats[0].pairs, 48);
  // With node 1 alone, the 23 cells beyond 3 m of it (x >= 5.5 on the long walls and the east
  // end wall) cannot be covered.
  p.graph.nodes = {node(1, 2.5, 1)};
  p.graph.edges.clear();
  gp = plan_views(p);
  EXPECT_EQ(gp.plan.uncovered.size(), 23u);
  for (const auto& pair : gp.plan.uncovered)
    EXPECT_GT((gp.grid.centre(pair.cell) - Eigen::Vector2d(2.5, 1)).norm(), 3.0);
  EXPECT_EQ(gp.plan.room_stats[0].uncovered_pairs, 23);
}

TEST(GridPlannerTest, StartNodeDecidesExecutionOrder) {
  PlanningProblem p;
  p.map = polygon({{0, 0}, {10, 0}, {10, 2}, {0, 2}});
  p.graph.nodes = {node(1, 2.5, 1), node(2, 7.5, 1)};
  p.graph.edges = {{1, 2}};
  p.objects = {object_in("box", 0.1, 3.0)};
  p.start_node = 2;
  EXPECT_EQ(plan_views(p).plan.node_order(), (std::vector<int>{2, 1}));
  p.start_node = 99;
  EXPECT_THROW(plan_views(p), std::invalid_argument);
}

TEST(GridPlannerTest, LShapedRoomNeedsEveryArm) {
  PlanningProblem p;
  p.map = polygon({{0, 0}, {6, 0}, {6, 3}, {3, 3}, {3, 6}, {0, 6}});
  p.graph.nodes = {node(1, 1.5, 1.5), node(2, 4.5, 1.5), node(3, 1.5, 4.5)};
  p.graph.edges = {{1, 2}, {1, 3}};
  p.objects = {object_in("box", 0.1, 3.0)};
  const GridPlan gp = plan_views(p);
  EXPECT_TRUE(gp.plan.uncovered.empty());
  // The far end walls of the arms are only within 3 m of their arm's node, the corner (0, 0)
  // only of node 1.
  EXPECT_EQ(nodes_used(gp.plan), (std::set<int>{1, 2, 3}));
  // Nearest first from node 1: both arms are 3 m away, the lower index (node 2) goes first.
  EXPECT_EQ(gp.plan.node_order(), (std::vector<int>{1, 2, 3}));
}

TEST(GridPlannerTest, DistanceConstraintsNeedViewsFromBothNodes) {
  // The paper's Figure 2: an 8 x 4 m room, nodes at (2, 2) and (6, 2). The large object is seen
  // across the room, the small one only within 3 m.
  PlanningProblem p;
  p.map = polygon({{0, 0}, {8, 0}, {8, 4}, {0, 4}});
  p.graph.nodes = {node(15, 2, 2), node(18, 6, 2)};
  p.graph.edges = {{15, 18}};
  p.objects = {object_in("large", 0.5, 10.0)};
  const GridPlan large_only = plan_views(p);
  EXPECT_TRUE(large_only.plan.uncovered.empty());

  p.objects.push_back(object_in("small", 0.2, 3.0));
  const GridPlan both = plan_views(p);
  EXPECT_TRUE(both.plan.uncovered.empty());
  EXPECT_EQ(nodes_used(both.plan), (std::set<int>{15, 18}));
  EXPECT_GT(both.plan.active_view_count(), large_only.plan.active_view_count());
  // The right-hand wall (x = 8) is searched for the small object from node 18 only, and some of
  // it for the large one from node 15.
  std::set<int> small_nodes_right, large_nodes_right;
  for (const View& v : both.plan.views()) {
    for (const auto& pair : v.pairs) {
      if (std::abs(both.grid.centre(pair.cell).x() - 8.0) > 1e-9) continue;
      (pair.object == 1 ? small_nodes_right : large_nodes_right).insert(v.node_id);
    }
  }
  EXPECT_EQ(small_nodes_right, (std::set<int>{18}));
  // Every view lists exactly the objects of its pairs.
  for (const View& v : both.plan.views()) {
    std::set<int> objs;
    for (const auto& pair : v.pairs) objs.insert(pair.object);
    EXPECT_EQ(std::vector<int>(objs.begin(), objs.end()), v.objects);
  }
}

// Two 4 x 4 rooms side by side sharing the wall x = 4, with a door node in the wall; the robot
// starts in the east room (room 0).
PlanningProblem two_rooms() {
  PlanningProblem p;
  p.map = polygon({{0, 0}, {8, 0}, {8, 4}, {0, 4}});
  p.map.segments.push_back({{4, 0}, {4, 1.5}});
  p.map.segments.push_back({{4, 2.5}, {4, 4}});
  p.graph.nodes = {node(1, 6, 2), node(2, 2, 2), node(3, 4, 2, true)};
  p.graph.edges = {{1, 3}, {3, 2}};
  p.objects = {object_in("book", 0.5, 10.0)};
  p.start_node = 1;
  return p;
}

TEST(GridPlannerTest, RoomsArePlannedSeparatelyAndOrderedNextClosestFirst) {
  PlanningProblem p = two_rooms();
  const GridPlan gp = plan_views(p);
  ASSERT_EQ(gp.rooms.rooms.size(), 2u);
  EXPECT_EQ(gp.plan.room_order, (std::vector<int>{0, 1}));
  EXPECT_EQ(gp.plan.node_order(), (std::vector<int>{1, 2}));
  for (const View& v : gp.plan.views()) {
    for (const auto& pair : v.pairs) EXPECT_EQ(gp.room_of_cell[pair.cell], v.room);
    EXPECT_EQ(v.room, v.node_id == 1 ? 0 : 1);
  }
  // Starting in the other room reverses the order.
  p.start_node = 2;
  EXPECT_EQ(plan_views(p).plan.node_order(), (std::vector<int>{2, 1}));
}

TEST(GridPlannerTest, RequestedRoomsAreTheOnlyOnesPlanned) {
  // The exhaustive baseline honours the rooms too.
  PlanningProblem p = two_rooms();
  const GridViewPlanner grid;
  const ExhaustiveViewPlanner exhaustive;
  for (const ViewPlanner* planner :
       {static_cast<const ViewPlanner*>(&grid), static_cast<const ViewPlanner*>(&exhaustive)}) {
    SCOPED_TRACE(planner->name());
    p.rooms = {1};
    const ViewPlan plan = planner->plan(p);
    ASSERT_GT(plan.active_view_count(), 0u);
    EXPECT_EQ(plan.room_order, (std::vector<int>{1}));
    for (const View& v : plan.views()) EXPECT_EQ(v.node_id, 2);
    p.rooms = {0, 1};
    EXPECT_EQ(planner->plan(p).room_order, (std::vector<int>{0, 1}));
    p.rooms = {2};
    try {
      planner->plan(p);
      ADD_FAILURE() << "room 2 accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("room 2 is not in the graph"), std::string::npos)
          << e.what();
    }
  }
}

TEST(GridPlannerTest, GridFromLaserScansCanReplaceTheLineMap) {
  PlanningProblem p = square_room();
  OccupancyGrid grid = rasterize(p.map, 0.5);
  p.map.segments.clear();
  p.grid = grid;
  const GridPlan gp = plan_views(p, square_options());
  EXPECT_EQ(gp.plan.views().size(), 4u);
  p.grid.reset();
  EXPECT_THROW(plan_views(p, square_options()), std::invalid_argument);
}

TEST(GridPlannerTest, BadInputIsAClearError) {
  auto message = [](const PlanningProblem& p, const PlannerOptions& o) -> std::string {
    try {
      plan_views(p, o);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  PlanningProblem p = square_room();
  p.graph.nodes.clear();
  EXPECT_NE(message(p, {}).find("no nodes"), std::string::npos);
  p = square_room();
  p.graph.edges = {{1, 5}};
  EXPECT_NE(message(p, {}).find("missing node 5"), std::string::npos);
  p = square_room();
  p.graph.nodes.push_back(node(2, 20, 2));
  EXPECT_NE(message(p, {}).find("outside the map"), std::string::npos);
  p = square_room();
  p.objects = {object_in("cup", 3.0, 2.0)};
  EXPECT_NE(message(p, {}).find("'cup'"), std::string::npos);
  PlannerOptions o;
  o.cell_size = 0.0;
  EXPECT_NE(message(square_room(), o).find("cell_size"), std::string::npos);
}

}  // namespace
}  // namespace lookout::planning

namespace lookout::planning {
namespace {

TEST(GridPlannerTest, GeneratedBuildingIsPlannedRoomByRoom) {
  testing::BuildingSpec spec;
  spec.rooms_x = 3;
  spec.rooms_y = 3;
  const PlanningProblem p = testing::generate_building(spec, 3);
  const GridPlan gp = plan_views(p);
  ASSERT_EQ(gp.rooms.rooms.size(), 9u);
  std::vector<int> order = gp.plan.room_order;
  std::sort(order.begin(), order.end());
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7, 8}));
  // Views of a node are consecutive, and of a room too.
  std::set<int> finished_nodes, finished_rooms;
  int node = -1, room = -1;
  for (const View& v : gp.plan.views()) {
    if (v.node_id != node) {
      EXPECT_FALSE(finished_nodes.count(v.node_id)) << v.node_id;
      if (node != -1) finished_nodes.insert(node);
      node = v.node_id;
    }
    if (v.room != room) {
      EXPECT_FALSE(finished_rooms.count(v.room)) << v.room;
      if (room != -1) finished_rooms.insert(room);
      room = v.room;
    }
    for (const auto& pair : v.pairs) EXPECT_EQ(gp.room_of_cell[pair.cell], v.room);
  }
  // Every pair is either planned or reported uncovered, never both.
  std::size_t pairs = 0, planned = 0;
  for (const auto& st : gp.plan.room_stats) pairs += static_cast<std::size_t>(st.pairs);
  std::set<std::pair<int, std::size_t>> seen;
  for (const View& v : gp.plan.views())
    if (!v.tilt_view)
      for (const auto& pair : v.pairs) seen.insert({pair.object, pair.cell});
  planned = seen.size();
  for (const auto& pair : gp.plan.uncovered) EXPECT_FALSE(seen.count({pair.object, pair.cell}));
  EXPECT_EQ(planned + gp.plan.uncovered.size(), pairs);
}

}  // namespace
}  // namespace lookout::planning
