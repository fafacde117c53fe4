// The planning core's two passes (PlannerOptions::second_pass): pass 1 covers every pair once, and
// pass 2, the rest of the same views, comes after all of it; whether two looks see a common place
// (looks_meet, what a later pass's look asks of an earlier hypothesis).
#include "planning/view_planning.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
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

constexpr double kDeg = std::numbers::pi / 180.0;

// Two cameras 4 m apart on the x axis, each 60 degrees wide: facing each other they see the
// space between; both facing +y they see the same wall from 3.5 m on; back to back, nothing.
TEST(LooksMeetTest, WedgesCrossWhereBothCamerasSee) {
  const LookWedge a{0.0, 0.0, 0.0, 30 * kDeg};
  EXPECT_TRUE(looks_meet(a, {4.0, 0.0, std::numbers::pi, 30 * kDeg}));
  EXPECT_TRUE(looks_meet({0.0, 0.0, 90 * kDeg, 30 * kDeg}, {4.0, 0.0, 90 * kDeg, 30 * kDeg}));
  EXPECT_FALSE(looks_meet({0.0, 0.0, std::numbers::pi, 30 * kDeg}, {4.0, 0.0, 0.0, 30 * kDeg}));
  // Side by side, facing +y: the wedges cross from 2 / tan 30 = 3.46 m ahead on, 4 m from
  // either camera; a look planned to reach 3 m does not get there, one of 4.5 m does.
  EXPECT_FALSE(
      looks_meet({0.0, 0.0, 90 * kDeg, 30 * kDeg}, {4.0, 0.0, 90 * kDeg, 30 * kDeg, 3.0}, 0.0));
  EXPECT_TRUE(
      looks_meet({0.0, 0.0, 90 * kDeg, 30 * kDeg}, {4.0, 0.0, 90 * kDeg, 30 * kDeg, 4.5}, 0.0));
}

// A narrow (zoomed) look at a hypothesis meets a wide look only where its ray passes through it,
// and the pose's margin widens both.
TEST(LooksMeetTest, ANarrowLookMeetsOnlyTheLooksItsRayCrosses) {
  const LookWedge zoomed{0.0, 0.0, 0.0, 2 * kDeg};                            // towards +x
  EXPECT_TRUE(looks_meet(zoomed, {3.0, -2.0, 90 * kDeg, 30 * kDeg}, 0.0));    // looks at (3, 0)
  EXPECT_FALSE(looks_meet(zoomed, {3.0, -2.0, -90 * kDeg, 30 * kDeg}, 0.0));  // away from it
  EXPECT_FALSE(looks_meet(zoomed, {3.0, 2.0, 90 * kDeg, 30 * kDeg}, 0.0));    // beside, away
  // 2 m beside the ray, looking along it, 34 degrees wide: the ray is 2 m off its axis, so it
  // is inside from 2 / tan 17 = 6.5 m on, within the default 20 m.
  EXPECT_TRUE(looks_meet(zoomed, {3.0, 2.0, 0.0, 17 * kDeg}, 0.0));
  EXPECT_FALSE(looks_meet(zoomed, {3.0, 2.0, 0.0, 17 * kDeg}, 0.0, 5.0));
}

}  // namespace
}  // namespace lookout::planning
