// A plan repair keeps what was searched (issue 25): the pairs done views covered are left out of
// the cover for the grid and the OctoMap planner alike, and a finished room gets views only for
// an object no other room to search can hold.
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <tuple>

#include "planning/grid_planner.hpp"
#include "planning/octomap_planner.hpp"
#include "tests/planning/test_maps.hpp"

namespace lookout::planning {
namespace {

using testing::node;
using testing::object_in;
using Pair = std::pair<int, std::size_t>;  // (object, cell)

// Two 8 x 4 m rooms side by side with a doorway in the wall x = 8, two nodes in each and a door
// node in the doorway; a book seen up to 3 m and a cup seen up to 2 m, so each room needs views
// from both its nodes.
PlanningProblem two_long_rooms() {
  PlanningProblem p;
  p.map = testing::polygon({{0, 0}, {16, 0}, {16, 4}, {0, 4}});
  p.map.segments.push_back({{8, 0}, {8, 1.5}});
  p.map.segments.push_back({{8, 2.5}, {8, 4}});
  p.graph.nodes = {node(1, 2, 2), node(2, 6, 2), node(3, 8, 2, true), node(4, 10, 2),
                   node(5, 14, 2)};
  p.graph.edges = {{1, 2}, {2, 3}, {3, 4}, {4, 5}};
  p.objects = {object_in("book", 0.5, 3.0), object_in("cup", 0.5, 2.0)};
  p.start_node = 1;
  return p;
}

// The pairs `views` of `plan` searched, as PlanningProblem::searched lists them: one entry per
// node and location.
std::vector<ObjectCellPair> searched_by(const ViewPlan& plan,
                                        const std::vector<std::size_t>& views) {
  std::set<std::tuple<int, std::size_t, int>> seen;  // (object, location, node)
  for (std::size_t v : views)
    for (const auto& pair : plan.views()[v].pairs)
      for (std::size_t l : plan.locations_of(pair.cell))
        seen.insert({pair.object, l, plan.views()[v].node_id});
  std::vector<ObjectCellPair> out;
  for (const auto& [object, location, n] : seen) out.push_back({object, location});
  return out;
}

std::set<Pair> pairs_of(const ViewPlan& plan, const std::vector<std::size_t>& views) {
  std::set<Pair> out;
  for (std::size_t v : views)
    for (const auto& pair : plan.views()[v].pairs) out.insert({pair.object, pair.cell});
  return out;
}

std::vector<std::size_t> all_views(const ViewPlan& plan) {
  return plan.active_views();
}

// The first half of the plan's views in execution order: what a search got through before a
// repair.
std::vector<std::size_t> first_half(const ViewPlan& plan) {
  std::vector<std::size_t> v = plan.active_views();
  v.resize(v.size() / 2);
  return v;
}

// A repair of `before` with `done` searched: no pair already searched is planned again, and every
// pair `before` covered and no done view did is covered still.
void expect_keeps_what_was_searched(const ViewPlan& before, const std::vector<std::size_t>& done,
                                    const ViewPlan& repaired) {
  const std::set<Pair> searched = pairs_of(before, done);
  const std::set<Pair> planned = pairs_of(repaired, all_views(repaired));
  ASSERT_FALSE(searched.empty());
  for (const Pair& p : planned)
    EXPECT_FALSE(searched.count(p)) << "object " << p.first << " cell " << p.second;
  for (const Pair& p : pairs_of(before, all_views(before))) {
    if (searched.count(p)) continue;
    EXPECT_TRUE(planned.count(p)) << "object " << p.first << " cell " << p.second << " lost";
  }
  for (std::size_t v : repaired.active_views())
    EXPECT_FALSE(repaired.views()[v].pairs.empty()) << "view " << v;
  EXPECT_LT(repaired.active_view_count(), before.active_view_count());
}

}  // namespace

TEST(PlanRepairTest, TheGridPlannerPlansOnlyThePairsNotSearched) {
  PlanningProblem p = two_long_rooms();
  const ViewPlan before = plan_views(p).plan;
  ASSERT_GE(before.active_view_count(), 8u);
  const std::vector<std::size_t> done = first_half(before);
  p.searched = searched_by(before, done);
  const ViewPlan repaired = plan_views(p).plan;
  expect_keeps_what_was_searched(before, done, repaired);
  EXPECT_EQ(repaired.uncovered.size(), before.uncovered.size());
}

TEST(PlanRepairTest, APairNeedsViewsPerPairSearchesFromDifferentNodes) {
  PlannerOptions o;
  o.views_per_pair = 2;
  PlanningProblem p = two_long_rooms();
  const ViewPlan before = plan_views(p, o).plan;
  // Searched from one node, a pair still needs its second view; from two, it is covered.
  const std::vector<std::size_t> done = first_half(before);
  std::map<Pair, std::set<int>> searched_from;
  for (std::size_t v : done)
    for (const auto& pair : before.views()[v].pairs)
      searched_from[{pair.object, pair.cell}].insert(before.views()[v].node_id);
  p.searched = searched_by(before, done);
  const ViewPlan repaired = plan_views(p, o).plan;
  const std::set<Pair> planned = pairs_of(repaired, all_views(repaired));
  std::size_t once = 0, twice = 0;
  for (const Pair& pair : pairs_of(before, all_views(before))) {
    const auto at = searched_from.find(pair);
    const std::size_t nodes = at == searched_from.end() ? 0 : at->second.size();
    if (nodes >= 2) {
      ++twice;
      EXPECT_FALSE(planned.count(pair)) << "object " << pair.first << " cell " << pair.second;
    } else {
      once += nodes;
      EXPECT_TRUE(planned.count(pair)) << "object " << pair.first << " cell " << pair.second;
    }
  }
  EXPECT_GT(once, 0u);
  EXPECT_GT(twice, 0u);
}

TEST(PlanRepairTest, AFinishedRoomGetsViewsOnlyForWhatNoOtherRoomCanHold) {
  PlanningProblem p = two_long_rooms();
  const ViewPlan before = plan_views(p).plan;
  std::vector<std::size_t> room0, room1;
  for (std::size_t v : before.active_views())
    (before.views()[v].room == 0 ? room0 : room1).push_back(v);
  ASSERT_GE(room0.size(), 2u);
  ASSERT_GE(room1.size(), 2u);
  // Room 0 finished with half its views' pairs searched (what it still could hold is left over),
  // room 1 not searched: both objects can still be in room 1, so room 0 gets no view.
  std::vector<std::size_t> half0(room0.begin(), room0.begin() + room0.size() / 2);
  p.finished_rooms = {0};
  p.searched = searched_by(before, half0);
  ViewPlan repaired = plan_views(p).plan;
  ASSERT_GT(repaired.active_view_count(), 0u);
  for (std::size_t v : repaired.active_views()) EXPECT_EQ(repaired.views()[v].room, 1);
  EXPECT_EQ(repaired.room_order, (std::vector<int>{1}));

  // Room 1's cup pairs searched too: only room 0 can still hold the cup, so room 0 is planned
  // again, for the cup alone and for none of what was searched.
  std::vector<ObjectCellPair> cup_in_room1;
  for (const ObjectCellPair& s : searched_by(before, room1))
    if (s.object == 1) cup_in_room1.push_back(s);
  ASSERT_FALSE(cup_in_room1.empty());
  p.searched.insert(p.searched.end(), cup_in_room1.begin(), cup_in_room1.end());
  repaired = plan_views(p).plan;
  std::size_t in_room0 = 0;
  for (std::size_t v : repaired.active_views()) {
    const View& view = repaired.views()[v];
    if (view.room != 0) {
      EXPECT_EQ(view.objects, std::vector<int>{0}) << "room 1 searches the book only";
      continue;
    }
    ++in_room0;
    EXPECT_EQ(view.objects, std::vector<int>{1}) << "room 0 is searched again for the cup only";
  }
  EXPECT_GT(in_room0, 0u);
  const std::set<Pair> searched = pairs_of(before, half0);
  std::set<Pair> cup_left;  // the cup's pairs in room 0 that no done view covered
  for (const Pair& pair : pairs_of(before, room0))
    if (pair.first == 1 && !searched.count(pair)) cup_left.insert(pair);
  std::set<Pair> cup_again;
  for (const Pair& pair : pairs_of(repaired, all_views(repaired)))
    if (pair.first == 1) cup_again.insert(pair);
  EXPECT_EQ(cup_again, cup_left);

  p.finished_rooms = {2};
  try {
    plan_views(p);
    ADD_FAILURE() << "finished room 2 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("finished room 2 is not in the graph"), std::string::npos)
        << e.what();
  }
  p.finished_rooms = {};
  p.searched = {{2, 0}};
  EXPECT_THROW(plan_views(p), std::invalid_argument) << "a searched pair of object 2 of 2";
}

namespace {

constexpr double kRes = 0.05;

// Marks every voxel whose centre lies in [lo, hi] (per axis) occupied or free.
void fill(octomap::OcTree& t, Eigen::Vector3d lo, Eigen::Vector3d hi, bool occupied) {
  for (double x = lo.x() + kRes / 2; x < hi.x(); x += kRes)
    for (double y = lo.y() + kRes / 2; y < hi.y(); y += kRes)
      for (double z = lo.z() + kRes / 2; z < hi.z(); z += kRes)
        t.updateNode(
            octomap::point3d(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)),
            occupied);
}

}  // namespace

