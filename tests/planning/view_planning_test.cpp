// The planning core the grid, OctoMap and exhaustive planners share (issue 22): the problem's
// rooms, the per-room loop and the plan in execution order, the cover step over a hand-made
// coverage model, and the one rule for several views per pair.
#include "planning/view_planning.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "tests/planning/test_maps.hpp"

namespace lookout::planning {
namespace {

using testing::node;

// Two rooms joined by a door node: nodes 1 and 2 are room 0, node 4 is room 1.
PlanningProblem two_rooms() {
  PlanningProblem p;
  p.graph.nodes = {node(1, 0, 0), node(2, 2, 0), node(3, 4, 0, true), node(4, 6, 0)};
  p.graph.edges = {{1, 2}, {2, 3}, {3, 4}};
  p.objects = {testing::object_in("book", 0.5, 5.0), testing::object_in("cup", 0.5, 2.0)};
  return p;
}

TEST(SearchRoomsTest, RoomsStartNodeAndRoomsToSearch) {
  PlanningProblem p = two_rooms();
  const SearchRooms all(p);
  ASSERT_EQ(all.rooms.rooms.size(), 2u);
  EXPECT_EQ(all.start, 0u);  // the first non-door node
  EXPECT_EQ(all.searched, (std::vector<bool>{true, true}));
  EXPECT_EQ(all.node_ids(), (std::vector<int>{1, 2, 3, 4}));
  p.start_node = 4;
  p.rooms = {1};
  const SearchRooms one(p);
  EXPECT_EQ(one.start, 3u);
  EXPECT_EQ(one.searched, (std::vector<bool>{false, true}));
  p.start_node = 7;
  EXPECT_THROW(SearchRooms{p}, std::invalid_argument);
  p.start_node.reset();
  p.rooms = {2};
  EXPECT_THROW(SearchRooms{p}, std::invalid_argument);
  p = two_rooms();
  p.graph.edges.push_back({1, 9});
  EXPECT_THROW(SearchRooms{p}, std::invalid_argument);
}

View view_at(const SearchRooms& s, std::size_t n, int room, double pan, double tilt) {
  View v;
  v.node_id = s.graph.node(n).id;
  v.room = room;
  v.pan = pan;
  v.tilt = tilt;
  v.objects = {0};
  return v;
}

TEST(PlanRoomsTest, PlansEachSearchedRoomAndOrdersItsViews) {
  PlanningProblem p = two_rooms();
  p.start_node = 4;
  const SearchRooms s(p);
  std::vector<int> planned;
  auto planner = [&](const Room& room, RoomStats& st) {
    planned.push_back(room.id);
    st.pairs = 7;
    RoomPlan out;
    // Made against the sweep order: the plan sweeps each node by pan, then tilt.
    for (std::size_t n : room.nodes)
      for (double pan : {1.0, -1.0})
        for (double tilt : {0.3, 0.0}) out.views[n].push_back(view_at(s, n, room.id, pan, tilt));
    out.uncovered.push_back({1, static_cast<std::size_t>(room.id)});
    return out;
  };
  const ViewPlan plan = plan_rooms(s, p.objects, planner);
  EXPECT_EQ(planned, (std::vector<int>{0, 1}));
  EXPECT_EQ(plan.object_names(), (std::vector<std::string>{"book", "cup"}));
  // From node 4 its own room first, then room 0 nearest node first.
  EXPECT_EQ(plan.room_order, (std::vector<int>{1, 0}));
  EXPECT_EQ(plan.node_order(), (std::vector<int>{4, 2, 1}));
  ASSERT_EQ(plan.views().size(), 12u);
  const std::vector<std::pair<double, double>> sweep = {
      {-1.0, 0.0}, {-1.0, 0.3}, {1.0, 0.0}, {1.0, 0.3}};
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(plan.views()[k].node_id, 4);
    EXPECT_EQ(plan.views()[k].pan, sweep[k].first);
    EXPECT_EQ(plan.views()[k].tilt, sweep[k].second);
  }
  ASSERT_EQ(plan.room_stats.size(), 2u);
  EXPECT_EQ(plan.room_stats[0].room, 0);
  EXPECT_EQ(plan.room_stats[0].nodes, 2);
  EXPECT_EQ(plan.room_stats[0].nodes_used, 2);
  EXPECT_EQ(plan.room_stats[0].searches, 8);
  EXPECT_EQ(plan.room_stats[0].pairs, 7);
  EXPECT_EQ(plan.room_stats[1].searches, 4);
  EXPECT_EQ(plan.uncovered, (std::vector<ObjectCellPair>{{1, 0}, {1, 1}}));

