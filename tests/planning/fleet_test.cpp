#include "planning/fleet.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "tests/planning/test_maps.hpp"

namespace lookout::planning {
namespace {

using testing::node;

// Nodes 0..10 on a line, 1 m apart; rooms 1..9 at nodes 1..9, 10 s each.
class FleetTest : public ::testing::Test {
 protected:
  FleetTest() : graph_(make_graph()) {
    for (int i = 1; i <= 9; ++i) {
      jobs_.push_back({i, static_cast<std::size_t>(i), static_cast<std::size_t>(i), 10.0});
    }
  }
  static GraphIndex make_graph() {
    NavigationGraph g;
    for (int i = 0; i <= 10; ++i) g.nodes.push_back(node(i, i, 0));
    for (int i = 0; i < 10; ++i) g.edges.push_back({i, i + 1});
    return GraphIndex(g);
  }
  static RobotReport at(const std::string& name, std::size_t node, double time = 0.0) {
    RobotReport r;
    r.robot = name;
    r.node = node;
    r.robot_time = time;
    return r;
  }
  static std::vector<int> all(const FleetShare& s) {
    std::vector<int> rooms;
    for (const auto& [robot, r] : s.rooms) rooms.insert(rooms.end(), r.begin(), r.end());
    std::sort(rooms.begin(), rooms.end());
    return rooms;
  }
  GraphIndex graph_;
  std::vector<RoomJob> jobs_;
};

TEST_F(FleetTest, TheSmallestLiveNameLeadsAndSharesEveryOpenRoom) {
  FleetLedger ledger("robot2", graph_, jobs_);
  EXPECT_FALSE(ledger.leads(0.0));  // not even its own report yet
  ledger.heard(at("robot2", 10), 0.0);
  EXPECT_TRUE(ledger.leads(0.0));
  ledger.heard(at("robot1", 0), 0.5);
  EXPECT_FALSE(ledger.leads(1.0));
  EXPECT_EQ(ledger.live(1.0), (std::vector<std::string>{"robot1", "robot2"}));
  const FleetShare s = ledger.share(1.0);
  EXPECT_EQ(all(s), (std::vector<int>{1, 2, 3, 4, 5, 6, 7, 8, 9}));
  // Each robot takes the rooms on its side of the line.
  for (int room : s.rooms.at("robot1")) EXPECT_LE(room, 5);
  for (int room : s.rooms.at("robot2")) EXPECT_GE(room, 5);
  EXPECT_FALSE(ledger.finished(1.0));
}

TEST_F(FleetTest, RoomsDoneOrBeingSearchedAreNotSharedAgain) {
  FleetLedger ledger("robot1", graph_, jobs_);
  RobotReport one = at("robot1", 2, 30.0);
  one.rooms_done = {1, 2};
  one.searching = 3;
  ledger.heard(one, 0.0);
  ledger.heard(at("robot2", 9), 0.0);
  EXPECT_EQ(ledger.rooms_open(0.0), (std::vector<int>{4, 5, 6, 7, 8, 9}));
  const FleetShare s = ledger.share(0.0);
  EXPECT_EQ(all(s), (std::vector<int>{4, 5, 6, 7, 8, 9}));
}

TEST_F(FleetTest, RoomsFinishedElsewhereAreNotSharedAgain) {
  // robot1 came back in a new container: its report names none of the rooms it finished before.
  FleetLedger ledger("robot1", graph_, jobs_);
  ledger.heard(at("robot1", 2), 0.0);
  ledger.heard(at("robot2", 9), 0.0);
  ledger.add_done({1, 2, 3});
  EXPECT_EQ(ledger.rooms_open(0.0), (std::vector<int>{4, 5, 6, 7, 8, 9}));
  EXPECT_EQ(all(ledger.share(0.0)), (std::vector<int>{4, 5, 6, 7, 8, 9}));
  ledger.add_done({4, 5, 6, 7, 8, 9});
  EXPECT_TRUE(ledger.finished(0.0));
  EXPECT_THROW(ledger.add_done({42}), std::invalid_argument);
}

TEST_F(FleetTest, ALostRobotLosesItsRoomsButNotWhatItFoundOrFinished) {
  FleetLedger ledger("robot2", graph_, jobs_, FleetOptions{5.0, {}});
  RobotReport one = at("robot1", 1, 20.0);
  one.rooms_done = {1};
  one.searching = 2;
  one.found = {"cup"};
  ledger.heard(one, 0.0);
  ledger.heard(at("robot2", 9), 0.0);
  EXPECT_FALSE(ledger.leads(4.0));
  // robot2 keeps reporting; robot1 falls silent after t = 0.
  ledger.heard(at("robot2", 9, 5.0), 6.0);
  EXPECT_EQ(ledger.lost(6.0), (std::vector<std::string>{"robot1"}));
  EXPECT_EQ(ledger.live(6.0), (std::vector<std::string>{"robot2"}));
  EXPECT_TRUE(ledger.leads(6.0));
  // Room 2, which robot1 was searching, is open again; room 1 stays finished.
  EXPECT_EQ(ledger.rooms_open(6.0), (std::vector<int>{2, 3, 4, 5, 6, 7, 8, 9}));
  const FleetShare s = ledger.share(6.0);
  EXPECT_EQ(s.rooms.size(), 1u);
  EXPECT_EQ(s.rooms.at("robot2").size(), 8u);
  EXPECT_EQ(ledger.found(), (std::set<std::string>{"cup"}));

  // robot1 comes back: it is live and leads again, and gets a share.
  ledger.heard(at("robot1", 1, 25.0), 7.0);
  EXPECT_FALSE(ledger.leads(7.0));
  const FleetShare back = ledger.share(7.0);
  EXPECT_FALSE(back.rooms.at("robot1").empty());
  EXPECT_EQ(all(back), (std::vector<int>{2, 3, 4, 5, 6, 7, 8, 9}));
}

TEST_F(FleetTest, FinishedWhenEveryRoomIsDoneAndNobodySearches) {
  FleetLedger ledger("robot1", graph_, jobs_);
  RobotReport one = at("robot1", 5, 100.0);
  one.rooms_done = {1, 2, 3, 4, 5, 6, 7, 8};
  one.searching = 9;
  ledger.heard(one, 0.0);
  EXPECT_FALSE(ledger.finished(0.0));
  one.searching.reset();
  one.rooms_done.push_back(9);
  ledger.heard(one, 1.0);
  EXPECT_TRUE(ledger.finished(1.0));
  EXPECT_TRUE(ledger.share(1.0).rooms.at("robot1").empty());
}

TEST_F(FleetTest, ReadyTimeCountsTheRoomInProgress) {
  FleetLedger ledger("a", graph_, jobs_);
  RobotReport a = at("a", 1, 0.0);
  a.searching = 1;  // 10 s of room 1 left at most
  ledger.heard(a, 0.0);
  RobotReport b = at("b", 1, 1000.0);  // same place, far later in modeled time
  ledger.heard(b, 0.0);
  const FleetShare s = ledger.share(0.0);
  EXPECT_EQ(s.rooms.at("a").size(), 8u);
  EXPECT_TRUE(s.rooms.at("b").empty());
}

TEST_F(FleetTest, BadReportsAreNamed) {
  FleetLedger ledger("r", graph_, jobs_);
  auto message = [&](const RobotReport& report) {
    try {
      ledger.heard(report, 0.0);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(at("", 0)).find("without a robot name"), std::string::npos);
  EXPECT_NE(message(at("x", 99)).find("robot 'x': node position 99"), std::string::npos);
  EXPECT_NE(message(at("x", 0, -1.0)).find("robot 'x': time"), std::string::npos);
  RobotReport stray = at("y", 0);
  stray.searching = 42;
  EXPECT_NE(message(stray).find("robot 'y': room 42 is not a job"), std::string::npos);
  stray.searching.reset();
  stray.rooms_done = {43};
  EXPECT_NE(message(stray).find("room 43 is not a job"), std::string::npos);
  EXPECT_TRUE(ledger.live(0.0).empty());  // nothing was taken from a refused report
  EXPECT_THROW(FleetLedger("", graph_, jobs_), std::invalid_argument);
}

}  // namespace
}  // namespace lookout::planning
