// The search manager in-process against a scripted robot (planner, base and vision played by the
// test): objects another robot found (search/found_elsewhere, issue 27) leave this robot's search
// as its own finds do, without being counted as its own.
#include "components/search/search_manager.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>

#include "components/runtime/executor.hpp"

using namespace lookout::runtime;
using namespace std::chrono_literals;
namespace fs = std::filesystem;
using lookout_msgs::msg::SearchStatus;

namespace {

// Three unique objects (the photo is only read, never matched: vision is the test).
fs::path objects_file() {
  const fs::path dir =
      fs::temp_directory_path() / ("search_manager_test_" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "objects.yaml")
      << "photo_dir: /usr/share/doc/opencv-doc/examples/data\nobjects:\n"
         "  - {name: rice, width: 0.19, height: 0.13, depth: 0.07, unique: true, photos: "
         "[box.png]}\n"
         "  - {name: book, width: 0.19, height: 0.13, depth: 0.07, unique: true, photos: "
         "[box.png]}\n"
         "  - {name: cup, width: 0.19, height: 0.13, depth: 0.07, unique: true, photos: "
         "[box.png]}\n";
  return dir / "objects.yaml";
}

std::shared_ptr<lookout::search::SearchManager> manager(const std::shared_ptr<Context>& c) {
  NodeOptions o;
  o.context = c;
  o.name = "search";
  o.class_name = "lookout::search::SearchManager";
  o.where = {"test.launch.yaml", 1};
  const std::map<std::string, std::string> params{{"objects_file", objects_file().string()},
                                                  {"auto_start", "false"},
                                                  {"pose_refinement", "false"}};
  for (const auto& [k, v] : params) o.parameters[k] = ParameterOverride{YAML::Load(v), o.where};
  return std::make_shared<lookout::search::SearchManager>(o);
}

// Planner, base and vision as scripted stand-ins: a plan of one view per node 1, 2, 3, each for
// every object; the base arrives at once; vision answers only when the test says.
struct Robot {
  explicit Robot(const std::shared_ptr<Context>& c) {
    NodeOptions o;
    o.context = c;
    o.name = "robot";
    node = std::make_shared<Node>(o);
    plan_pub =
        node->create_publisher<lookout_msgs::msg::ViewPlan>("/search/plan", QosProfile::latched());
    base_pub = node->create_publisher<lookout_msgs::msg::BaseState>("/base/state");
    result_pub = node->create_publisher<lookout_msgs::msg::LookResult>("/vision/result");
    request_pub = node->create_publisher<lookout_msgs::msg::SearchRequest>("/search/request");
    elsewhere_pub =
        node->create_publisher<lookout_msgs::msg::ObjectFound>("/search/found_elsewhere");
    subs.push_back(node->create_subscription<lookout_msgs::msg::SearchRequest>(
        "/planner/request", "default",
        [this](const lookout_msgs::msg::SearchRequest& r) { plan_for(r); }));
    subs.push_back(node->create_subscription<lookout_msgs::msg::PlanUpdate>(
        "/search/plan_update", "default",
        [this](const lookout_msgs::msg::PlanUpdate& u) { updates.push_back(u); }));
    subs.push_back(node->create_subscription<lookout_msgs::msg::NavGoal>(
        "/base/goal", "default", [this](const lookout_msgs::msg::NavGoal& g) {
          lookout_msgs::msg::BaseState s;
          s.goal_id = g.goal_id;
          s.status = lookout_msgs::msg::BaseState::ARRIVED;
          s.node_id = g.node_id;
          base_pub->publish(s);
        }));
    subs.push_back(node->create_subscription<lookout_msgs::msg::LookRequest>(
        "/vision/look", "default",
        [this](const lookout_msgs::msg::LookRequest& r) { looks.push_back(r); }));
    subs.push_back(node->create_subscription<lookout_msgs::msg::ObjectFound>(
        "/search/found", QosProfile::latched(1000),
        [this](const lookout_msgs::msg::ObjectFound& f) { found.push_back(f.object); }));
    subs.push_back(node->create_subscription<lookout_msgs::msg::SearchStatus>(
        "/search/status", QosProfile::latched(),
        [this](const lookout_msgs::msg::SearchStatus& s) { status = s; }));
  }

  void plan_for(const lookout_msgs::msg::SearchRequest& r) {
    if (planned) return;
    planned = true;
    lookout_msgs::msg::ViewPlan p;
    p.request_id = r.request_id;
    p.revision = 1;
    for (int node_id : {1, 2, 3}) {
      lookout_msgs::msg::PlannedView v;
      v.view_id = static_cast<uint32_t>(node_id);
      v.node_id = node_id;
      v.objects = r.objects;
      p.views.push_back(v);
    }
    plan_pub->publish(p);
  }

  void request(std::vector<std::string> objects) {
    lookout_msgs::msg::SearchRequest r;
    r.request_id = 7;
    r.objects = std::move(objects);
    request_pub->publish(r);
  }

  void found_elsewhere(const std::string& object, double x = 1.0) {
    lookout_msgs::msg::ObjectFound f;
    f.request_id = 99;  // the fleet's request, not this robot's
    f.object = object;
    f.position.x = x;
    elsewhere_pub->publish(f);
  }