  // A room the problem does not search is not planned, but still counted.
  p.rooms = {0};
  planned.clear();
  const ViewPlan part = plan_rooms(SearchRooms(p), p.objects, planner);
  EXPECT_EQ(planned, (std::vector<int>{0}));
  EXPECT_EQ(part.room_order, (std::vector<int>{0}));
  EXPECT_EQ(part.room_stats[1].room, 1);
  EXPECT_EQ(part.room_stats[1].nodes, 1);
  EXPECT_EQ(part.room_stats[1].searches, 0);
  EXPECT_EQ(part.room_stats[1].pairs, 0);
}

// Pairs 0 to 4, pair k named (object k % 2, cell 10 + k). Node k of the room sees at direction d
// the pairs seen[k][d]; pair 4 is seen by none. A chosen view is one level view of its pairs plus
// a tilt view for pair 3.
class TableModel final : public CoverageModel {
 public:
  std::vector<std::vector<std::vector<std::uint32_t>>> seen = {{{0, 1}, {2}, {}, {}},
                                                               {{}, {}, {2, 3}, {}}};
  std::size_t pair_count() const override { return 5; }
  ObjectCellPair pair(std::uint32_t id) const override {
    return {static_cast<int>(id % 2), 10 + static_cast<std::size_t>(id)};
  }
  void seen_from(std::size_t k, SeenPairs& per_direction) const override {
    for (std::size_t d = 0; d < seen[k].size(); ++d)
      for (std::uint32_t id : seen[k][d]) per_direction[d].push_back({id, 0.0});
  }
  std::vector<View> tilt_views(std::size_t, double,
                               const std::vector<std::uint32_t>& pairs) const override {
    std::vector<View> out(1);
    for (std::uint32_t id : pairs) {
      out[0].pairs.push_back(pair(id));
      if (id != 3) continue;
      View up;
      up.tilt = 0.5;
      up.tilt_view = true;
      up.pairs = {pair(id)};
      out.push_back(up);
    }
    return out;
  }
};

TEST(CoverRoomTest, CoversThePairsOfTheModelAndNamesTheirObjects) {
  PlanningProblem p;
  p.graph.nodes = {node(5, 0, 0), node(6, 3, 0)};
  p.graph.edges = {{5, 6}};
  const SearchRooms s(p);
  PlannerOptions o;
  o.pan_directions = 4;
  RoomStats st;
  const RoomPlan planned =
      cover_room(s.rooms.rooms[0], s.graph, TableModel{}, o, lazy_greedy_cover, st);
  EXPECT_EQ(st.candidate_views, 3);
  EXPECT_EQ(st.pairs, 5);
  EXPECT_EQ(st.uncovered_pairs, 1);
  EXPECT_EQ(st.tilt_views, 1);
  EXPECT_EQ(planned.uncovered, (std::vector<ObjectCellPair>{{0, 14}}));
  // Node 5 looks east for pairs 0 and 1; node 6 west for 2 and 3, and up for 3.
  ASSERT_EQ(planned.views.size(), 2u);
  const std::vector<View>& east = planned.views.at(0);
  ASSERT_EQ(east.size(), 1u);
  EXPECT_EQ(east[0].node_id, 5);
  EXPECT_EQ(east[0].room, 0);
  EXPECT_EQ(east[0].pan, candidate_pan(0, 4));
  EXPECT_EQ(east[0].objects, (std::vector<int>{0, 1}));
  EXPECT_EQ(east[0].pairs, (std::vector<ObjectCellPair>{{0, 10}, {1, 11}}));
  const std::vector<View>& west = planned.views.at(1);
  ASSERT_EQ(west.size(), 2u);
  EXPECT_EQ(west[0].node_id, 6);
  EXPECT_EQ(west[0].pan, candidate_pan(2, 4));
  EXPECT_FALSE(west[0].tilt_view);
  EXPECT_EQ(west[0].objects, (std::vector<int>{0, 1}));
  EXPECT_TRUE(west[1].tilt_view);
  EXPECT_EQ(west[1].pan, candidate_pan(2, 4));
  EXPECT_EQ(west[1].objects, (std::vector<int>{1}));
}

TEST(CandidateViewsTest, SeveralViewsPerPairTakeTheMostCentralDirection) {
  PlannerOptions o;
  o.pan_directions = 4;
  // Pair 0 is seen most centrally at direction 1, pair 1 at direction 0, pair 2 equally at both.
  auto seen = [](std::size_t, SeenPairs& per_direction) {
    per_direction[0] = {{0, 0.3}, {1, 0.1}, {2, 0.2}};
    per_direction[1] = {{0, 0.1}, {1, 0.3}, {2, 0.2}};
  };
  const CandidateViews every = candidate_views({7}, seen, o);
  ASSERT_EQ(every.views.size(), 2u);
  EXPECT_EQ(every.pairs[0], (std::vector<std::uint32_t>{0, 1, 2}));
  EXPECT_EQ(every.pairs[1], (std::vector<std::uint32_t>{0, 1, 2}));
  o.views_per_pair = 2;
  const CandidateViews one_each = candidate_views({7, 8}, seen, o);
  ASSERT_EQ(one_each.views.size(), 4u);
  const std::vector<std::uint32_t> at_0 = {1}, at_1 = {0, 2};
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(one_each.views[k].node, k < 2 ? 7u : 8u);
    EXPECT_EQ(one_each.views[k].direction, static_cast<int>(k % 2));
    EXPECT_EQ(one_each.pairs[k], k % 2 == 0 ? at_0 : at_1);
  }
}

}  // namespace
}  // namespace lookout::planning
