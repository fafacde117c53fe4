// Node reservation between robots in one world (issue 27): the rule on its own (NodeReservations),
// then two simulated robots (/robot1/sim, /robot2/sim) in one process on office_room's graph:
// one never drives into a node the other stands at, both reach their goals (crossing at a node,
// and out of a deadlock), a robot that falls silent stops blocking after the timeout, and
// malformed reservations are ignored.
#include "drivers/sim/reservations.hpp"

#include <gtest/gtest.h>

#include <map>
#include <set>

#include "components/runtime/executor.hpp"
#include "drivers/sim/components/simulator.hpp"

using namespace lookout::runtime;
using namespace lookout::sim;
using namespace std::chrono_literals;
using lookout_msgs::msg::BaseState;
using lookout_msgs::msg::NavGoal;
using lookout_msgs::msg::NodeReservation;
using Kind = NodeReservations::Decision::Kind;

namespace {

bool any_node(int) {
  return true;
}

TEST(NodeReservations, NodeStoodAtIsWaitedForUntilItsRobotFallsSilent) {
  NodeReservations r("robot1", {});
  EXPECT_EQ(r.decide(1, 2, 0.0).kind, Kind::kGo);
  EXPECT_EQ(r.hear("robot2", {2}, 10.0, any_node), "");
  const auto d = r.decide(1, 2, 10.5);
  EXPECT_EQ(d.kind, Kind::kWait);
  EXPECT_EQ(d.holder, "robot2");
  EXPECT_TRUE(d.holder_stands);
  EXPECT_EQ(r.decide(1, 3, 10.5).kind, Kind::kGo);
  EXPECT_EQ(r.decide(1, 2, 13.5).kind, Kind::kGo) << "not heard for more than 3 s";
}

TEST(NodeReservations, SmallerNameGoesFirstIntoAFreeNode) {
  NodeReservations one("robot1", {}), two("robot2", {});
  one.hear("robot2", {3, 5}, 0.0, any_node);
  two.hear("robot1", {1, 5}, 0.0, any_node);
  EXPECT_EQ(one.decide(1, 5, 0.1).kind, Kind::kGo);
  const auto d = two.decide(3, 5, 0.1);
  EXPECT_EQ(d.kind, Kind::kWait);
  EXPECT_FALSE(d.holder_stands);
}

TEST(NodeReservations, DeadlockIsBrokenByTheLargestNameOfTheRing) {
  // Two robots each at the node the other wants.
  NodeReservations one("robot1", {}), two("robot2", {});
  one.hear("robot2", {5, 4}, 0.0, any_node);
  two.hear("robot1", {4, 5}, 0.0, any_node);
  EXPECT_EQ(one.decide(4, 5, 0.1).kind, Kind::kWait);
  EXPECT_EQ(two.decide(5, 4, 0.1).kind, Kind::kBackOff);
  // A ring of three: only c, the largest, backs off.
  NodeReservations a("a", {}), b("b", {}), c("c", {});
  const std::map<std::string, std::vector<int>> ring{{"a", {1, 2}}, {"b", {2, 3}}, {"c", {3, 1}}};
  for (auto* r : {&a, &b, &c}) {
    for (const auto& [name, nodes] : ring) r->hear(name, nodes, 0.0, any_node);
  }
  EXPECT_EQ(a.decide(1, 2, 0.1).kind, Kind::kWait);
  EXPECT_EQ(b.decide(2, 3, 0.1).kind, Kind::kWait);
  EXPECT_EQ(c.decide(3, 1, 0.1).kind, Kind::kBackOff);
}

TEST(NodeReservations, MalformedReservationsAreIgnored) {
  NodeReservations r("robot1", {});
  const auto in_graph = [](int n) { return n >= 1 && n <= 9; };
  EXPECT_EQ(r.hear("", {2}, 0.0, in_graph), "no robot name");
  EXPECT_EQ(r.hear("robot2", {2, 99}, 0.0, in_graph),
            "robot 'robot2': node 99 is not in the graph");
  EXPECT_NE(r.hear("robot2", {}, 0.0, in_graph), "");
  EXPECT_EQ(r.decide(1, 2, 0.1).kind, Kind::kGo);
}

std::string office() {
  return std::string(LOOKOUT_SOURCE_DIR) + "/launch_scripts/worlds/office_room.yaml";
}

std::shared_ptr<Simulator> robot(const std::shared_ptr<Context>& c, const std::string& ns,
                                 int start_node, std::map<std::string, std::string> params = {}) {
  NodeOptions o;
  o.context = c;
  o.name = "sim";
  o.namespace_ = ns;
  o.class_name = "lookout::sim::Simulator";
  o.where = {"test.launch.yaml", 3};
  params.insert({"world", office()});
  params.insert({"start_node", std::to_string(start_node)});
  params.insert({"camera_rate", "0"});
  params.insert({"scan_rate", "0"});
  params.insert({"state_rate", "0"});
  params.insert({"frame_on_motion", "false"});
  params.insert({"octomap_resolution", "0"});
  for (const auto& [k, v] : params) o.parameters[k] = ParameterOverride{YAML::Load(v), o.where};
  return std::make_shared<Simulator>(o);
}

// Goals to both robots, their states and what is on /fleet/reservations.
struct Fleet {
  explicit Fleet(const std::shared_ptr<Context>& c) {
    NodeOptions o;
    o.context = c;
    o.name = "client";
    node = std::make_shared<Node>(o);
    for (const std::string ns : {"/robot1", "/robot2"}) {
      goals[ns] = node->create_publisher<NavGoal>(ns + "/base/goal");
      subs.push_back(node->create_subscription<BaseState>(
          ns + "/base/state", "default", [this, ns](const BaseState& s) { states[ns] = s; }));
    }
    reservation = node->create_publisher<NodeReservation>("/fleet/reservations");
    subs.push_back(node->create_subscription<NodeReservation>(
        "/fleet/reservations", "default", [this](const NodeReservation& r) {
          if (!r.nodes.empty()) stands[r.robot] = r.nodes[0];
          heard.insert(r.robot);
          // Where each robot stands, as the fleet hears it: never the same node.
          if (stands.count("robot1") && stands.count("robot2")) {
            EXPECT_NE(stands["robot1"], stands["robot2"]) << "both at node " << stands["robot1"];
          }
        }));
  }
  void go(const std::string& ns, uint32_t id, int node_id) {
    NavGoal g;
    g.goal_id = id;
    g.node_id = node_id;
    goals[ns]->publish(g);
  }
  void reserve(const std::string& robot, std::vector<int32_t> nodes) {
    NodeReservation r;
    r.robot = robot;
    r.nodes = std::move(nodes);
    reservation->publish(r);
  }
  bool arrived(const std::string& ns, uint32_t id, int node_id) const {
    const auto s = states.find(ns);
    return s != states.end() && s->second.goal_id == id && s->second.status == BaseState::ARRIVED &&
           s->second.node_id == node_id;
  }

