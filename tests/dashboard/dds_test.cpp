// lookout_dashboard as a process over loopback DDS, without a browser: latched topics reach a
// dashboard started after they were published, live topics follow, malformed samples are
// dropped with a warning while the dashboard keeps serving, and SIGINT stops it cleanly.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>

#include "components/runtime/executor.hpp"
#include "components/runtime/node.hpp"
#include "msg/all_types.hpp"
#include "tests/dashboard/http_get.hpp"
#include "tests/integration/child_process.hpp"
#include "tests/integration/dashboard_port.hpp"

using namespace lookout::runtime;
using namespace lookout::testing;
using namespace std::chrono_literals;
using nlohmann::json;

namespace {

json state(int port) {
  const auto r = http_get(port, "/api/state");
  if (r.code != 200) return nullptr;
  return json::parse(r.body);
}

lookout_msgs::msg::ObjectFound found(const std::string& name, double x) {
  lookout_msgs::msg::ObjectFound f;
  f.request_id = 1;
  f.object = name;
  f.position.x = x;
  f.position.y = 2.0;
  f.position.z = 0.8;
  f.distance = 1.5;
  f.distance_method = lookout_msgs::msg::Hypothesis::DISTANCE_SIFT;
  return f;
}

}  // namespace

TEST(DashboardProcess, ShowsLatchedAndLiveTopicsAndSurvivesBadSamples) {
  auto c = Context::create();
  NodeOptions o;
  o.context = c;
  o.name = "fake_search";
  auto node = std::make_shared<Node>(o);
  auto keep_all = QosProfile::latched();
  keep_all.history = History::kKeepAll;
  auto map_pub = node->create_publisher<nav_msgs::msg::OccupancyGrid>("/map", "latched");
  auto graph_pub = node->create_publisher<lookout_msgs::msg::NavGraph>("/nav_graph", "latched");
  auto plan_pub = node->create_publisher<lookout_msgs::msg::ViewPlan>("/search/plan", "latched");
  auto found_pub =
      node->create_publisher<lookout_msgs::msg::ObjectFound>("/search/found", keep_all);
  auto status_pub = node->create_publisher<lookout_msgs::msg::SearchStatus>("/search/status",
                                                                            QosProfile::latched());
  auto image_pub =
      node->create_publisher<sensor_msgs::msg::Image>("/camera/image_raw", "sensor_data");

  // Published before the dashboard exists: it must still get them.
  nav_msgs::msg::OccupancyGrid map;
  map.header.frame_id = "map";
  map.info.resolution = 0.5f;
  map.info.width = 6;
  map.info.height = 4;
  map.data.assign(24, 0);
  map.data[7] = 100;
  map_pub->publish(map);
  lookout_msgs::msg::NavGraph graph;
  graph.nodes = {{1, 0.5, 0.5, false, 0}, {2, 2.0, 1.5, false, 0}};
  graph.edges = {{1, 2}};
  graph_pub->publish(graph);
  lookout_msgs::msg::ViewPlan plan;
  plan.request_id = 1;
  plan.planner = "grid";
  plan.views = {{0, 1, 0, 0.3, 0.0, {"book", "cup"}, {}, 4, 0}};
  plan_pub->publish(plan);
  found_pub->publish(found("book", 1.0));
  found_pub->publish(found("cup", 2.0));

  ChildProcess dash({LOOKOUT_DASHBOARD, "--listen", "127.0.0.1:0", "--frame-rate", "20"});
  const auto port = wait_for_dashboard_port(dash);
  ASSERT_TRUE(port) << dash.err();

  Executor ex(c);
  ex.add_node(node);
  auto until = [&](const std::function<bool(const json&)>& pred, std::chrono::seconds timeout) {
    json last;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      ex.spin_until([] { return false; }, 100ms);
      last = state(*port);
      if (!last.is_null() && pred(last)) return last;
    }
    ADD_FAILURE() << "timed out; last state: " << last.dump().substr(0, 2000) << "\n" << dash.err();
    return last;
  };
  json j = until(
      [](const json& s) {
        return !s["map"].is_null() && !s["graph"].is_null() && !s["plan"].is_null() &&
               s["found"].size() == 2;
      },
      30s);
  EXPECT_EQ(j["map"]["width"], 6);
  EXPECT_EQ(j["graph"]["nodes"].size(), 2u);
  EXPECT_EQ(j["plan"]["views"][0]["objects"], json::array({"book", "cup"}));
  EXPECT_EQ(j["found"][1]["object"], "cup");
  EXPECT_EQ(j["found"][1]["position"][0], 2.0);
  EXPECT_EQ(http_get(*port, "/api/map.png").body.substr(1, 3), "PNG");

  // Live topics, once the dashboard's readers are matched.
  ASSERT_TRUE(ex.spin_until([&] { return image_pub->remote_subscription_count() > 0; }, 20s));
  ASSERT_TRUE(ex.spin_until([&] { return status_pub->remote_subscription_count() > 0; }, 20s));
  sensor_msgs::msg::Image bad;
  bad.width = 32;
  bad.height = 24;
  bad.encoding = "bgr8";
  bad.step = 96;
  bad.data.assign(100, 0);  // 100 bytes for a 32x24 image: malformed
  sensor_msgs::msg::Image image = bad;
  image.header.stamp.sec = 5;
  image.data.assign(96 * 24, 0);
  for (std::size_t i = 0; i < image.data.size(); ++i) image.data[i] = static_cast<uint8_t>(i % 251);
  auto nan_found = found("phantom", std::nan(""));
  lookout_msgs::msg::SearchStatus status;
  status.request_id = 1;
  status.state = lookout_msgs::msg::SearchStatus::LOOKING;
  status.objects_left = {"pen"};
  status.robot_time = 12.5;
  j = until(
      [&](const json& s) {
        image_pub->publish(bad);
        found_pub->publish(nan_found);
        image_pub->publish(image);
        status_pub->publish(status);
        return !s["frame"].is_null() && !s["status"].is_null() &&
               s["rejected"].value("found", 0) > 0;
      },
      30s);
  EXPECT_EQ(j["frame"]["width"], 32);
  EXPECT_EQ(j["frame"]["stamp"], "5.0");
  EXPECT_EQ(j["status"]["objects_left"], json::array({"pen"}));
  EXPECT_EQ(j["status"]["robot_time"], 12.5);
  EXPECT_EQ(j["found"].size(), 2u);  // the phantom with no position is not among them
  const auto jpeg = http_get(*port, "/api/frame.jpg");
  ASSERT_EQ(jpeg.code, 200);
  ASSERT_GE(jpeg.body.size(), 2u);
  EXPECT_EQ(static_cast<unsigned char>(jpeg.body[0]), 0xFF);
  EXPECT_EQ(static_cast<unsigned char>(jpeg.body[1]), 0xD8);

  EXPECT_EQ(dash.stop(), 0) << dash.err();
  const std::string log = dash.err();
  EXPECT_NE(log.find("'phantom' has a position that is not finite"), std::string::npos) << log;
  EXPECT_NE(log.find("stopping:"), std::string::npos) << log;
  ex.remove_node(node);
}