TEST(PlanRepairTest, TheOctoMapPlannerPlansOnlyThePairsNotSearched) {
  // A 6 x 4 m room: floor, walls and two tables, nodes 4 m apart; locations stay between plans.
  octomap::OcTree tree(kRes);
  fill(tree, {0, 0, 0}, {6, 4, 2.5}, false);
  fill(tree, {0, 0, -0.05}, {6, 4, 0}, true);
  fill(tree, {0, 0, 0}, {0.05, 4, 2.5}, true);
  fill(tree, {5.95, 0, 0}, {6, 4, 2.5}, true);
  fill(tree, {0, 0, 0}, {6, 0.05, 2.5}, true);
  fill(tree, {0, 3.95, 0}, {6, 4, 2.5}, true);
  fill(tree, {0.5, 0.5, 0.70}, {1.1, 1.1, 0.75}, true);
  fill(tree, {4.9, 2.9, 0.70}, {5.5, 3.5, 0.75}, true);
  PlanningProblem p;
  p.map = testing::polygon({{0, 0}, {6, 0}, {6, 4}, {0, 4}});
  p.graph.nodes = {node(1, 1, 2), node(2, 5, 2)};
  p.graph.edges = {{1, 2}};
  p.objects = {object_in("book", 0.5, 3.0)};
  const OctoMapPlan op = plan_views_octomap(p, tree);
  const ViewPlan& before = op.plan;
  ASSERT_EQ(before.cell_locations.size(), op.cells.size());
  ASSERT_GE(before.active_view_count(), 4u);
  const std::vector<std::size_t> done = first_half(before);
  p.searched = searched_by(before, done);
  const OctoMapPlan repaired = plan_views_octomap(p, tree);
  expect_keeps_what_was_searched(before, done, repaired.plan);
}

}  // namespace lookout::planning
