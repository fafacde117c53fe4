// The planning core's two passes (PlannerOptions::second_pass): pass 1 covers every pair once, and
// pass 2, the rest of the same views, comes after all of it.
#include "planning/view_planning.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <tuple>

#include "planning/grid_planner.hpp"
#include "tests/planning/test_maps.hpp"

namespace lookout::planning {
namespace {

using testing::node;
using testing::object_in;
using testing::polygon;

TEST(FirstPassTest, GreedyCoverOfEveryElementOnceOverTheChosenSets) {
  SetCoverResult cover;
  cover.chosen = {7, 3, 5};
  cover.contributed = {{0, 1, 2}, {0, 1}, {2, 3}};
  // {0, 1, 2} first (three new), then {2, 3} for 3; {0, 1} adds nothing once those are chosen.
  EXPECT_EQ(first_pass(cover, 4), (std::vector<bool>{true, false, true}));
}

// The 10 x 2 m corridor with a node at each end, every wall cell seen from both.
PlanningProblem corridor() {
  PlanningProblem p;
  p.map = polygon({{0, 0}, {10, 0}, {10, 2}, {0, 2}});
  p.graph.nodes = {node(1, 2.5, 1), node(2, 7.5, 1)};
  p.graph.edges = {{1, 2}};
  p.objects = {object_in("box", 0.1, 12.0)};
  return p;
}

using ViewKey = std::tuple<int, double, double>;  // node, pan, tilt

std::multiset<ViewKey> keys(const ViewPlan& plan) {
  std::multiset<ViewKey> out;
  for (const View& v : plan.views()) out.insert({v.node_id, v.pan, v.tilt});
  return out;
}

TEST(SecondPassTest, PassOneCoversEveryPairOnceAndComesFirst) {
  PlannerOptions o;
  o.views_per_pair = 2;
  const ViewPlan one = plan_views(corridor(), o).plan;
  o.second_pass = true;
  const ViewPlan two = plan_views(corridor(), o).plan;
  ASSERT_TRUE(two.uncovered.empty());
  // The same views, in another order.
  EXPECT_EQ(keys(two), keys(one));
  for (const View& v : one.views()) EXPECT_EQ(v.pass, 1);

  std::set<std::pair<int, std::size_t>> all, first;
  bool pass_two_seen = false;
  for (const View& v : two.views()) {
    for (const auto& p : v.pairs) {
      all.insert({p.object, p.cell});
      if (v.pass == 1) first.insert({p.object, p.cell});
    }
    if (v.pass == 2) pass_two_seen = true;
    EXPECT_FALSE(pass_two_seen && v.pass == 1) << "a pass 1 view after a pass 2 one";
  }
  EXPECT_TRUE(pass_two_seen);
  EXPECT_EQ(all.size(), 48u);
  EXPECT_EQ(first, all) << "pass 1 looks at every pair";
  EXPECT_LT(std::count_if(two.views().begin(), two.views().end(),
                          [](const View& v) { return v.pass == 1; }),
            static_cast<long>(two.views().size()));
}

TEST(SecondPassTest, OneViewPerPairHasNoSecondPass) {
  PlannerOptions o;
  o.second_pass = true;
  const ViewPlan plan = plan_views(corridor(), o).plan;
  ASSERT_FALSE(plan.views().empty());
  for (const View& v : plan.views()) EXPECT_EQ(v.pass, 1);
}

}  // namespace
}  // namespace lookout::planning