// Several robots (issue 27): a robot reported on /fleet/report is followed on its own
// /<robot>/base/state, and its rooms come from the latched /fleet/share.
TEST(DashboardProcess, FollowsEveryRobotOfAFleet) {
  auto c = Context::create();
  NodeOptions o;
  o.context = c;
  o.name = "fake_fleet";
  auto node = std::make_shared<Node>(o);
  auto report_pub = node->create_publisher<lookout_msgs::msg::FleetReport>("/fleet/report");
  auto share_pub = node->create_publisher<lookout_msgs::msg::FleetShare>("/fleet/share", "latched");
  auto base_pub = node->create_publisher<lookout_msgs::msg::BaseState>("/robot2/base/state");
  lookout_msgs::msg::FleetShare share;
  share.request_id = 1;
  share.leader = "robot2";
  share.revision = 1;
  share.assignments = {{"robot2", {3, 4}}};
  share_pub->publish(share);

  ChildProcess dash({LOOKOUT_DASHBOARD, "--listen", "127.0.0.1:0"});
  const auto port = wait_for_dashboard_port(dash);
  ASSERT_TRUE(port) << dash.err();
  Executor ex(c);
  ex.add_node(node);
  lookout_msgs::msg::FleetReport report;
  report.robot = "robot2";
  report.request_id = 1;
  report.searching = 3;
  report.found = {found("book", 1.0)};
  lookout_msgs::msg::BaseState base;
  base.pose.x = 4.5;
  base.pose.y = 1.5;
  json robot;
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (std::chrono::steady_clock::now() < deadline) {
    report_pub->publish(report);
    base_pub->publish(base);
    ex.spin_until([] { return false; }, 100ms);
    const json s = state(*port);
    if (s.is_null() || s["fleet"].is_null()) continue;
    robot = s["fleet"]["robots"][0];
    if (!robot["base"].is_null() && !robot["rooms"].empty()) break;
  }
  ASSERT_FALSE(robot.is_null()) << dash.err();
  EXPECT_EQ(robot["name"], "robot2");
  EXPECT_EQ(robot["state"], "live");
  EXPECT_EQ(robot["base"]["x"], 4.5);
  EXPECT_EQ(robot["rooms"], json::array({3, 4}));
  EXPECT_EQ(robot["found"][0]["object"], "book");
  EXPECT_EQ(dash.stop(), 0) << dash.err();
  ex.remove_node(node);
}

TEST(DashboardProcess, RefusesToListenOffLoopbackWithoutAToken) {
  ChildProcess dash({LOOKOUT_DASHBOARD, "--listen", "0.0.0.0:0"});
  EXPECT_EQ(dash.wait(20s), 2);
  EXPECT_NE(dash.err().find("needs a token"), std::string::npos) << dash.err();
  ChildProcess bad({LOOKOUT_DASHBOARD, "--listen", "127.0.0.1:99999"});
  EXPECT_EQ(bad.wait(20s), 2);
  EXPECT_NE(bad.err().find("port must be a number"), std::string::npos) << bad.err();
}
