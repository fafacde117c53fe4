// Several robots, one search (issue 27), over loopback DDS: each robot its own container
// (launch_scripts/fleet.launch.yaml --process robotN) on a small generated world, asked for one
// search with `lookout search` as with one robot. This test watches the fleet's topics (the
// leader's shares, each robot's room requests, looks and forwarded finds) from its own node.
#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "components/runtime/executor.hpp"
#include "components/runtime/node.hpp"
#include "msg/lookout_msgs.hpp"
#include "tests/integration/child_process.hpp"

using namespace lookout;
using namespace lookout::testing;
using namespace std::chrono_literals;

namespace {

const std::string kSource = LOOKOUT_SOURCE_DIR_PATH;
const std::vector<std::string> kRobots = {"robot1", "robot2"};

// A generated world and what it holds.
struct World {
  std::string file, objects;
  std::vector<std::string> placed;
};

// The names after `key:` on the tool's line of that name ("placed: a b").
std::vector<std::string> listed(const std::string& out, const std::string& key) {
  std::vector<std::string> names;
  const auto at = out.find("\n" + key + ":");
  if (at == std::string::npos) return names;
  const auto end = out.find('\n', at + 1);
  std::istringstream line(out.substr(at + key.size() + 2, end - at - key.size() - 2));
  for (std::string n; line >> n;) names.push_back(n);
  return names;
}

World generate(const std::filesystem::path& dir, int seed, int rooms, int objects) {
  World w;
  w.file = (dir / "world.yaml").string();
  ChildProcess gen({LOOKOUT_WORLD_TOOL, "generate", "--seed", std::to_string(seed), "--rooms",
                    std::to_string(rooms), "--objects", std::to_string(objects), "--out", w.file});
  EXPECT_EQ(gen.wait(60s), 0) << gen.err();
  w.placed = listed(gen.out(), "placed");
  w.objects = (dir / "world.objects.yaml").string();
  return w;
}

// One robot's container on `world`.
std::vector<std::string> robot_args(const std::string& robot, const World& w,
                                    const std::vector<std::string>& sets = {}) {
  std::vector<std::string> args = {LOOKOUT_CONTAINER, kSource + "/launch_scripts/fleet.launch.yaml",
                                   "--process", robot, "--set", "sim.world:=" + w.file,
                                   // The world's start for every robot: they start together.
                                   "--set", "sim.start_node:=-1"};
  for (const char* c : {"planner", "vision", "search", "coordinator"})
    args.insert(args.end(), {"--set", std::string(c) + ".objects_file:=" + w.objects});
  // Each robot's trained objects kept for the next run (training is most of a robot's start).
  const char* binary = std::getenv("LOOKOUT_BINARY_DIR");
  args.insert(args.end(), {"--set", "/" + robot + "/vision.database:=" +
                                        (binary ? std::string(binary) : std::string("/tmp")) +
                                        "/fleet_test_objects_" + robot});
  for (const auto& s : sets) args.insert(args.end(), {"--set", s});
  return args;
}

template <class T>
struct Heard {
  double at;  // seconds since the observer began
  T msg;
};

// What the test sees of the fleet.
class Observer {
 public:
  Observer() : context_(runtime::Context::create()), executor_(context_) {
    runtime::NodeOptions o;
    o.context = context_;
    o.name = "fleet_observer";
    node_ = std::make_shared<runtime::Node>(o);
    start_ = runtime::Clock::now();
    keep(shares, "/fleet/share", runtime::QosProfile::latched());
    runtime::QosProfile all = runtime::QosProfile::latched();
    all.history = runtime::History::kKeepAll;
    keep(fleet_found, "/search/found", all);
    keep(fleet_status, "/search/status", runtime::QosProfile::latched());
    subs_.push_back(node_->create_subscription<lookout_msgs::msg::FleetReport>(
        "/fleet/report", "default", [this](const lookout_msgs::msg::FleetReport& m) {
          reports[m.robot].push_back({now(), m});
        }));
    runtime::QosProfile deep = runtime::QosProfile::defaults();
    deep.history = runtime::History::kKeepAll;
    for (const auto& r : kRobots) {
      keep(room_requests[r], "/" + r + "/search/request", deep);
      keep(looks[r], "/" + r + "/vision/look", deep);
      keep(elsewhere[r], "/" + r + "/search/found_elsewhere", deep);
      keep(own_found[r], "/" + r + "/search/found", all);
    }
    executor_.add_node(node_);
  }

  double now() const {
    return std::chrono::duration<double>(runtime::Clock::now() - start_).count();
  }
  bool spin_until(const std::function<bool()>& done, std::chrono::seconds timeout) {
    return executor_.spin_until(done, timeout);
  }