  std::shared_ptr<Node> node;
  std::map<std::string, std::shared_ptr<Publisher<NavGoal>>> goals;
  std::shared_ptr<Publisher<NodeReservation>> reservation;
  std::vector<std::shared_ptr<Executable>> subs;
  std::map<std::string, BaseState> states;
  std::map<std::string, int> stands;
  std::set<std::string> heard;
};

// Spins until `done`, checking after every callback that the robots never stand at one node.
bool spin_apart(Executor& ex, Simulator& a, Simulator& b, const std::function<bool()>& done,
                std::chrono::seconds timeout = 30s) {
  const auto end = Clock::now() + timeout;
  while (Clock::now() < end) {
    ex.spin_once(10ms);
    const int na = a.snapshot().node, nb = b.snapshot().node;
    EXPECT_NE(na, nb) << "both robots at node " << na;
    if (na == nb) return false;
    if (done()) return true;
  }
  return false;
}

// Until each robot has heard the other: both published, then one more round of both (a robot
// that has heard nobody drives its whole route at once, as a single robot does).
void hear_each_other(Executor& ex, Simulator& a, Simulator& b, Fleet& fleet) {
  ASSERT_TRUE(spin_apart(ex, a, b, [&] { return fleet.stands.size() == 2; }));
  fleet.heard.clear();
  ASSERT_TRUE(spin_apart(ex, a, b, [&] { return fleet.heard.size() == 2; }));
}

TEST(SimReservation, RobotWaitsAtItsNodeWhileTheNextIsHeldThenDrivesOn) {
  auto c = Context::create();
  // robot2 stands at node 5, on robot1's shortest path 1 -> 4 -> 5 -> 6.
  auto one = robot(c, "/robot1", 1);
  auto two = robot(c, "/robot2", 5);
  Fleet fleet(c);
  Executor ex(c);
  for (auto n : std::vector<std::shared_ptr<Node>>{one, two, fleet.node}) ex.add_node(n);
  hear_each_other(ex, *one, *two, fleet);
  fleet.go("/robot1", 1, 6);
  ASSERT_TRUE(spin_apart(ex, *one, *two, [&] { return !one->waiting().empty(); }));
  EXPECT_EQ(one->waiting(), "waiting at node 4: node 5 is held by robot 'robot2'");
  EXPECT_EQ(one->snapshot().node, 4);
  const double waited_from = one->robot_time();
  // It keeps waiting while robot2 stays; modeled time passes.
  spin_apart(
      ex, *one, *two, [] { return false; }, 1s);
  EXPECT_FALSE(fleet.arrived("/robot1", 1, 6));
  EXPECT_EQ(one->snapshot().node, 4);
  EXPECT_GT(one->robot_time(), waited_from);
  EXPECT_EQ(fleet.states["/robot1"].error, one->waiting()) << "the base's state says it waits";
  // robot2 drives on to node 8: robot1 follows through node 5.
  fleet.go("/robot2", 1, 8);
  ASSERT_TRUE(spin_apart(ex, *one, *two, [&] {
    return fleet.arrived("/robot1", 1, 6) && fleet.arrived("/robot2", 1, 8);
  }));
  EXPECT_EQ(one->waiting(), "");
}

TEST(SimReservation, CrossingPathsBothReachTheirGoals) {
  auto c = Context::create();
  // 1 -> 4 -> 5 -> 6 and 8 -> 5 -> 2 cross at node 5, sent at once.
  auto one = robot(c, "/robot1", 1);
  auto two = robot(c, "/robot2", 8);
  Fleet fleet(c);
  Executor ex(c);
  for (auto n : std::vector<std::shared_ptr<Node>>{one, two, fleet.node}) ex.add_node(n);
  hear_each_other(ex, *one, *two, fleet);
  fleet.go("/robot1", 1, 6);
  fleet.go("/robot2", 1, 2);
  ASSERT_TRUE(spin_apart(ex, *one, *two, [&] {
    return fleet.arrived("/robot1", 1, 6) && fleet.arrived("/robot2", 1, 2);
  }));
}

TEST(SimReservation, DeadlockIsBrokenByTheLargerNameRoutingAround) {
  auto c = Context::create();
  // robot1 at 4 drives 4 -> 5 -> 6; robot2 at 5 drives 5 -> 4 -> 1: each wants the other's node.
  // robot2 routes around node 4 (5 -> 2 -> 1).
  auto one = robot(c, "/robot1", 4);
  auto two = robot(c, "/robot2", 5);
  Fleet fleet(c);
  Executor ex(c);
  for (auto n : std::vector<std::shared_ptr<Node>>{one, two, fleet.node}) ex.add_node(n);
  hear_each_other(ex, *one, *two, fleet);
  fleet.go("/robot1", 1, 6);
  fleet.go("/robot2", 1, 1);
  ASSERT_TRUE(spin_apart(ex, *one, *two, [&] {
    return fleet.arrived("/robot1", 1, 6) && fleet.arrived("/robot2", 1, 1);
  }));
}

TEST(SimReservation, DeadlockOverEachOthersNodeIsBrokenByTheLargerNameSteppingAside) {
  auto c = Context::create();
  // robot1 at 4 drives to 5, robot2 at 5 to 4: no way around the other's node. robot2 steps
  // aside (5 -> 2), robot1 enters 5, and robot2 goes on to 4 around it (2 -> 1 -> 4). Giving the
  // goal up instead made a fleet robot's search manager drop the node as unreachable, and its
  // room ended unsearched.
  auto one = robot(c, "/robot1", 4);
  auto two = robot(c, "/robot2", 5);
  Fleet fleet(c);
  Executor ex(c);
  for (auto n : std::vector<std::shared_ptr<Node>>{one, two, fleet.node}) ex.add_node(n);
  hear_each_other(ex, *one, *two, fleet);
  fleet.go("/robot1", 1, 5);
  fleet.go("/robot2", 1, 4);
  bool failed = false;
  ASSERT_TRUE(spin_apart(ex, *one, *two,
                         [&] {
                           const auto s = fleet.states.find("/robot2");
                           failed = failed || (s != fleet.states.end() &&
                                               s->second.status == BaseState::FAILED);
                           return fleet.arrived("/robot1", 1, 5) && fleet.arrived("/robot2", 1, 4);
                         }))
      << "robot2: " << fleet.states["/robot2"].error;
  EXPECT_FALSE(failed) << "robot2's goal was given up";
}

TEST(SimReservation, SilentRobotStopsBlockingAfterTheTimeoutAndMalformedOnesAreIgnored) {
  auto c = Context::create();
  auto one =
      robot(c, "/robot1", 1, {{"reservation_timeout", "1.5"}, {"reservation_period", "0.5"}});
  Fleet fleet(c);
  Executor ex(c);
  ex.add_node(one);
  ex.add_node(fleet.node);
  // Malformed: ignored, so nothing blocks robot1's path 1 -> 4 -> 5 -> 6.
  fleet.reserve("", {5});
  fleet.reserve("robot7", {4, 999});
  ex.spin_until([] { return false; }, 200ms);
  fleet.go("/robot1", 1, 6);
  ASSERT_TRUE(ex.spin_until([&] { return fleet.arrived("/robot1", 1, 6); }, 30s));
  // robot9 stands at node 5 once and falls silent: robot1 waits, then drives through.
  fleet.reserve("robot9", {5});
  ex.spin_until([] { return false; }, 100ms);
  fleet.go("/robot1", 2, 1);
  ASSERT_TRUE(ex.spin_until([&] { return !one->waiting().empty(); }, 30s));
  EXPECT_EQ(one->waiting(), "waiting at node 6: node 5 is held by robot 'robot9'");
  ASSERT_TRUE(ex.spin_until([&] { return fleet.arrived("/robot1", 2, 1); }, 30s));
}

TEST(SimReservation, WithoutANamespaceReservationIsOffAndCannotBeTurnedOn) {
  auto c = Context::create();
  EXPECT_THROW(robot(c, "/", 1, {{"reservation", "true"}}), ParameterError);
  auto alone = robot(c, "/", 1);
  EXPECT_TRUE(alone->waiting().empty());
}

}  // namespace