  // Vision's answer to the last look, finding `objects`.
  void answer(const std::vector<std::string>& objects) {
    lookout_msgs::msg::LookResult r;
    r.request_id = looks.back().request_id;
    r.view_id = looks.back().view_id;
    r.status = lookout_msgs::msg::LookResult::COMPLETED;
    for (const auto& o : objects) {
      lookout_msgs::msg::ObjectFound f;
      f.object = o;
      f.view_id = r.view_id;
      r.found.push_back(f);
    }
    result_pub->publish(r);
  }

  bool planner_told(const std::string& object) const {
    return std::any_of(updates.begin(), updates.end(), [&](const auto& u) {
      return std::find(u.found_objects.begin(), u.found_objects.end(), object) !=
             u.found_objects.end();
    });
  }
  bool ended() const { return status && status->state == SearchStatus::DONE; }

  std::shared_ptr<Node> node;
  std::shared_ptr<Publisher<lookout_msgs::msg::ViewPlan>> plan_pub;
  std::shared_ptr<Publisher<lookout_msgs::msg::BaseState>> base_pub;
  std::shared_ptr<Publisher<lookout_msgs::msg::LookResult>> result_pub;
  std::shared_ptr<Publisher<lookout_msgs::msg::SearchRequest>> request_pub;
  std::shared_ptr<Publisher<lookout_msgs::msg::ObjectFound>> elsewhere_pub;
  std::vector<std::shared_ptr<Executable>> subs;
  bool planned = false;
  std::vector<lookout_msgs::msg::PlanUpdate> updates;
  std::vector<lookout_msgs::msg::LookRequest> looks;
  std::vector<std::string> found;
  std::optional<lookout_msgs::msg::SearchStatus> status;
};

bool names(const std::vector<std::string>& list, const std::string& object) {
  return std::find(list.begin(), list.end(), object) != list.end();
}

}  // namespace

TEST(SearchManagerFoundElsewhere, ObjectFoundByAnotherRobotIsNotSoughtAgainNorCountedAsOwn) {
  auto c = Context::create();
  auto search = manager(c);
  Robot robot(c);
  Executor ex(c);
  ex.add_node(search);
  ex.add_node(robot.node);
  // Before any request: ignored (book is still sought once the search starts).
  robot.found_elsewhere("book");
  ex.spin_until([] { return false; }, 200ms);
  robot.request({"rice", "book", "cup"});
  ASSERT_TRUE(ex.spin_until([&] { return robot.looks.size() == 1; }, 30s));
  EXPECT_TRUE(names(robot.looks[0].objects, "book"));

  // Malformed, or not in the request: ignored.
  robot.found_elsewhere("");
  robot.found_elsewhere("cup", std::numeric_limits<double>::quiet_NaN());
  robot.found_elsewhere("trackball");
  // Another robot found book while this one looks at view 1.
  robot.found_elsewhere("book");
  ASSERT_TRUE(ex.spin_until([&] { return robot.planner_told("book"); }, 30s))
      << "the planner drops book's views as for this robot's own finds";
  EXPECT_FALSE(robot.planner_told("cup"));

  // Vision sees book as well: it is not this robot's find.
  robot.answer({"rice", "book"});
  ASSERT_TRUE(ex.spin_until([&] { return robot.looks.size() == 2; }, 30s));
  robot.answer({});
  ASSERT_TRUE(ex.spin_until([&] { return robot.looks.size() == 3; }, 30s));
  for (const auto& look : robot.looks) {
    if (look.view_id != 1) {
      EXPECT_FALSE(names(look.objects, "book")) << "view " << look.view_id;
      EXPECT_TRUE(names(look.objects, "cup")) << "view " << look.view_id;
    }
  }
  ASSERT_TRUE(robot.status);
  EXPECT_FALSE(names(robot.status->objects_left, "book"));
  EXPECT_TRUE(names(robot.status->objects_left, "cup"));

  robot.answer({"cup"});
  ASSERT_TRUE(ex.spin_until([&] { return robot.ended(); }, 30s))
      << "every object found, here or elsewhere";
  EXPECT_EQ(robot.found, (std::vector<std::string>{"rice", "cup"}));
  EXPECT_EQ(robot.status->objects_found, (std::vector<std::string>{"rice", "cup"}));
  EXPECT_TRUE(robot.status->objects_left.empty());
}

TEST(SearchManagerFoundElsewhere, LastObjectFoundElsewhereEndsTheSearch) {
  auto c = Context::create();
  auto search = manager(c);
  Robot robot(c);
  Executor ex(c);
  ex.add_node(search);
  ex.add_node(robot.node);
  robot.request({"rice", "book"});
  ASSERT_TRUE(ex.spin_until([&] { return robot.looks.size() == 1; }, 30s));
  robot.answer({"rice"});
  ASSERT_TRUE(ex.spin_until([&] { return robot.looks.size() == 2; }, 30s));
  robot.found_elsewhere("book");
  ASSERT_TRUE(ex.spin_until([&] { return robot.ended(); }, 30s));
  EXPECT_EQ(robot.status->message, "every object found");
  EXPECT_EQ(robot.found, std::vector<std::string>{"rice"});
  EXPECT_EQ(robot.looks.size(), 2u);
}