  std::vector<Heard<lookout_msgs::msg::FleetShare>> shares;
  std::vector<Heard<lookout_msgs::msg::ObjectFound>> fleet_found;
  std::vector<Heard<lookout_msgs::msg::SearchStatus>> fleet_status;
  std::map<std::string, std::vector<Heard<lookout_msgs::msg::SearchRequest>>> room_requests;
  std::map<std::string, std::vector<Heard<lookout_msgs::msg::LookRequest>>> looks;
  std::map<std::string, std::vector<Heard<lookout_msgs::msg::ObjectFound>>> elsewhere;
  std::map<std::string, std::vector<Heard<lookout_msgs::msg::FleetReport>>> reports;
  std::map<std::string, std::vector<Heard<lookout_msgs::msg::ObjectFound>>> own_found;

  // The rooms the leaders ever gave `robot`.
  std::set<int> given(const std::string& robot) const {
    std::set<int> rooms;
    for (const auto& s : shares) {
      for (const auto& a : s.msg.assignments)
        if (a.robot == robot) rooms.insert(a.rooms.begin(), a.rooms.end());
    }
    return rooms;
  }
  // The rooms `robot`'s coordinator asked its search manager for, each once.
  std::vector<int> searched(const std::string& robot) const {
    std::vector<int> rooms;
    std::set<uint32_t> ids;
    for (const auto& r : room_requests.at(robot)) {
      if (!ids.insert(r.msg.request_id).second) continue;  // asked again until heard
      rooms.insert(rooms.end(), r.msg.rooms.begin(), r.msg.rooms.end());
    }
    return rooms;
  }
  std::set<std::string> found() const {
    std::set<std::string> names;
    for (const auto& f : fleet_found) names.insert(f.msg.object);
    return names;
  }

 private:
  template <class T>
  void keep(std::vector<Heard<T>>& into, const std::string& topic, const runtime::QosProfile& q) {
    subs_.push_back(node_->create_subscription<T>(topic, q, [this, &into](const T& m) {
      into.push_back({now(), m});
    }));
  }

  std::shared_ptr<runtime::Context> context_;
  runtime::Executor executor_;
  std::shared_ptr<runtime::Node> node_;
  runtime::Clock::time_point start_;
  std::vector<std::shared_ptr<runtime::Executable>> subs_;
};

// Until each robot's coordinator is up (the last component made, after vision trained): then
// `lookout search`, which gives up after 30 s unanswered, is asked.
bool wait_for_robots(Observer& observer, const std::vector<const ChildProcess*>& robots) {
  return observer.spin_until(
      [&] {
        return std::all_of(robots.begin(), robots.end(), [](const ChildProcess* p) {
          return p->err().find("in the fleet: reports every") != std::string::npos;
        });
      },
      150s);
}

std::string logs(const ChildProcess& p) {
  const std::string err = p.err();
  return err.size() > 6000 ? err.substr(err.size() - 6000) : err;
}

// Two robots, one search: run once, the tests below read what was seen.
class TwoRobots : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("lookout-fleet");
    world_ = new World(generate(*dir_, 1000, 3, 3));
    observer_ = new Observer;
    robot1_ = new ChildProcess(robot_args("robot1", *world_));
    robot2_ = new ChildProcess(robot_args("robot2", *world_));
    wait_for_robots(*observer_, {robot1_, robot2_});
    ChildProcess search({LOOKOUT_SEARCH_TOOL, "--timeout", "150"});
    observer_->spin_until([&] { return search.wait(0ms).has_value(); }, 170s);
    observer_->spin_until([] { return false; }, 1s);  // the last finds
    search_code_ = search.wait(1s);
    search_out_ = search.out() + search.err();
    logs_ = "robot1:\n" + logs(*robot1_) + "\nrobot2:\n" + logs(*robot2_);
    robot1_->stop();
    robot2_->stop();
  }
  static void TearDownTestSuite() {
    delete robot1_;
    delete robot2_;
    delete observer_;
    delete world_;
    delete dir_;
  }
  static TempDir* dir_;
  static World* world_;
  static Observer* observer_;
  static ChildProcess *robot1_, *robot2_;
  static std::optional<int> search_code_;
  static std::string search_out_, logs_;
};
TempDir* TwoRobots::dir_ = nullptr;
World* TwoRobots::world_ = nullptr;
Observer* TwoRobots::observer_ = nullptr;
ChildProcess* TwoRobots::robot1_ = nullptr;
ChildProcess* TwoRobots::robot2_ = nullptr;
std::optional<int> TwoRobots::search_code_;
std::string TwoRobots::search_out_, TwoRobots::logs_;

