#include "planning/view_plan.hpp"

#include <gtest/gtest.h>

#include <random>

#include "planning/grid_planner.hpp"
#include "tests/planning/test_maps.hpp"

namespace lookout::planning {
namespace {

View view(int node, std::vector<int> objects) {
  View v;
  v.node_id = node;
  v.objects = std::move(objects);
  return v;
}

// An 8 x 4 m room seen from nodes 15 (2, 2) and 18 (6, 2), a large and a small object.
PlanningProblem two_node_room() {
  using testing::node;
  PlanningProblem p;
  p.map = testing::polygon({{0, 0}, {8, 0}, {8, 4}, {0, 4}});
  p.graph.nodes = {node(15, 2, 2), node(18, 6, 2)};
  p.graph.edges = {{15, 18}};
  p.objects = {testing::object_in("large", 0.5, 10.0), testing::object_in("small", 0.2, 3.0)};
  return p;
}

TEST(ViewPlanTest, RemovingAnObjectDropsOnlyViewsLeftEmpty) {
  ViewPlan plan({"book", "cup", "robot"},
                {view(1, {0, 1}), view(1, {1}), view(2, {2}), view(3, {1, 2}), view(3, {0})});
  EXPECT_EQ(plan.views_with(1), (std::vector<std::size_t>{0, 1, 3}));
  const std::vector<View> before = plan.views();
  const RemovalResult r = plan.remove_object("cup");
  EXPECT_EQ(r.touched, (std::vector<std::size_t>{0, 1, 3}));
  EXPECT_EQ(r.dropped, (std::vector<std::size_t>{1}));
  EXPECT_EQ(plan.views()[0].objects, (std::vector<int>{0}));
  EXPECT_EQ(plan.views()[3].objects, (std::vector<int>{2}));
  // Untouched views are unchanged.
  for (std::size_t v : {2u, 4u}) EXPECT_EQ(plan.views()[v].objects, before[v].objects);
  EXPECT_TRUE(plan.dropped(1));
  EXPECT_EQ(plan.active_view_count(), 4u);
  EXPECT_EQ(plan.active_views(), (std::vector<std::size_t>{0, 2, 3, 4}));
  EXPECT_TRUE(plan.views_with(1).empty());
  // Again: nothing to touch.
  EXPECT_TRUE(plan.remove_object(1).touched.empty());
  // Removing the robot empties views 2 and 3; node 2 leaves the node order, node 3 keeps view 4.
  EXPECT_EQ(plan.remove_object(2).dropped, (std::vector<std::size_t>{2, 3}));
  EXPECT_EQ(plan.node_order(), (std::vector<int>{1, 3}));
  EXPECT_THROW(plan.remove_object("sofa"), std::invalid_argument);
  EXPECT_THROW(plan.remove_object(7), std::out_of_range);
}

TEST(ViewPlanTest, RemovalWorkIsTheNumberOfViewsHoldingTheObject) {
  // 100000 views; object 0 is in exactly 5 of them: removal touches those 5 and nothing else.
  std::vector<View> views;
  for (int k = 0; k < 100000; ++k) views.push_back(view(k / 16, {1 + k % 3}));
  for (std::size_t k : {3u, 777u, 4242u, 50000u, 99999u}) views[k].objects.push_back(0);
  ViewPlan plan({"a", "b", "c", "d"}, views);
  const RemovalResult r = plan.remove_object(0);
  EXPECT_EQ(r.touched, (std::vector<std::size_t>{3, 777, 4242, 50000, 99999}));
  EXPECT_TRUE(r.dropped.empty());
  EXPECT_EQ(plan.active_view_count(), 100000u);
  // Removing a common object touches exactly the views indexed under it.
  EXPECT_EQ(plan.remove_object(1).touched.size(), 33334u);
}

TEST(ViewPlanTest, RemovalFromARealPlanKeepsOtherObjectsCovered) {
  GridPlan gp = plan_views(two_node_room());
  ViewPlan& plan = gp.plan;
  const std::vector<View> before = plan.views();
  const auto holding = plan.views_with(1);
  ASSERT_FALSE(holding.empty());
  const RemovalResult r = plan.remove_object("small");
  EXPECT_EQ(r.touched, holding);
  for (std::size_t v = 0; v < before.size(); ++v) {
    const bool had_small =
        std::find(before[v].objects.begin(), before[v].objects.end(), 1) != before[v].objects.end();
    if (!had_small) {
      EXPECT_EQ(plan.views()[v].objects, before[v].objects);
      EXPECT_FALSE(plan.dropped(v));
    } else {
      EXPECT_EQ(plan.dropped(v), before[v].objects == std::vector<int>{1});
    }
  }
  // Large's pairs are still all covered by views still active.
  std::set<std::size_t> large_cells;
  for (std::size_t v : plan.active_views())
    for (const auto& pair : plan.views()[v].pairs)
      if (pair.object == 0) large_cells.insert(pair.cell);
  EXPECT_EQ(large_cells.size(), gp.grid.occupied_cells().size());
}

TEST(ViewPlanTest, EachObjectKeepsItsReachThroughSortingAndRemoval) {
  View a = view(1, {2, 0, 2});
  a.reach = {1.5, 3.0, 2.5};  // object 2 twice: the farther reach stays
  View b = view(2, {1, 0});
  b.reach = {4.0, 0.5};
  ViewPlan plan({"book", "cup", "robot"}, {a, b});
  EXPECT_EQ(plan.views()[0].objects, (std::vector<int>{0, 2}));
  EXPECT_EQ(plan.views()[0].reach, (std::vector<double>{3.0, 2.5}));
  EXPECT_EQ(plan.views()[1].reach, (std::vector<double>{0.5, 4.0}));
  plan.remove_object("book");
  EXPECT_EQ(plan.views()[0].objects, (std::vector<int>{2}));
  EXPECT_EQ(plan.views()[0].reach, (std::vector<double>{2.5}));
  EXPECT_EQ(plan.views()[1].reach, (std::vector<double>{4.0}));
  View bad = view(1, {0, 1});
  bad.reach = {1.0};
  EXPECT_THROW(ViewPlan({"book", "cup"}, {bad}), std::invalid_argument);
}

TEST(ViewPlanTest, APlannedViewReachesItsObjectsPairsAndNoFarther) {
  const GridPlan gp = plan_views(two_node_room());
  const PlannerOptions options;
  ASSERT_FALSE(gp.plan.views().empty());
  for (const View& v : gp.plan.views()) {
    ASSERT_EQ(v.reach.size(), v.objects.size());
    const Eigen::Vector2d at = v.node_id == 15 ? Eigen::Vector2d(2, 2) : Eigen::Vector2d(6, 2);
    for (std::size_t k = 0; k < v.objects.size(); ++k) {
      const int o = v.objects[k];
      // Every planned cell of the object lies within the reach, which is no farther than the
      // object's distance interval allows (plus the cell's half diagonal).
      for (const auto& pair : v.pairs) {
        if (pair.object != o) continue;
        EXPECT_LE((gp.grid.centre(pair.cell) - at).norm(), v.reach[k] + 1e-9);
      }
      EXPECT_LE(v.reach[k], gp.constraints[static_cast<std::size_t>(o)].max_distance() +
                                options.cell_size * std::sqrt(0.5) + 1e-9);
      EXPECT_GT(v.reach[k], 0.0);
    }
  }
}

}  // namespace
}  // namespace lookout::planning
