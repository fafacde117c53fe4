// The JSON the dashboard page reads: what each message becomes, how views are marked done,
// how a new or restarted search resets the old one, and that bad samples are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <thread>

#include "dashboard/dashboard_state.hpp"
#include "dashboard/images.hpp"

using namespace lookout::dashboard;
using namespace lookout_msgs::msg;
using nlohmann::json;

namespace {

NavGraph graph() {
  NavGraph g;
  g.nodes = {{1, 1.0, 1.8, false, 0}, {2, 3.0, 1.2, true, -1}, {3, 5.0, 1.8, false, 1}};
  g.edges = {{1, 2}, {2, 3}};
  return g;
}

ViewPlan plan(uint32_t request, uint32_t revision) {
  ViewPlan p;
  p.request_id = request;
  p.revision = revision;
  p.planner = "grid";
  p.total_pairs = 10;
  PlannedView a;
  a.view_id = 0;
  a.node_id = 1;
  a.pan = 0.5;
  a.tilt = -0.5;
  a.objects = {"book", "cup"};
  PlannedView b = a;
  b.view_id = 1;
  b.tilt = 0.0;
  PlannedView c = a;
  c.view_id = 2;
  c.node_id = 3;
  c.status = PlannedView::DROPPED;
  p.views = {a, b, c};
  return p;
}

SearchStatus status(uint32_t request, uint8_t state, uint32_t view, double robot_time) {
  SearchStatus s;
  s.request_id = request;
  s.state = state;
  s.view_id = view;
  s.room_id = 0;
  s.node_id = 1;
  s.robot_time = robot_time;
  s.objects_left = {"cup"};
  s.objects_found = {"book"};
  s.message = "looking";
  return s;
}

ObjectFound found(uint32_t request, const std::string& name) {
  ObjectFound f;
  f.request_id = request;
  f.object = name;
  f.position = {0.3, 2.2, 1.2};
  f.distance = 0.84;
  f.distance_method = Hypothesis::DISTANCE_SIFT;
  f.matched_features = 184;
  f.training_features = 895;
  f.node_id = 1;
  f.view_id = 1;
  f.robot_time = 35.5;
  return f;
}

BaseState base(double x, double y, double robot_time) {
  BaseState b;
  b.pose.x = x;
  b.pose.y = y;
  b.pose.theta = 0.25;
  b.node_id = 1;
  b.status = BaseState::MOVING;
  b.robot_time = robot_time;
  return b;
}

std::string view_state(const json& j, uint32_t id) {
  for (const auto& v : j["plan"]["views"]) {
    if (v["id"] == id) return v["state"];
  }
  return "missing";
}

}  // namespace

