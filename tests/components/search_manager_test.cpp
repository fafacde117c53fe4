// The search manager in-process against a scripted robot (planner, base and vision played by the
// test): objects another robot found (search/found_elsewhere, issue 27) leave this robot's search
// as its own finds do, without being counted as its own; a plan in two passes (the planner's
// second_pass) is searched in its order, returning to a node for what pass 1 did not find, and
// with second_look_needs_evidence only for objects a hypothesis of pass 1 puts near the view.
#include "components/search/search_manager.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>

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

std::shared_ptr<lookout::search::SearchManager> manager(const std::shared_ptr<Context>& c,
                                                        bool needs_evidence = false) {
  NodeOptions o;
  o.context = c;
  o.name = "search";
  o.class_name = "lookout::search::SearchManager";
  o.where = {"test.launch.yaml", 1};
  const std::map<std::string, std::string> params{
      {"objects_file", objects_file().string()},
      {"auto_start", "false"},
      {"pose_refinement", "false"},
      {"second_look_needs_evidence", needs_evidence ? "true" : "false"}};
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
    graph_pub =
        node->create_publisher<lookout_msgs::msg::NavGraph>("/nav_graph", QosProfile::latched());
    detections_pub =
        node->create_publisher<lookout_msgs::msg::Detections>("/search/detections", "sensor_data");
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
          if (g.node_id >= 0) goals.push_back(g.node_id);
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
    if (layout.empty()) {
      for (int node_id : {1, 2, 3}) layout.push_back({node_id, r.objects});
    }
    for (const auto& [node_id, objects] : layout) {
      lookout_msgs::msg::PlannedView v;
      v.view_id = static_cast<uint32_t>(p.views.size() + 1);
      v.node_id = node_id;
      v.objects = objects;
      if (pans.size() > p.views.size()) v.pan = pans[p.views.size()];
      p.views.push_back(v);
    }
    p.horizontal_fov = horizontal_fov;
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

  // The nav graph: node id -> (x, y).
  void graph(const std::map<int, std::pair<double, double>>& nodes) {
    lookout_msgs::msg::NavGraph g;
    for (const auto& [id, xy] : nodes) {
      lookout_msgs::msg::NavNode n;
      n.id = id;
      n.x = xy.first;
      n.y = xy.second;
      g.nodes.push_back(n);
    }
    graph_pub->publish(g);
  }

  // Vision's hypothesis of `object` in a frame of the last look, at camera pan `pan` (relative to
  // the base) and magnification `zoom`.
  void hypothesis(const std::string& object, double pan, double zoom) {
    lookout_msgs::msg::Detections d;
    d.request_id = looks.back().request_id;
    d.view_id = looks.back().view_id;
    d.pan = pan;
    d.zoom = zoom;
    lookout_msgs::msg::Hypothesis h;
    h.object = object;
    d.hypotheses.push_back(h);
    detections_pub->publish(d);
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
  std::shared_ptr<Publisher<lookout_msgs::msg::NavGraph>> graph_pub;
  std::shared_ptr<Publisher<lookout_msgs::msg::Detections>> detections_pub;
  std::vector<std::shared_ptr<Executable>> subs;
  bool planned = false;
  // The plan's views in order, (node, objects); empty: one view per node 1, 2, 3 for every
  // object requested. View ids count from 1 in this order.
  std::vector<std::pair<int, std::vector<std::string>>> layout;
  std::vector<double> pans;     // per view of `layout`, map frame (default 0)
  double horizontal_fov = 0.0;  // the plan's
  std::vector<int> goals;       // nodes the base was sent to, in order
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

// The planner's two passes (second_pass): pass 1 looks at nodes 1 and 2, pass 2 returns to node 1
// and goes on to nodes 3 and 2. Pass 2 looks only for what pass 1 did not find, skips a view whose
// objects were all found, and drives back to node 1, which the paper's order (every view of a node
// before driving on, never back) would have searched at once, before pass 1 was over.
TEST(SearchManagerPasses, SecondPassReturnsToANodeForTheObjectsNotFound) {
  auto c = Context::create();
  auto search = manager(c);
  Robot robot(c);
  robot.layout = {{1, {"rice", "book"}},  // view 1, pass 1
                  {2, {"cup"}},           // view 2, pass 1
                  {1, {"rice", "book"}},  // view 3, pass 2
                  {3, {"rice"}},          // view 4, pass 2
                  {2, {"cup"}}};          // view 5, pass 2
  Executor ex(c);
  ex.add_node(search);
  ex.add_node(robot.node);
  robot.request({"rice", "book", "cup"});
  ASSERT_TRUE(ex.spin_until([&] { return robot.looks.size() == 1; }, 30s));
  EXPECT_EQ(robot.looks[0].view_id, 1u);
  robot.answer({"rice"});
  ASSERT_TRUE(ex.spin_until([&] { return robot.looks.size() == 2; }, 30s));
  EXPECT_EQ(robot.looks[1].view_id, 2u) << "pass 1 goes on to node 2 before node 1's pass 2";
  robot.answer({});
  ASSERT_TRUE(ex.spin_until([&] { return robot.looks.size() == 3; }, 30s));
  EXPECT_EQ(robot.looks[2].view_id, 3u);
  EXPECT_EQ(robot.looks[2].objects, std::vector<std::string>{"book"})
      << "pass 2 looks only for what pass 1 did not find";
  robot.answer({});
  ASSERT_TRUE(ex.spin_until([&] { return robot.looks.size() == 4; }, 30s));
  EXPECT_EQ(robot.looks[3].view_id, 5u) << "view 4 looks only for rice, found in pass 1";
  EXPECT_EQ(robot.looks[3].objects, std::vector<std::string>{"cup"});
  robot.answer({"cup"});
  ASSERT_TRUE(ex.spin_until([&] { return robot.ended(); }, 30s));
  EXPECT_EQ(robot.status->message, "every planned view searched");
  EXPECT_EQ(robot.goals, (std::vector<int>{1, 2, 1, 2}));
  EXPECT_EQ(robot.found, (std::vector<std::string>{"rice", "cup"}));
}

// A plan that visits each node once (the paper's) keeps the paper's order: every view of a node
// before driving on, never back to a node left behind.
TEST(SearchManagerPasses, OnePassFinishesEachNodeAndNeverReturns) {
  auto c = Context::create();
  auto search = manager(c);
  Robot robot(c);
  robot.layout = {{1, {"rice", "book"}}, {1, {"book"}}, {2, {"cup"}}, {2, {"book"}}};
  Executor ex(c);
  ex.add_node(search);
  ex.add_node(robot.node);
  robot.request({"rice", "book", "cup"});
  for (std::size_t k = 1; k <= 4; ++k) {
    ASSERT_TRUE(ex.spin_until([&] { return robot.looks.size() == k; }, 30s));
    EXPECT_EQ(robot.looks[k - 1].view_id, k);
    robot.answer({});
  }
  ASSERT_TRUE(ex.spin_until([&] { return robot.ended(); }, 30s));
  EXPECT_EQ(robot.goals, (std::vector<int>{1, 2}));
}

// With second_look_needs_evidence, pass 2 looks for an object only where a hypothesis of pass 1
// points: node 1 at (0, 0) raised one of the book towards +x (zoomed in) and none of rice or
// the cup. Pass 2 at node 1 facing +x looks for the book only; at node 3 (0, 4) facing -y, for
// the cup alone, it is skipped (no drive there); at node 2 (4, 0) facing node 1 (-x, across the
// book's ray), for the book only.
TEST(SearchManagerPasses, SecondPassLooksOnlyNearAHypothesisOfPassOne) {
  auto c = Context::create();
  auto search = manager(c, true);
  Robot robot(c);
  robot.layout = {{1, {"rice", "book", "cup"}},  // view 1, pass 1
                  {2, {"cup"}},                  // view 2, pass 1
                  {1, {"rice", "book"}},         // view 3, pass 2
                  {3, {"cup"}},                  // view 4, pass 2
                  {2, {"rice", "book"}}};        // view 5, pass 2
  robot.pans = {0.0, std::numbers::pi / 2, 0.0, -std::numbers::pi / 2, std::numbers::pi};
  robot.horizontal_fov = 60 * std::numbers::pi / 180;
  robot.graph({{1, {0.0, 0.0}}, {2, {4.0, 0.0}}, {3, {0.0, 4.0}}});
  Executor ex(c);
  ex.add_node(search);
  ex.add_node(robot.node);
  robot.request({"rice", "book", "cup"});
  ASSERT_TRUE(ex.spin_until([&] { return robot.looks.size() == 1; }, 30s));
  robot.hypothesis("book", 0.0, 4.0);
  ex.spin_until([] { return false; }, 200ms);  // delivered before the view's answer
  robot.answer({});
  ASSERT_TRUE(ex.spin_until([&] { return robot.looks.size() == 2; }, 30s));
  EXPECT_EQ(robot.looks[1].view_id, 2u);
  robot.answer({});
  ASSERT_TRUE(ex.spin_until([&] { return robot.looks.size() == 3; }, 30s));
  EXPECT_EQ(robot.looks[2].view_id, 3u);
  EXPECT_EQ(robot.looks[2].objects, std::vector<std::string>{"book"})
      << "rice gave no hypothesis in pass 1";
  robot.answer({});
  ASSERT_TRUE(ex.spin_until([&] { return robot.looks.size() == 4; }, 30s));
  EXPECT_EQ(robot.looks[3].view_id, 5u) << "view 4 is for the cup alone, of which nothing was seen";
  EXPECT_EQ(robot.looks[3].objects, std::vector<std::string>{"book"});
  robot.answer({});
  ASSERT_TRUE(ex.spin_until([&] { return robot.ended(); }, 30s));
  EXPECT_EQ(robot.goals, (std::vector<int>{1, 2, 1, 2})) << "never driven to node 3";
}