TEST_F(TwoRobots, LookoutSearchEndsWithEveryObjectFound) {
  ASSERT_EQ(search_code_, 0) << search_out_ << logs_;
  ASSERT_FALSE(world_->placed.empty());
  for (const auto& o : world_->placed)
    EXPECT_TRUE(observer_->found().count(o)) << o << " not found\n" << search_out_ << logs_;
  // Each find once on /search/found, whichever robot made it.
  EXPECT_EQ(observer_->fleet_found.size(), observer_->found().size()) << search_out_;
  ASSERT_FALSE(observer_->fleet_status.empty());
  const auto& last = observer_->fleet_status.back().msg;
  EXPECT_EQ(last.state, lookout_msgs::msg::SearchStatus::DONE) << last.message;
  EXPECT_GT(last.robot_time, 0.0);
  std::printf("two robots on generated world 1000 (3 rooms): %zu found, makespan %.0f s: %s\n",
              observer_->found().size(), last.robot_time, last.message.c_str());
}

TEST_F(TwoRobots, EachRobotSearchesOnlyRoomsItWasGivenAndBothSearch) {
  std::set<int> all;
  for (const auto& r : kRobots) {
    const std::vector<int> searched = observer_->searched(r);
    const std::set<int> given = observer_->given(r);
    EXPECT_FALSE(searched.empty()) << r << " searched no room\n" << logs_;
    for (int room : searched) {
      EXPECT_TRUE(given.count(room)) << r << " searched room " << room << ", never given it";
      EXPECT_TRUE(all.insert(room).second) << "room " << room << " searched twice";
    }
  }
}

TEST_F(TwoRobots, AFoundObjectIsNeverSoughtAgainByTheOtherRobot) {
  // After a robot's manager hears of another's find, none of its looks names the object (a look
  // already on its way may: half a second), and no later room is searched for it.
  std::size_t forwarded = 0, looks_after = 0;
  for (const auto& r : kRobots) {
    for (const auto& f : observer_->elsewhere.at(r)) {
      ++forwarded;
      for (const auto& l : observer_->looks.at(r)) {
        if (l.at < f.at + 0.5) continue;
        ++looks_after;
        const auto& o = l.msg.objects;
        EXPECT_EQ(std::count(o.begin(), o.end(), f.msg.object), 0)
            << r << " looked for '" << f.msg.object << "' " << l.at - f.at
            << " s after it heard another robot found it";
      }
      for (const auto& q : observer_->room_requests.at(r)) {
        if (q.at < f.at + 0.5) continue;
        const auto& o = q.msg.objects;
        EXPECT_EQ(std::count(o.begin(), o.end(), f.msg.object), 0)
            << r << " asked a room for '" << f.msg.object << "' after another robot found it";
      }
    }
  }
  // A robot's own find: two seconds later (a report, a forward) the other robot's looks never
  // name it. Without the forward it goes on looking, and finds it again.
  std::size_t finds = 0;
  for (const auto& finder : kRobots) {
    for (const auto& f : observer_->own_found.at(finder)) {
      ++finds;
      for (const auto& other : kRobots) {
        if (other == finder) continue;
        for (const auto& l : observer_->looks.at(other)) {
          if (l.at < f.at + 2.0) continue;
          const auto& o = l.msg.objects;
          EXPECT_EQ(std::count(o.begin(), o.end(), f.msg.object), 0)
              << other << " looked for '" << f.msg.object << "' " << l.at - f.at << " s after "
              << finder << " found it";
        }
      }
    }
  }
  EXPECT_GT(finds, 0u);
  // Nor does any robot search a room for an object the fleet already found (each generated
  // object is unique).
  for (const auto& f : observer_->fleet_found) {
    for (const auto& r : kRobots) {
      for (const auto& q : observer_->room_requests.at(r)) {
        if (q.at < f.at + 1.0) continue;
        const auto& o = q.msg.objects;
        EXPECT_EQ(std::count(o.begin(), o.end(), f.msg.object), 0)
            << r << " asked a room for '" << f.msg.object << "' after the fleet found it";
      }
    }
  }
  std::printf("%zu finds forwarded to the other robot, %zu of its looks after them\n", forwarded,
              looks_after);
}