TEST(DashboardJson, EmptyStateHasEveryKeyThePageReads) {
  DashboardState s;
  const json j = s.to_json();
  for (const char* key : {"version", "search_epoch", "request_id", "map", "graph", "plan", "robot",
                          "path", "ptz", "status", "found", "frame", "detections",
                          "frame_detections", "fleet", "received", "rejected"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_TRUE(j["map"].is_null());
  EXPECT_TRUE(j["found"].is_array());
  EXPECT_TRUE(j["found"].empty());
}

TEST(DashboardJson, MapAndGraph) {
  DashboardState s;
  nav_msgs::msg::OccupancyGrid m;
  m.header.frame_id = "map";
  m.info.resolution = 0.05f;
  m.info.width = 4;
  m.info.height = 2;
  m.info.origin.position.x = -0.1;
  m.info.origin.position.y = -0.2;
  m.data = {0, 100, -1, 0, 0, 0, 50, 0};
  ASSERT_EQ(s.on_map(m, encode_map_png(m)), "");
  ASSERT_EQ(s.on_graph(graph()), "");
  const json j = s.to_json();
  EXPECT_EQ(j["map"]["width"], 4);
  EXPECT_EQ(j["map"]["height"], 2);
  EXPECT_NEAR(j["map"]["resolution"].get<double>(), 0.05, 1e-6);
  EXPECT_EQ(j["map"]["origin"], json::array({-0.1, -0.2}));
  EXPECT_EQ(j["map"]["image"], "api/map.png");
  EXPECT_EQ(j["map"]["seq"], 1);
  ASSERT_EQ(j["graph"]["nodes"].size(), 3u);
  EXPECT_EQ(j["graph"]["nodes"][1],
            json({{"id", 2}, {"x", 3.0}, {"y", 1.2}, {"door", true}, {"room", -1}}));
  EXPECT_EQ(j["graph"]["edges"], json::parse("[[1,2],[2,3]]"));
  // The PNG is the grid, row for row: free white, occupied black, unknown grey.
  const auto png = s.map_png();
  ASSERT_TRUE(png);
  const cv::Mat img =
      cv::imdecode(std::vector<uchar>(png->begin(), png->end()), cv::IMREAD_GRAYSCALE);
  ASSERT_EQ(img.cols, 4);
  ASSERT_EQ(img.rows, 2);
  EXPECT_EQ(img.at<uint8_t>(0, 0), 255);
  EXPECT_EQ(img.at<uint8_t>(0, 1), 0);
  EXPECT_EQ(img.at<uint8_t>(0, 2), 170);
  EXPECT_EQ(img.at<uint8_t>(1, 2), 128);
}

TEST(DashboardJson, ViewsAreMarkedCurrentThenDone) {
  DashboardState s;
  ASSERT_EQ(s.on_plan(plan(1, 0)), "");
  json j = s.to_json();
  EXPECT_EQ(j["plan"]["planner"], "grid");
  EXPECT_EQ(view_state(j, 0), "pending");
  EXPECT_EQ(view_state(j, 2), "dropped");
  EXPECT_EQ(j["plan"]["views"][0]["objects"], json::array({"book", "cup"}));
  ASSERT_EQ(s.on_status(status(1, SearchStatus::LOOKING, 0, 10)), "");
  j = s.to_json();
  EXPECT_EQ(view_state(j, 0), "current");
  EXPECT_EQ(j["status"]["state"], "looking");
  EXPECT_EQ(j["status"]["objects_left"], json::array({"cup"}));
  ASSERT_EQ(s.on_status(status(1, SearchStatus::LOOKING, 1, 11)), "");
  j = s.to_json();
  EXPECT_EQ(view_state(j, 0), "done");
  EXPECT_EQ(view_state(j, 1), "current");
  ASSERT_EQ(s.on_status(status(1, SearchStatus::MOVING, 1, 12)), "");
  j = s.to_json();
  EXPECT_EQ(view_state(j, 1), "done");
  EXPECT_EQ(j["plan"]["views_done"], 2);
  EXPECT_EQ(j["plan"]["views_pending"], 0);
  EXPECT_EQ(j["plan"]["views_dropped"], 1);
  // The planner's changes: views 0 and 1 searched, then a find drops view 0 (done: it stays
  // done) and leaves view 1 with one object.
  ViewPlanChanges c;
  c.request_id = 1;
  c.base_revision = 0;
  c.revision = 1;
  c.done_views = {0, 1};
  ASSERT_EQ(s.on_plan_changes(c), "");
  c.base_revision = 1;
  c.revision = 2;
  c.done_views.clear();
  c.dropped_views = {0};
  PlannedView changed = plan(1, 0).views[1];
  changed.objects = {"cup"};
  changed.status = PlannedView::DONE;
  c.changed_views = {changed};
  c.removed_objects = {"book"};
  ASSERT_EQ(s.on_plan_changes(c), "");
  EXPECT_FALSE(s.plan_request());
  j = s.to_json();
  EXPECT_EQ(j["plan"]["revision"], 2);
  EXPECT_EQ(j["plan"]["views"].size(), 3u);
  EXPECT_EQ(view_state(j, 0), "done");
  EXPECT_EQ(view_state(j, 1), "done");
  EXPECT_EQ(j["plan"]["views"][1]["objects"], json::array({"cup"}));
  // A change against a revision it does not hold: a missed one; it asks for the whole plan.
  c.base_revision = 5;
  c.revision = 6;
  ASSERT_EQ(s.on_plan_changes(c), "");
  const auto asked = s.plan_request();
  ASSERT_TRUE(asked);
  EXPECT_EQ(asked->request_id, 1u);
  EXPECT_EQ(asked->revision, 2u);
  EXPECT_EQ(s.to_json()["plan"]["revision"], 2);
  // The whole plan of revision 5 comes: the held change applies on it.
  ASSERT_EQ(s.on_plan(plan(1, 5)), "");
  EXPECT_FALSE(s.plan_request());
  EXPECT_EQ(s.to_json()["plan"]["revision"], 6);
}

TEST(DashboardJson, AnOlderRevisionMeansTheSearchWasRestarted) {
  DashboardState s;
  ASSERT_EQ(s.on_status(status(1, SearchStatus::LOOKING, 0, 50)), "");
  ASSERT_EQ(s.on_plan(plan(1, 2)), "");
  ASSERT_EQ(s.on_found(found(1, "book")), "");
  ASSERT_EQ(s.on_status(status(1, SearchStatus::LOOKING, 1, 51)), "");
  // A restarted planner (same request id, revision 0) comes before the new search's status.
  ASSERT_EQ(s.on_plan(plan(1, 0)), "");
  json j = s.to_json();
  EXPECT_EQ(j["search_epoch"], 1);
  EXPECT_TRUE(j["found"].empty());
  EXPECT_EQ(j["plan"]["revision"], 0);
  EXPECT_EQ(view_state(j, 0), "pending");
  // Its status, robot time starting over, does not reset the search a second time.
  ASSERT_EQ(s.on_status(status(1, SearchStatus::PLANNING, 0, 0)), "");
  j = s.to_json();
  EXPECT_EQ(j["search_epoch"], 1);
  EXPECT_EQ(j["plan"]["revision"], 0);
}

TEST(DashboardJson, FoundObjectsRobotAndPath) {
  DashboardState s;
  ASSERT_EQ(s.on_status(status(1, SearchStatus::LOOKING, 0, 10)), "");
  ASSERT_EQ(s.on_found(found(1, "book")), "");
  ASSERT_EQ(s.on_found(found(1, "book")), "");  // the same object again: one row
  ASSERT_EQ(s.on_found(found(1, "cup")), "");
  for (double x : {1.0, 1.01, 1.5, 2.0}) ASSERT_EQ(s.on_base(base(x, 1.8, 20 + x)), "");
  const json j = s.to_json();
  ASSERT_EQ(j["found"].size(), 2u);
  const json& f = j["found"][0];
  EXPECT_EQ(f["object"], "book");
  EXPECT_EQ(f["position"], json::array({0.3, 2.2, 1.2}));
  EXPECT_EQ(f["distance"], 0.84);
  EXPECT_EQ(f["distance_method"], "SIFT");
  EXPECT_EQ(f["matched_features"], 184);
  EXPECT_EQ(f["training_features"], 895);
  EXPECT_EQ(f["node"], 1);
  EXPECT_EQ(f["view"], 1);
  EXPECT_EQ(f["robot_time"], 35.5);
  EXPECT_EQ(j["robot"]["x"], 2.0);
  EXPECT_EQ(j["robot"]["theta"], 0.25);
  EXPECT_EQ(j["robot"]["status"], "moving");
  // 1.01 is within 5 cm of 1.0: not a new point.
  EXPECT_EQ(j["path"], json::parse("[[1.0,1.8],[1.5,1.8],[2.0,1.8]]"));
}

TEST(DashboardJson, DetectionsArePairedWithTheirFrame) {
  DashboardState s;
  Detections d;
  d.header.stamp.sec = 12;
  d.header.stamp.nanosec = 500;
  d.view_id = 4;
  d.step = Detections::STEP_MIDDLE;
  d.zoom = 2.5;
  d.hypotheses = {{"cup", 10, 20, 30, 40, 0.75f, 1.5f, Hypothesis::DISTANCE_VOTE_MATRIX}};
  d.zoom_windows = {{{"cup", "book"}, 5, 6, 100, 75, 3.2, 2}};
  ASSERT_EQ(s.on_detections(d), "");
  json j = s.to_json();
  EXPECT_EQ(j["detections"]["stamp"], "12.500");
  EXPECT_EQ(j["detections"]["step"], "middle");
  EXPECT_EQ(j["detections"]["hypotheses"][0]["object"], "cup");
  EXPECT_EQ(j["detections"]["hypotheses"][0]["width"], 30);
  EXPECT_EQ(j["detections"]["hypotheses"][0]["distance_method"], "vote matrix");
  EXPECT_EQ(j["detections"]["zoom_windows"][0]["objects"], json::array({"cup", "book"}));
  EXPECT_EQ(j["detections"]["zoom_windows"][0]["magnification"], 3.2);
  EXPECT_TRUE(j["frame_detections"].is_null());  // no frame on show yet
  EncodedFrame f;
  f.seq = 1;
  f.stamp = "12.500";
  f.width = 320;
  f.height = 240;
  f.jpeg = std::make_shared<const std::string>("jpeg bytes");
  s.on_frame(f);
  j = s.to_json();
  EXPECT_EQ(j["frame"]["seq"], 1);
  EXPECT_EQ(j["frame"]["image"], "api/frame.jpg");
  EXPECT_EQ(j["frame_detections"]["view"], 4);
  f.seq = 2;
  f.stamp = "13.0";
  s.on_frame(f);
  EXPECT_TRUE(s.to_json()["frame_detections"].is_null());
}

TEST(DashboardJson, ANewSearchClearsTheOldOne) {
  DashboardState s;
  ASSERT_EQ(s.on_plan(plan(1, 0)), "");
  ASSERT_EQ(s.on_status(status(1, SearchStatus::LOOKING, 0, 50)), "");
  ASSERT_EQ(s.on_found(found(1, "book")), "");
  ASSERT_EQ(s.on_status(status(1, SearchStatus::DONE, 0, 60)), "");
  EXPECT_EQ(s.to_json()["found"].size(), 1u);
  EXPECT_EQ(view_state(s.to_json(), 0), "done");
  // Another request: the old search's results go.
  ASSERT_EQ(s.on_status(status(2, SearchStatus::PLANNING, 0, 61)), "");
  json j = s.to_json();
  EXPECT_EQ(j["request_id"], 2);
  EXPECT_EQ(j["search_epoch"], 1);
  EXPECT_TRUE(j["found"].empty());
  EXPECT_TRUE(j["plan"].is_null());
  ASSERT_EQ(s.on_plan(plan(2, 0)), "");
  ASSERT_EQ(s.on_found(found(2, "cup")), "");
  ASSERT_EQ(s.to_json()["found"].size(), 1u);
  // The same request id again from a restarted container: robot time starts over.
  ASSERT_EQ(s.on_status(status(2, SearchStatus::PLANNING, 0, 3)), "");
  j = s.to_json();
  EXPECT_EQ(j["search_epoch"], 2);
  EXPECT_TRUE(j["found"].empty());
  EXPECT_TRUE(j["plan"].is_null());
  ASSERT_EQ(s.on_plan(plan(2, 0)), "");
  EXPECT_EQ(view_state(s.to_json(), 0), "pending");
}

TEST(DashboardJson, ARejectedRequestLeavesTheRunningSearchAlone) {
  DashboardState s;
  ASSERT_EQ(s.on_status(status(1, SearchStatus::LOOKING, 0, 50)), "");
  ASSERT_EQ(s.on_found(found(1, "book")), "");
  auto rejected = status(7, SearchStatus::FAILED, 0, 0);
  rejected.message = "request 7 rejected: unknown object 'unicorn'";
  ASSERT_EQ(s.on_status(rejected), "");
  const json j = s.to_json();
  EXPECT_EQ(j["request_id"], 1);
  EXPECT_EQ(j["found"].size(), 1u);
  EXPECT_EQ(j["status"]["state"], "looking");
  EXPECT_EQ(j["status"]["message"], rejected.message);
}

TEST(DashboardJson, BadSamplesAreRefusedWithAReason) {
  DashboardState s;
  nav_msgs::msg::OccupancyGrid m;
  m.info.resolution = 0.05f;
  m.info.width = 4;
  m.info.height = 2;
  m.data = {0, 0, 0};  // 3 values for 8 cells
  EXPECT_NE(s.on_map(m, nullptr), "");
  EXPECT_THROW(encode_map_png(m), std::invalid_argument);
  EXPECT_NE(s.on_base(base(std::nan(""), 0, 1)), "");
  auto f = found(1, "book");
  f.position.x = std::numeric_limits<double>::infinity();
  EXPECT_NE(s.on_found(f), "");
  EXPECT_NE(s.on_found(found(1, "")), "");
  EXPECT_NE(s.on_status(status(1, 99, 0, 0)), "");
  auto p = plan(1, 0);
  p.views[0].pan = std::nan("");
  EXPECT_NE(s.on_plan(p), "");
  const json j = s.to_json();
  EXPECT_TRUE(j["map"].is_null());
  EXPECT_TRUE(j["found"].empty());
  EXPECT_TRUE(j["robot"].is_null());
  EXPECT_EQ(j["rejected"]["map"], 1);
  EXPECT_EQ(j["rejected"]["found"], 2);
  // Non-finite numbers inside an accepted message become null, never invalid JSON.
  auto d = found(1, "cup");
  d.distance = std::nan("");
  ASSERT_EQ(s.on_found(d), "");
  EXPECT_TRUE(s.to_json()["found"][0]["distance"].is_null());
  // A name that is not UTF-8 still gives JSON the page can parse.
  ASSERT_EQ(s.on_found(found(1, "bad\xff")), "");
  EXPECT_NO_THROW(json::parse(s.to_json().dump(-1, ' ', false, json::error_handler_t::replace)));
}

TEST(FrameJpeg, EncodesAndRefusesWhatItCannotShow) {
  sensor_msgs::msg::Image img;
  img.width = 8;
  img.height = 4;
  img.encoding = "rgb8";
  img.step = 24;
  img.data.assign(96, 200);
  const std::string jpeg = encode_jpeg(img);
  ASSERT_GT(jpeg.size(), 100u);
  const cv::Mat back = cv::imdecode(std::vector<uchar>(jpeg.begin(), jpeg.end()), cv::IMREAD_COLOR);
  EXPECT_EQ(back.cols, 8);
  EXPECT_EQ(back.rows, 4);
  img.data.resize(50);
  EXPECT_THROW(encode_jpeg(img), std::invalid_argument);
  img.data.assign(96, 0);
  img.encoding = "32FC1";
  EXPECT_THROW(encode_jpeg(img), std::invalid_argument);
}

TEST(FrameJpeg, EncoderKeepsToItsRateAndDropsFrames) {
  std::mutex m;
  std::vector<EncodedFrame> out;
  {
    FrameEncoder enc(
        5.0,
        [&](EncodedFrame f) {
          std::lock_guard lock(m);
          out.push_back(std::move(f));
        },
        nullptr);
    auto img = std::make_shared<sensor_msgs::msg::Image>();
    img->width = 32;
    img->height = 24;
    img->encoding = "bgr8";
    img->step = 96;
    img->data.assign(96 * 24, 90);
    // 100 frames in about 0.5 s: submit never waits, and at 5 Hz only a few are encoded.
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < 100; ++i) {
      img->header.stamp.sec = i;
      enc.submit(std::make_shared<const sensor_msgs::msg::Image>(*img));
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::this_thread::sleep_for(std::chrono::milliseconds(600));
    EXPECT_EQ(enc.submitted(), 100u);
    EXPECT_GT(enc.dropped(), 80u);
    std::lock_guard lock(m);
    EXPECT_GE(out.size(), 1u);
    EXPECT_LE(static_cast<double>(out.size()), (elapsed + 0.6) * 5.0 + 2.0);
  }
  // The last frame submitted is the one shown in the end.
  EXPECT_EQ(out.back().stamp, "99.0");
}

TEST(DashboardJson, TheHeadsWidestFieldOfViewIsItsViewAtZoomMinScaledBack) {
  PtzState p;
  p.zoom_min = 1.0;
  p.zoom = 4.0;
  p.horizontal_fov = 2.0 * std::atan(std::tan(0.8 / 2.0) / 4.0);  // 0.8 rad at 1x, zoomed 4x
  const json j = to_json(p);
  EXPECT_NEAR(j["widest_horizontal_fov"].get<double>(), 0.8, 1e-9);
  p.zoom_min = 0.0;  // a head that has not said its range yet
  EXPECT_TRUE(to_json(p)["widest_horizontal_fov"].is_null());
}

// Several robots (issue 27): each robot reported on /fleet/report, with its base and path, its
// rooms from the leader's share and what it found, live until its reports stop.
FleetReport report(const std::string& robot, int searching, std::vector<ObjectFound> finds = {}) {
  FleetReport r;
  r.robot = robot;
  r.request_id = 4;
  r.node_id = 3;
  r.robot_time = 120.0;
  r.searching = searching;
  r.rooms_done = {0};
  r.found = std::move(finds);
  r.state = SearchStatus::LOOKING;
  return r;
}

TEST(DashboardJson, SingleRobotHasNoFleet) {
  DashboardState s;
  ASSERT_EQ(s.on_base(base(1.0, 1.8, 1)), "");
  EXPECT_TRUE(s.to_json()["fleet"].is_null());
  EXPECT_TRUE(s.fleet_robots().empty());
}

TEST(DashboardJson, EveryRobotOfAFleetWithItsPathRoomsAndFinds) {
  DashboardState s;
  double now = 100.0;
  s.set_clock([&] { return now; });
  ASSERT_EQ(s.on_fleet_report(report("robot2", 1)), "");
  ASSERT_EQ(s.on_fleet_report(report("robot1", 2, {found(4, "book")})), "");
  EXPECT_EQ(s.fleet_robots(), (std::vector<std::string>{"robot1", "robot2"}));
  for (double x : {1.0, 1.5, 2.0}) ASSERT_EQ(s.on_robot_base("robot1", base(x, 1.8, x)), "");
  ASSERT_EQ(s.on_robot_base("robot2", base(5.0, 1.0, 3)), "");
  FleetShare share;
  share.request_id = 4;
  share.leader = "robot1";
  share.revision = 2;
  share.assignments = {{"robot1", {2, 5}}, {"robot2", {1, 3}}};
  share.makespan = 900.0;
  ASSERT_EQ(s.on_fleet_share(share), "");
  FleetShare old = share;
  old.revision = 1;
  old.assignments = {{"robot1", {7}}};
  ASSERT_EQ(s.on_fleet_share(old), "");  // old news: the share of revision 2 stands
  // The root namespace's own topics are untouched by the fleet.
  EXPECT_TRUE(s.to_json()["robot"].is_null());

  json j = s.to_json()["fleet"];
  ASSERT_EQ(j["robots"].size(), 2u);
  const json& one = j["robots"][0];
  EXPECT_EQ(one["name"], "robot1");
  EXPECT_EQ(one["state"], "live");
  EXPECT_EQ(one["search_state"], "looking");
  EXPECT_EQ(one["searching"], 2);
  EXPECT_EQ(one["rooms"], json::array({2, 5}));
  EXPECT_EQ(one["rooms_done"], json::array({0}));
  ASSERT_EQ(one["found"].size(), 1u);
  EXPECT_EQ(one["found"][0]["object"], "book");
  EXPECT_EQ(one["base"]["x"], 2.0);
  EXPECT_EQ(one["path"], json::parse("[[1.0,1.8],[1.5,1.8],[2.0,1.8]]"));
  const json& two = j["robots"][1];
  EXPECT_EQ(two["rooms"], json::array({1, 3}));
  EXPECT_TRUE(two["found"].empty());
  EXPECT_NE(one["color"], two["color"]) << "a colour per robot";
  EXPECT_EQ(j["leader"], "robot1");
  EXPECT_EQ(j["revision"], 2);
  EXPECT_EQ(j["makespan"], 900.0);

  // robot2 falls silent: lost after 5 s, its path and rooms still shown; robot1 reports on.
  now = 104.0;
  ASSERT_EQ(s.on_fleet_report(report("robot1", 5)), "");
  now = 106.0;
  j = s.to_json()["fleet"];
  EXPECT_EQ(j["robots"][0]["state"], "live");
  EXPECT_EQ(j["robots"][1]["state"], "lost");
  EXPECT_EQ(j["robots"][1]["base"]["x"], 5.0);
  // And it comes back.
  ASSERT_EQ(s.on_fleet_report(report("robot2", 3)), "");
  EXPECT_EQ(s.to_json()["fleet"]["robots"][1]["state"], "live");
}

TEST(DashboardJson, BadFleetSamplesAreRefusedWithAReason) {
  DashboardState s;
  EXPECT_NE(s.on_fleet_report(report("", 1)), "");
  EXPECT_NE(s.on_fleet_report(report("robot/1", 1)), "");
  FleetReport nan_time = report("robot1", 1);
  nan_time.robot_time = std::nan("");
  EXPECT_NE(s.on_fleet_report(nan_time), "");
  ObjectFound far = found(4, "cup");
  far.position.x = INFINITY;
  EXPECT_NE(s.on_fleet_report(report("robot1", 1, {far})), "");
  EXPECT_EQ(s.on_robot_base("robot1", base(1, 1, 1)),
            "robot 'robot1' has not reported on /fleet/report");
  EXPECT_TRUE(s.to_json()["fleet"].is_null());
  ASSERT_EQ(s.on_fleet_report(report("robot1", 1)), "");
  EXPECT_NE(s.on_robot_base("robot1", base(NAN, 1, 1)), "");
  FleetShare bad;
  bad.assignments = {{"", {1}}};
  EXPECT_NE(s.on_fleet_share(bad), "");
  EXPECT_EQ(s.to_json()["rejected"]["fleet_report"], 4);
}
