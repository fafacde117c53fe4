// `lookout play` of a recorded search drives the dashboard: a recording (written with our MCAP
// writer, each message's CDR as Cyclone serializes it, QoS profiles as lookout record writes
// them) holding a map, a plan, two found objects, a status and camera frames is played to a
// running lookout_dashboard, whose /api/state then shows them as it shows a live search.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "components/runtime/context.hpp"
#include "idl/type_registry.hpp"
#include "msg/all_types.hpp"
#include "tests/dashboard/http_get.hpp"
#include "tests/integration/child_process.hpp"
#include "tests/integration/dashboard_port.hpp"
#include "tools/record/bag_dds.hpp"
#include "tools/record/mcap.hpp"

using namespace lookout;
using namespace lookout::testing;
using namespace std::chrono_literals;
using nlohmann::json;

namespace {

// A recording made as lookout record makes one: a channel per topic with its ros2msg schema and
// its publisher's QoS, messages in CDR.
class Recording {
 public:
  Recording(const std::string& file, dds_entity_t participant)
      : writer_(file), participant_(participant) {}

  template <class T>
  void add(const std::string& topic, bool latched, const std::vector<T>& messages) {
    using TS = idl::TypeSupport<T>;
    const idl::TypeInfo* type = idl::find_ros_type(TS::kRosName);
    ASSERT_NE(type, nullptr) << TS::kRosName;
    const uint16_t schema = writer_.add_schema(type->ros_name, "ros2msg", type->msg_definition);
    bag::WriterQos qos;
    qos.reliable = true;
    qos.transient_local = latched;
    qos.keep_all = latched;
    qos.history_known = true;
    qos.depth = 10;
    const uint16_t channel = writer_.add_channel(
        schema, topic, "cdr", {{"offered_qos_profiles", bag::offered_qos_profiles({qos})}});
    const ddsi_sertype* st = bag::sertype_of(participant_, TS::descriptor(), TS::kRosName);
    for (const T& m : messages) {
      std::vector<uint8_t> cdr;
      ASSERT_TRUE(bag::to_cdr(st, m, cdr)) << topic;
      time_ += 10'000'000;  // 10 ms apart
      writer_.write(channel, time_, time_, cdr.data(), cdr.size());
    }
  }
  void close() { writer_.close(); }

 private:
  mcap::Writer writer_;
  dds_entity_t participant_;
  uint64_t time_ = 1'700'000'000'000'000'000ull;
};

lookout_msgs::msg::ObjectFound found(const std::string& name, double x) {
  lookout_msgs::msg::ObjectFound f;
  f.request_id = 7;
  f.object = name;
  f.position.x = x;
  f.position.y = 2.0;
  f.position.z = 0.8;
  f.distance = 1.5;
  f.distance_method = lookout_msgs::msg::Hypothesis::DISTANCE_SIFT;
  return f;
}

lookout_msgs::msg::PlannedView view(uint32_t id, int32_t node, double pan,
                                    std::vector<std::string> objects) {
  lookout_msgs::msg::PlannedView v;
  v.view_id = id;
  v.node_id = node;
  v.pan = pan;
  v.objects = std::move(objects);
  v.covered_pairs = 3;
  return v;
}

}  // namespace

TEST(PlayDashboard, APlayedSearchShowsItsPlanStatusAndFoundObjects) {
  TempDir dir("lookout-play-dashboard");
  const std::string file = (dir / "search.mcap").string();
  {
    auto context = runtime::Context::create();
    Recording r(file, context->participant());
    nav_msgs::msg::OccupancyGrid map;
    map.header.frame_id = "map";
    map.info.resolution = 0.5f;
    map.info.width = 6;
    map.info.height = 4;
    map.data.assign(24, 0);
    map.data[7] = 100;
    ASSERT_NO_FATAL_FAILURE(r.add("/map", true, std::vector{map}));
    lookout_msgs::msg::ViewPlan plan;
    plan.request_id = 7;
    plan.revision = 1;
    plan.planner = "octomap";
    plan.total_pairs = 6;
    plan.views = {view(0, 1, 0.3, {"book", "cup"}), view(1, 2, -1.2, {"cup"})};
    ASSERT_NO_FATAL_FAILURE(r.add("/search/plan", true, std::vector{plan}));
    ASSERT_NO_FATAL_FAILURE(
        r.add("/search/found", true, std::vector{found("book", 1.0), found("cup", 2.5)}));
    lookout_msgs::msg::SearchStatus status;
    status.request_id = 7;
    status.state = lookout_msgs::msg::SearchStatus::LOOKING;
    status.node_id = 2;
    status.views_done = 1;
    status.views_total = 2;
    status.objects_left = {"pen"};
    status.objects_found = {"book", "cup"};
    status.robot_time = 42.5;
    ASSERT_NO_FATAL_FAILURE(r.add("/search/status", true, std::vector{status}));
    sensor_msgs::msg::Image image;
    image.header.stamp.sec = 5;
    image.width = 32;
    image.height = 24;
    image.encoding = "bgr8";
    image.step = 96;
    image.data.assign(96 * 24, 128);
    ASSERT_NO_FATAL_FAILURE(r.add("/camera/image_raw", false, std::vector(3, image)));
    r.close();
  }

  ChildProcess dash({LOOKOUT_DASHBOARD, "--listen", "127.0.0.1:0", "--frame-rate", "20"});
  const auto port = wait_for_dashboard_port(dash);
  ASSERT_TRUE(port) << dash.err();
  // Every played topic waits for the dashboard's reader, so nothing is published unseen.
  ChildProcess play({LOOKOUT_PLAY, file, "--wait-for-subscribers"});

  json state;
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  auto shown = [](const json& s) {
    return !s.is_null() && !s["plan"].is_null() && !s["status"].is_null() &&
           s["found"].size() == 2 && !s["map"].is_null() && !s["frame"].is_null();
  };
  while (std::chrono::steady_clock::now() < deadline) {
    const auto r = http_get(*port, "/api/state");
    if (r.code == 200) state = json::parse(r.body);
    if (shown(state)) break;
    std::this_thread::sleep_for(100ms);
  }
  ASSERT_TRUE(shown(state)) << "last state: " << state.dump().substr(0, 2000) << "\n"
                            << "dashboard: " << dash.err() << "\nplay: " << play.err();
  EXPECT_EQ(play.wait(60s), 0) << play.err();

  EXPECT_EQ(state["plan"]["planner"], "octomap");
  ASSERT_EQ(state["plan"]["views"].size(), 2u);
  EXPECT_EQ(state["plan"]["views"][0]["objects"], json::array({"book", "cup"}));
  EXPECT_EQ(state["plan"]["views"][1]["node"], 2);
  EXPECT_EQ(state["status"]["objects_left"], json::array({"pen"}));
  EXPECT_EQ(state["status"]["robot_time"], 42.5);
  EXPECT_EQ(state["found"][0]["object"], "book");
  EXPECT_EQ(state["found"][1]["object"], "cup");
  EXPECT_EQ(state["found"][1]["position"][0], 2.5);
  EXPECT_EQ(state["map"]["width"], 6);
  EXPECT_EQ(state["frame"]["width"], 32);
  EXPECT_EQ(dash.stop(), 0) << dash.err();
}
