#include "planning/ilp_cover.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "planning/grid_planner.hpp"
#include "tests/planning/random_instances.hpp"
#include "tests/planning/test_maps.hpp"

namespace lookout::planning {
namespace {

TEST(IlpCoverTest, FindsTheOptimumWhereGreedyDoesNot) {
  // Classic greedy trap: greedy takes the big middle set, then needs both halves anyway.
  SetCoverInstance inst{6, {{0, 1, 2}, {3, 4, 5}, {1, 2, 3, 4}}, 1};
  EXPECT_EQ(lazy_greedy_cover(inst).chosen.size(), 3u);
  const SetCoverResult opt = ilp_cover(inst);
  EXPECT_EQ(opt.chosen.size(), 2u);
  EXPECT_TRUE(opt.uncovered.empty());
}

TEST(IlpCoverTest, GreedyNeverBeatsTheOptimum) {
  for (unsigned seed = 1; seed <= 30; ++seed) {
    const int required = 1 + static_cast<int>(seed % 2);
    const auto inst = testing::random_instance(seed, 120, 60, 20, required);
    const SetCoverResult greedy = lazy_greedy_cover(inst);
    const SetCoverResult opt = ilp_cover(inst);
    EXPECT_GE(greedy.chosen.size(), opt.chosen.size()) << seed;
    // Both leave short exactly the elements no choice could cover `required` times.
    EXPECT_EQ(greedy.uncovered, opt.uncovered) << seed;
  }
}

TEST(IlpCoverTest, SquareRoomGreedyIsOptimal) {
  PlanningProblem p;
  p.map = testing::polygon({{0, 0}, {4, 0}, {4, 4}, {0, 4}});
  p.graph.nodes = {testing::node(1, 2, 2)};
  p.objects = {testing::object_in("book", 0.5, 10.0)};
  PlannerOptions o;
  o.pan_directions = 4;
  o.horizontal_fov = 100.0 * std::numbers::pi / 180.0;
  const GridPlan greedy = plan_views(p, o);
  const GridPlan exact = plan_views(p, o, [](const SetCoverInstance& i) { return ilp_cover(i); });
  EXPECT_EQ(greedy.plan.views().size(), 4u);
  EXPECT_EQ(exact.plan.views().size(), 4u);
}

TEST(IlpCoverTest, LShapedRoomGreedyAtLeastOptimum) {
  PlanningProblem p;
  p.map = testing::polygon({{0, 0}, {6, 0}, {6, 3}, {3, 3}, {3, 6}, {0, 6}});
  p.graph.nodes = {testing::node(1, 1.5, 1.5), testing::node(2, 4.5, 1.5),
                   testing::node(3, 1.5, 4.5)};
  p.graph.edges = {{1, 2}, {1, 3}};
  p.objects = {testing::object_in("box", 0.1, 3.0), testing::object_in("big", 0.5, 8.0)};
  const GridPlan greedy = plan_views(p);
  const GridPlan exact = plan_views(p, {}, [](const SetCoverInstance& i) { return ilp_cover(i); });
  EXPECT_TRUE(exact.plan.uncovered.empty());
  EXPECT_GE(greedy.plan.room_stats[0].searches - greedy.plan.room_stats[0].tilt_views,
            exact.plan.room_stats[0].searches - exact.plan.room_stats[0].tilt_views);
}

}  // namespace
}  // namespace lookout::planning
