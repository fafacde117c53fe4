#include "planning/room_allocation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>
#include <numeric>
#include <random>

#include "tests/planning/test_maps.hpp"

namespace lookout::planning {
namespace {

using testing::node;

// Nodes 0..n-1 on a line, 1 m apart, each its own room (ids = positions).
GraphIndex line(int n) {
  NavigationGraph g;
  for (int i = 0; i < n; ++i) g.nodes.push_back(node(i, i, 0));
  for (int i = 0; i + 1 < n; ++i) g.edges.push_back({i, i + 1});
  return GraphIndex(g);
}

RoomJob job(int room, std::size_t at, double seconds) {
  return {room, at, at, seconds};
}

std::vector<int> all_rooms(const RoomAllocation& a) {
  std::vector<int> rooms;
  for (const RobotRoute& r : a.routes) rooms.insert(rooms.end(), r.rooms.begin(), r.rooms.end());
  std::sort(rooms.begin(), rooms.end());
  return rooms;
}

TEST(RoomAllocationTest, OneRobotTakesEveryRoomAndItsFinishIsTheRoute) {
  const GraphIndex g = line(6);
  const std::vector<RoomJob> jobs{job(1, 1, 10), job(3, 3, 20), job(5, 5, 30)};
  const RobotStart robot{"r1", 0, 0.0};
  const AllocationOptions options;  // 0.5 m/s
  const RoomAllocation a = allocate_rooms(g, jobs, {robot}, options);
  ASSERT_EQ(a.routes.size(), 1u);
  EXPECT_EQ(a.routes[0].rooms, (std::vector<int>{1, 3, 5}));
  // 5 m of travel at 0.5 m/s and 60 s of search.
  EXPECT_DOUBLE_EQ(a.makespan, 70.0);
  EXPECT_DOUBLE_EQ(route_finish_seconds(g, jobs, robot, a.routes[0].rooms, options.speed), 70.0);
  EXPECT_TRUE(a.unreachable.empty());
}

TEST(RoomAllocationTest, TwoRobotsAtBothEndsTakeTheirOwnHalf) {
  const GraphIndex g = line(11);
  std::vector<RoomJob> jobs;
  for (int i = 1; i <= 9; ++i) jobs.push_back(job(i, static_cast<std::size_t>(i), 10));
  const std::vector<RobotStart> robots{{"left", 0, 0.0}, {"right", 10, 0.0}};
  for (AllocationRule rule : {AllocationRule::Greedy, AllocationRule::SequentialAuction}) {
    AllocationOptions options;
    options.rule = rule;
    const RoomAllocation a = allocate_rooms(g, jobs, robots, options);
    EXPECT_EQ(all_rooms(a), (std::vector<int>{1, 2, 3, 4, 5, 6, 7, 8, 9})) << to_string(rule);
    for (int room : a.routes[0].rooms) EXPECT_LE(room, 5) << to_string(rule);
    for (int room : a.routes[1].rooms) EXPECT_GE(room, 5) << to_string(rule);
    // One robot alone: 9 m and 90 s; the two halves: 5 rooms and 5 m at most.
    EXPECT_LE(a.makespan, 60.0 + 1e-9) << to_string(rule);
  }
}

// Greedy sends the robot free first to the nearest room whatever it costs; the auction weighs
// the rooms' search times. Two robots at 0; a long room next to them and short ones beyond.
TEST(RoomAllocationTest, TheAuctionBalancesWhereGreedyDoesNot) {
  const GraphIndex g = line(8);
  const std::vector<RoomJob> jobs{job(1, 1, 100), job(2, 2, 100), job(3, 3, 10), job(4, 4, 10),
                                  job(5, 5, 10),  job(6, 6, 10),  job(7, 7, 10)};
  const std::vector<RobotStart> robots{{"a", 0, 0.0}, {"b", 0, 0.0}};
  AllocationOptions greedy;
  greedy.rule = AllocationRule::Greedy;
  const RoomAllocation g_alloc = allocate_rooms(g, jobs, robots, greedy);
  const RoomAllocation a_alloc = allocate_rooms(g, jobs, robots, {});
  EXPECT_EQ(all_rooms(a_alloc), (std::vector<int>{1, 2, 3, 4, 5, 6, 7}));
  // Work is 250 s: no split beats 125 s; the auction gets within a leg or two of it.
  EXPECT_GE(a_alloc.makespan, 125.0);
  EXPECT_LT(a_alloc.makespan, g_alloc.makespan) << a_alloc.makespan << " vs " << g_alloc.makespan;
  EXPECT_LE(a_alloc.makespan, 150.0);
}

TEST(RoomAllocationTest, ReadyTimeDelaysARobot) {
  const GraphIndex g = line(5);
  const std::vector<RoomJob> jobs{job(1, 1, 10), job(3, 3, 10)};
  // "busy" stands beside both rooms but is still searching for 1000 s: "free" takes both.
  const std::vector<RobotStart> robots{{"busy", 2, 1000.0}, {"free", 0, 0.0}};
  const RoomAllocation a = allocate_rooms(g, jobs, robots);
  EXPECT_TRUE(a.routes[0].rooms.empty());
  EXPECT_EQ(a.routes[1].rooms, (std::vector<int>{1, 3}));
  EXPECT_DOUBLE_EQ(a.routes[0].finish_seconds, 1000.0);
  EXPECT_DOUBLE_EQ(a.makespan, 1000.0);
}

TEST(RoomAllocationTest, UnreachableRoomsAreNamedNotAssigned) {
  NavigationGraph graph{{node(0, 0, 0), node(1, 1, 0), node(2, 5, 0)}, {{0, 1}}};
  const GraphIndex g(graph);
  const std::vector<RoomJob> jobs{job(7, 1, 10), job(8, 2, 10)};
  for (AllocationRule rule : {AllocationRule::Greedy, AllocationRule::SequentialAuction}) {
    AllocationOptions options;
    options.rule = rule;
    const RoomAllocation a = allocate_rooms(g, jobs, {{"r", 0, 0.0}}, options);
    EXPECT_EQ(a.routes[0].rooms, (std::vector<int>{7})) << to_string(rule);
    EXPECT_EQ(a.unreachable, (std::vector<int>{8})) << to_string(rule);
    EXPECT_DOUBLE_EQ(a.makespan, 12.0) << to_string(rule);
  }
}

// Random rooms on a grid graph: every room goes to exactly one robot, each route's finish is
// what the route costs, and the auction is never worse than greedy by more than a little while
// being better on average.
TEST(RoomAllocationTest, RandomInstancesAssignEveryRoomOnce) {
  std::mt19937 rng(7);
  double greedy_sum = 0.0, auction_sum = 0.0;
  for (int instance = 0; instance < 30; ++instance) {
    const int side = 6;
    NavigationGraph graph;
    for (int y = 0; y < side; ++y) {
      for (int x = 0; x < side; ++x) graph.nodes.push_back(node(y * side + x, 2.0 * x, 2.0 * y));
    }
    for (int y = 0; y < side; ++y) {
      for (int x = 0; x < side; ++x) {
        if (x + 1 < side) graph.edges.push_back({y * side + x, y * side + x + 1});
        if (y + 1 < side) graph.edges.push_back({y * side + x, (y + 1) * side + x});
      }
    }
    const GraphIndex g(graph);
    std::uniform_int_distribution<std::size_t> at(0, g.size() - 1);
    std::uniform_real_distribution<double> seconds(20.0, 200.0);
    std::vector<RoomJob> jobs;
    for (int room = 0; room < 14; ++room) jobs.push_back({room, at(rng), at(rng), seconds(rng)});
    std::vector<RobotStart> robots;
    const int n_robots = 2 + instance % 3;
    for (int r = 0; r < n_robots; ++r) robots.push_back({"r" + std::to_string(r), at(rng), 0.0});

    std::vector<int> expected(jobs.size());
    std::iota(expected.begin(), expected.end(), 0);
    double makespan[2] = {0.0, 0.0};
    for (AllocationRule rule : {AllocationRule::Greedy, AllocationRule::SequentialAuction}) {
      AllocationOptions options;
      options.rule = rule;
      const RoomAllocation a = allocate_rooms(g, jobs, robots, options);
      ASSERT_EQ(all_rooms(a), expected) << "instance " << instance << " " << to_string(rule);
      double m = 0.0;
      for (std::size_t r = 0; r < robots.size(); ++r) {
        EXPECT_NEAR(a.routes[r].finish_seconds,
                    route_finish_seconds(g, jobs, robots[r], a.routes[r].rooms, options.speed),
                    1e-6);
        m = std::max(m, a.routes[r].finish_seconds);
      }
      EXPECT_DOUBLE_EQ(a.makespan, m);
      makespan[rule == AllocationRule::Greedy ? 0 : 1] = a.makespan;
    }
    greedy_sum += makespan[0];
    auction_sum += makespan[1];
    EXPECT_LE(makespan[1], 1.25 * makespan[0]) << "instance " << instance;
  }
  EXPECT_LT(auction_sum, greedy_sum);
}

View view_at(int node, int room, double pan, std::vector<int> objects) {
  View v;
  v.node_id = node;
  v.room = room;
  v.pan = pan;
  v.objects = std::move(objects);
  return v;
}

// A room's job from a plan: its first and last views' nodes, the processing of each view (2 s
// per object), the head's turns (90 deg/s) and the drives between its nodes (0.5 m/s).
TEST(RoomAllocationTest, RoomJobsFromAPlan) {
  const GraphIndex g = line(6);
  const double quarter = std::numbers::pi / 2;
  const ViewPlan plan({"cup", "book"}, {view_at(1, 10, 0.0, {0, 1}), view_at(1, 10, quarter, {0}),
                                        view_at(3, 10, quarter, {1}), view_at(5, 20, 0.0, {0})});
  const std::vector<RoomJob> jobs = room_jobs(plan, g);
  ASSERT_EQ(jobs.size(), 2u);
  EXPECT_EQ(jobs[0].room, 10);
  EXPECT_EQ(jobs[0].entry, g.index_of(1));
  EXPECT_EQ(jobs[0].exit, g.index_of(3));
  // 4 s + (2 s + a 1 s turn) + (2 s + a 4 s drive).
  EXPECT_NEAR(jobs[0].search_seconds, 13.0, 1e-9);
  EXPECT_EQ(jobs[1].room, 20);
  EXPECT_NEAR(jobs[1].search_seconds, 2.0, 1e-9);

  const ViewPlan stray({"cup"}, {view_at(42, 1, 0.0, {0})});
  EXPECT_THROW(room_jobs(stray, g), std::invalid_argument);
}

TEST(RoomAllocationTest, BadInputIsNamed) {
  const GraphIndex g = line(3);
  const std::vector<RoomJob> jobs{job(1, 1, 10)};
  auto message = [&](const std::vector<RoomJob>& j, const std::vector<RobotStart>& r,
                     double speed) {
    AllocationOptions options;
    options.speed = speed;
    try {
      allocate_rooms(g, j, r, options);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(jobs, {}, 0.5).find("no robots"), std::string::npos);
  EXPECT_NE(message(jobs, {{"r", 0, 0.0}}, 0.0).find("speed"), std::string::npos);
  EXPECT_NE(message({job(1, 1, 10), job(1, 2, 5)}, {{"r", 0, 0.0}}, 0.5).find("room 1 is listed"),
            std::string::npos);
  EXPECT_NE(message({job(2, 9, 10)}, {{"r", 0, 0.0}}, 0.5).find("room 2: entry or exit"),
            std::string::npos);
  EXPECT_NE(message({job(3, 1, -1)}, {{"r", 0, 0.0}}, 0.5).find("room 3: search time"),
            std::string::npos);
  EXPECT_NE(message(jobs, {{"r7", 5, 0.0}}, 0.5).find("robot 'r7': start node"), std::string::npos);
  EXPECT_NE(message(jobs, {{"r8", 0, -2.0}}, 0.5).find("robot 'r8': ready time"),
            std::string::npos);
  EXPECT_THROW(parse_allocation_rule("fastest"), std::invalid_argument);
  EXPECT_EQ(parse_allocation_rule("greedy"), AllocationRule::Greedy);
  EXPECT_EQ(parse_allocation_rule("auction"), AllocationRule::SequentialAuction);
}

}  // namespace
}  // namespace lookout::planning
