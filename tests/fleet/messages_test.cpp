// The coordinator's decisions on the fleet's messages (components/fleet/fleet_messages.hpp),
// those planning_fleet_test does not cover: what a malformed report or share is, which room a
// robot takes from a share, which objects are still sought, when two finds are one.
#include "components/fleet/fleet_messages.hpp"

#include <gtest/gtest.h>

#include "planning/room_allocation.hpp"

namespace lookout::fleet {
namespace {

using lookout_msgs::msg::FleetReport;
using lookout_msgs::msg::FleetShare;
using lookout_msgs::msg::ObjectFound;
using lookout_msgs::msg::PlannedView;

planning::GraphIndex line_graph() {
  planning::NavigationGraph g;
  for (int i = 0; i < 4; ++i) g.nodes.push_back({10 + i, static_cast<double>(i), 0.0, false});
  for (int i = 0; i < 3; ++i) g.edges.push_back({10 + i, 11 + i});
  return planning::GraphIndex(g);
}

FleetReport report(const std::string& robot, int node) {
  FleetReport r;
  r.robot = robot;
  r.node_id = node;
  r.searching = -1;
  return r;
}

TEST(FleetMessages, AReportIsTheLedgersWithNodePositions) {
  const planning::GraphIndex g = line_graph();
  FleetReport r = report("robot2", 12);
  r.robot_time = 42.0;
  r.searching = 3;
  r.rooms_done = {1, 2};
  ObjectFound f;
  f.object = "cup";
  r.found = {f};
  const planning::RobotReport out = to_robot_report(r, g);
  EXPECT_EQ(out.robot, "robot2");
  EXPECT_EQ(out.node, 2u);  // node id 12 is the graph's third node
  EXPECT_EQ(out.robot_time, 42.0);
  ASSERT_TRUE(out.searching.has_value());
  EXPECT_EQ(*out.searching, 3);
  EXPECT_EQ(out.rooms_done, (std::vector<int>{1, 2}));
  EXPECT_EQ(out.found, (std::vector<std::string>{"cup"}));
  EXPECT_FALSE(to_robot_report(report("robot2", 12), g).searching.has_value());  // -1: none
}

TEST(FleetMessages, AMalformedReportNamesWhatIsWrong) {
  const planning::GraphIndex g = line_graph();
  try {
    to_robot_report(report("robot3", 99), g);
    FAIL() << "a node outside the graph was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("robot 'robot3'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("node 99"), std::string::npos) << e.what();
  }
  EXPECT_THROW(to_robot_report(report("", 10), g), std::invalid_argument);
}

TEST(FleetMessages, AMalformedShareNamesWhatIsWrong) {
  FleetShare s;
  s.leader = "robot1";
  s.assignments.push_back({"robot1", {1, 2}});
  s.assignments.push_back({"robot2", {3}});
  EXPECT_NO_THROW(check_share(s, {1, 2, 3}));
  try {
    check_share(s, {1, 2});
    FAIL() << "an unknown room was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("room 3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("robot2"), std::string::npos) << e.what();
  }
  FleetShare no_leader = s;
  no_leader.leader.clear();
  EXPECT_THROW(check_share(no_leader, {1, 2, 3}), std::invalid_argument);
  FleetShare nameless = s;
  nameless.assignments[1].robot.clear();
  EXPECT_THROW(check_share(nameless, {1, 2, 3}), std::invalid_argument);
  FleetShare twice = s;
  twice.assignments[1].robot = "robot1";
  EXPECT_THROW(check_share(twice, {1, 2, 3}), std::invalid_argument);
}

TEST(FleetMessages, ARobotTakesTheFirstOfItsRoomsStillOpen) {
  FleetShare m;
  m.leader = "robot1";
  m.assignments.push_back({"robot1", {4, 2, 7}});
  m.assignments.push_back({"robot2", {5}});
  const planning::FleetShare s = to_fleet_share(m);
  EXPECT_EQ(next_room(s, "robot1", {2, 4, 5, 7}), 4);
  // Room 4 finished (or taken) since the share was made: the next one in its order.
  EXPECT_EQ(next_room(s, "robot1", {2, 5, 7}), 2);
  EXPECT_EQ(next_room(s, "robot1", {5}), std::nullopt);           // never another robot's room
  EXPECT_EQ(next_room(s, "robot3", {2, 4, 5, 7}), std::nullopt);  // not in the share
}

TEST(FleetMessages, AFoundUniqueObjectIsNoLongerSoughtANonUniqueOneStays) {
  const std::vector<std::string> requested = {"cup", "book", "chair"};
  EXPECT_EQ(objects_left(requested, {"cup", "book"}, {"cup", "chair"}),
            (std::vector<std::string>{"book", "chair"}));
  EXPECT_EQ(objects_left(requested, {"cup", "book"}, {}), requested);
}

TEST(FleetMessages, TwoReportsOfOneFindAreOne) {
  ObjectFound a;
  a.object = "cup";
  a.position.x = 1.234;
  a.position.y = 5.0;
  ObjectFound b = a;
  b.position.x = 1.2341;  // the same find, reported again (another robot's copy)
  b.view_id = 7;
  EXPECT_EQ(find_key(a), find_key(b));
  ObjectFound c = a;
  c.position.x = 3.0;  // another chair, elsewhere
  EXPECT_NE(find_key(a), find_key(c));
}

TEST(FleetMessages, APlanGivesEachRoomItsCost) {
  lookout_msgs::msg::ViewPlan plan;
  auto view = [](uint32_t id, int node, int room, std::vector<std::string> objects,
                 uint8_t status) {
    PlannedView v;
    v.view_id = id;
    v.node_id = node;
    v.room_id = room;
    v.objects = std::move(objects);
    v.status = status;
    return v;
  };
  plan.views = {view(0, 10, 0, {"cup", "book"}, PlannedView::PENDING),
                view(1, 11, 0, {"book"}, PlannedView::PENDING),
                view(2, 12, 1, {"cup"}, PlannedView::DROPPED),
                view(3, 13, 1, {"book"}, PlannedView::PENDING)};
  const planning::ViewPlan p = to_view_plan(plan);
  EXPECT_EQ(p.active_view_count(), 3u);  // the dropped view is not searched
  const planning::GraphIndex g = line_graph();
  const auto jobs = planning::room_jobs(p, g);
  ASSERT_EQ(jobs.size(), 2u);
  EXPECT_EQ(jobs[0].room, 0);
  EXPECT_EQ(jobs[0].entry, 0u);
  EXPECT_EQ(jobs[0].exit, 1u);
  // 2 s per object and image: 3 objects, and the 1 m drive at 0.5 m/s between its nodes.
  EXPECT_DOUBLE_EQ(jobs[0].search_seconds, 3 * 2.0 + 2.0);
  EXPECT_EQ(jobs[1].room, 1);
  EXPECT_EQ(jobs[1].entry, 3u);
  EXPECT_DOUBLE_EQ(jobs[1].search_seconds, 2.0);
}

}  // namespace
}  // namespace lookout::fleet