TEST(FleetKill, ALostLeadersRoomsAreTakenOverAndEveryObjectIsStillFound) {
  const TempDir dir("lookout-fleet-kill");
  const World w = generate(dir, 1000, 3, 3);
  Observer observer;
  const std::vector<std::string> sets = {"coordinator.heartbeat_timeout:=3"};
  ChildProcess robot1(robot_args("robot1", w, sets));
  ChildProcess robot2(robot_args("robot2", w, sets));
  ASSERT_TRUE(wait_for_robots(observer, {&robot1, &robot2})) << logs(robot1) << logs(robot2);
  ChildProcess search({LOOKOUT_SEARCH_TOOL, "--timeout", "170"});
  // robot1 leads (the smallest name): it is killed once it searches a room.
  ASSERT_TRUE(observer.spin_until([&] { return !observer.room_requests["robot1"].empty(); }, 120s))
      << search.out() << logs(robot1);
  observer.spin_until([] { return false; }, 2s);
  robot1.signal(SIGKILL);
  ASSERT_TRUE(robot1.wait(10s).has_value());
  const double killed_at = observer.now();
  std::set<int> left;  // robot1's rooms not finished by its last report
  for (int room : observer.searched("robot1")) left.insert(room);
  for (const auto& r : observer.reports["robot1"])
    for (int room : r.msg.rooms_done) left.erase(room);
  observer.spin_until([&] { return search.wait(0ms).has_value(); }, 170s);
  observer.spin_until([] { return false; }, 1s);
  const std::string out = search.out() + search.err();
  ASSERT_EQ(search.wait(1s), 0) << out << "robot2:\n" << logs(robot2);
  for (const auto& o : w.placed)
    EXPECT_TRUE(observer.found().count(o)) << o << " not found\n" << out << logs(robot2);
  const std::vector<int> by2 = observer.searched("robot2");
  for (int room : left) {
    EXPECT_TRUE(std::count(by2.begin(), by2.end(), room))
        << "robot1's room " << room << " (in progress when it was killed) not taken over\n"
        << logs(robot2);
  }
  // robot2 leads after the loss: the fleet's status and finds go on.
  ASSERT_FALSE(observer.fleet_status.empty());
  EXPECT_GT(observer.fleet_status.back().at, killed_at);
  EXPECT_EQ(observer.fleet_status.back().msg.state, lookout_msgs::msg::SearchStatus::DONE);
  std::printf("robot1 killed in room(s) %zu; robot2 took them over: %s\n", left.size(),
              observer.fleet_status.back().msg.message.c_str());
  robot2.stop();
}

TEST(FleetRejoin, ARobotThatComesBackGetsARoomOfTheRunningSearch) {
  const TempDir dir("lookout-fleet-rejoin");
  const World w = generate(dir, 1000, 3, 3);
  Observer observer;
  const std::vector<std::string> sets = {"coordinator.heartbeat_timeout:=3"};
  ChildProcess robot1(robot_args("robot1", w, sets));
  auto robot2 = std::make_unique<ChildProcess>(robot_args("robot2", w, sets));
  ASSERT_TRUE(wait_for_robots(observer, {&robot1, robot2.get()})) << logs(robot1) << logs(*robot2);
  ChildProcess search({LOOKOUT_SEARCH_TOOL, "--timeout", "170"});
  // robot2 is killed once it searches a room and started again at once: a new container, the
  // same name, that never heard the request.
  ASSERT_TRUE(observer.spin_until([&] { return !observer.room_requests["robot2"].empty(); }, 120s))
      << search.out() << logs(*robot2);
  observer.spin_until([] { return false; }, 2s);
  robot2->signal(SIGKILL);
  ASSERT_TRUE(robot2->wait(10s).has_value());
  const double restarted_at = observer.now();
  robot2 = std::make_unique<ChildProcess>(robot_args("robot2", w, sets));
  observer.spin_until([&] { return search.wait(0ms).has_value(); }, 170s);
  observer.spin_until([] { return false; }, 1s);
  const std::string out = search.out() + search.err();
  ASSERT_EQ(search.wait(1s), 0) << out << "robot1:\n"
                                << logs(robot1) << "robot2:\n"
                                << logs(*robot2);
  for (const auto& o : w.placed)
    EXPECT_TRUE(observer.found().count(o)) << o << " not found\n" << out << logs(robot1);
  // The robot that came back asked its search manager for a room of the running search.
  std::vector<int> after;
  for (const auto& r : observer.room_requests["robot2"])
    if (r.at > restarted_at) after.insert(after.end(), r.msg.rooms.begin(), r.msg.rooms.end());
  EXPECT_FALSE(after.empty()) << "robot2 came back and got no room\nrobot1:\n"
                              << logs(robot1) << "robot2:\n"
                              << logs(*robot2);
  ASSERT_FALSE(observer.fleet_status.empty());
  EXPECT_EQ(observer.fleet_status.back().msg.state, lookout_msgs::msg::SearchStatus::DONE);
  // The fleet's status counts every robot's views.
  EXPECT_GT(observer.fleet_status.back().msg.views_total, 0u);
  std::printf("robot2 came back and searched room(s) %zu; %s\n", after.size(),
              observer.fleet_status.back().msg.message.c_str());
  robot2->stop();
  robot1.stop();
}

}  // namespace
