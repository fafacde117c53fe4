// The exhaustive baseline: every node, every pan direction, every object, in execution order.
#include <gtest/gtest.h>

#include <set>

#include "planning/exhaustive_planner.hpp"

using namespace lookout::planning;

TEST(ExhaustivePlanner, EveryNodeEveryDirectionEveryObject) {
  PlanningProblem p;
  auto seg = [](double x0, double y0, double x1, double y1) {
    return LineSegment{Eigen::Vector2d(x0, y0), Eigen::Vector2d(x1, y1)};
  };
  p.map.segments = {seg(0, 0, 6, 0), seg(6, 0, 6, 4), seg(6, 4, 0, 4), seg(0, 4, 0, 0)};
  p.graph.nodes = {{1, 1.0, 2.0, false}, {2, 3.0, 2.0, true}, {3, 5.0, 2.0, false}};
  p.graph.edges = {{1, 2}, {2, 3}};
  ObjectModel book, cup;
  book.name = "book";
  book.width = 0.25;
  book.height = 0.2;
  cup.name = "cup";
  cup.width = 0.1;
  cup.height = 0.14;
  p.objects = {book, cup};
  p.start_node = 3;
  PlannerOptions o;
  o.pan_directions = 8;
  const ViewPlan plan = ExhaustiveViewPlanner(o).plan(p);
  // Two rooms (the door node splits them), 8 views at each non-door node.
  ASSERT_EQ(plan.views().size(), 16u);
  std::set<double> pans;
  for (const auto& v : plan.views()) {
    EXPECT_NE(v.node_id, 2);  // the door node
    EXPECT_EQ(v.objects.size(), 2u);
    EXPECT_EQ(v.tilt, 0.0);
    pans.insert(v.pan);
  }
  EXPECT_EQ(pans.size(), 8u);
  // Execution order starts where the robot is.
  EXPECT_EQ(plan.views().front().node_id, 3);
  EXPECT_EQ(plan.node_order(), (std::vector<int>{3, 1}));
  ASSERT_EQ(plan.room_stats.size(), 2u);
  EXPECT_EQ(plan.room_stats[0].searches + plan.room_stats[1].searches, 16);
}
