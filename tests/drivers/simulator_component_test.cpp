// The Simulator component in-process: PTZ commands give settled frames taken where commanded,
// base goals arrive after path length / speed of modeled time, latched map and graph reach late
// subscribers, bad samples are rejected without a crash, bad worlds and parameters fail early.
#include "drivers/sim/components/simulator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <numbers>

#include "components/runtime/executor.hpp"
#include "components/runtime/registry.hpp"
#include "drivers/sim/components/messages.hpp"

using namespace lookout::runtime;
using namespace lookout::sim;
using namespace std::chrono_literals;
using lookout_msgs::msg::BaseState;
using lookout_msgs::msg::CameraFrameInfo;
using lookout_msgs::msg::NavGoal;
using lookout_msgs::msg::PtzCommand;
using lookout_msgs::msg::PtzState;
using sensor_msgs::msg::Image;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::string office() {
  return std::string(LOOKOUT_SOURCE_DIR) + "/launch_scripts/worlds/office_room.yaml";
}

NodeOptions sim_options(const std::shared_ptr<Context>& c,
                        std::map<std::string, std::string> params = {}) {
  NodeOptions o;
  o.context = c;
  o.name = "sim";
  o.class_name = "lookout::sim::Simulator";
  o.where = {"test.launch.yaml", 3};
  // Frames and scans only when something moves: the tests decide when.
  params.insert({"world", office()});
  params.insert({"camera_rate", "0"});
  params.insert({"scan_rate", "0"});
  params.insert({"state_rate", "0"});
  params.insert({"octomap_resolution", "0"});  // no OctoMap build (3 s) unless a test asks
  // Exact reported poses: the tests check the kinematics; the localization's error has its own.
  params.insert({"pose_error_xy", "0"});
  params.insert({"pose_error_theta_deg", "0"});
  for (const auto& [k, v] : params) o.parameters[k] = ParameterOverride{YAML::Load(v), o.where};
  return o;
}

std::shared_ptr<Node> plain_node(const std::shared_ptr<Context>& c, const std::string& name) {
  NodeOptions o;
  o.context = c;
  o.name = name;
  return std::make_shared<Node>(o);
}

double mean_abs_diff(const Image& a, const Image& b) {
  EXPECT_EQ(a.data.size(), b.data.size());
  double sum = 0;
  for (std::size_t i = 0; i < a.data.size(); ++i) {
    sum += std::abs(static_cast<int>(a.data[i]) - static_cast<int>(b.data[i]));
  }
  return sum / static_cast<double>(a.data.size());
}

// Everything a test client sees of the simulator.
struct Client {
  explicit Client(const std::shared_ptr<Context>& c) : node(plain_node(c, "client")) {
    images = node->create_subscription<Image>(
        "/camera/image_raw", "sensor_data",
        [this](std::shared_ptr<const Image> m) { image_log.push_back(std::move(m)); });
    infos = node->create_subscription<CameraFrameInfo>(
        "/camera/frame_info", "default",
        [this](const CameraFrameInfo& m) { info_log.push_back(m); });
    ptz_states = node->create_subscription<PtzState>(
        "/ptz/state", "default", [this](const PtzState& m) { ptz_log.push_back(m); });
    ptz_errors = node->create_subscription<std_msgs::msg::String>(
        "/ptz/error", "default",
        [this](const std_msgs::msg::String& m) { error_log.push_back(m.data); });
    base_states = node->create_subscription<BaseState>(
        "/base/state", "default", [this](const BaseState& m) { base_log.push_back(m); });
    scans = node->create_subscription<sensor_msgs::msg::LaserScan>(
        "/scan", "sensor_data",
        [this](const sensor_msgs::msg::LaserScan& m) { scan_log.push_back(m); });
    ptz = node->create_publisher<PtzCommand>("/ptz/command");
    goal = node->create_publisher<NavGoal>("/base/goal");
  }
  void command(uint32_t id, double pan, double tilt, double zoom) {
    PtzCommand c;
    c.command_id = id;
    c.pan = pan;
    c.tilt = tilt;
    c.zoom = zoom;
    ptz->publish(c);
  }
  void go(uint32_t id, int node_id, double x = 0, double y = 0, double theta = 0) {
    NavGoal g;
    g.goal_id = id;
    g.node_id = node_id;
    g.pose.x = x;
    g.pose.y = y;
    g.pose.theta = theta;
    goal->publish(g);
  }
  const BaseState* last_base(uint32_t goal_id, uint8_t status) const {
    for (auto it = base_log.rbegin(); it != base_log.rend(); ++it) {
      if (it->goal_id == goal_id && it->status == status) return &*it;
    }
    return nullptr;
  }

  std::shared_ptr<Node> node;
  std::shared_ptr<Subscription<Image>> images;
  std::shared_ptr<Subscription<CameraFrameInfo>> infos;
  std::shared_ptr<Subscription<PtzState>> ptz_states;
  std::shared_ptr<Subscription<std_msgs::msg::String>> ptz_errors;
  std::shared_ptr<Subscription<BaseState>> base_states;
  std::shared_ptr<Subscription<sensor_msgs::msg::LaserScan>> scans;
  std::shared_ptr<Publisher<PtzCommand>> ptz;
  std::shared_ptr<Publisher<NavGoal>> goal;
  std::vector<std::shared_ptr<const Image>> image_log;
  std::vector<CameraFrameInfo> info_log;
  std::vector<PtzState> ptz_log;
  std::vector<std::string> error_log;
  std::vector<BaseState> base_log;
  std::vector<sensor_msgs::msg::LaserScan> scan_log;
};

}  // namespace

TEST(SimulatorComponentTest, PtzCommandGivesASettledFrameTakenWhereCommanded) {
  auto c = Context::create();
  auto sim = std::make_shared<Simulator>(sim_options(c));
  Client client(c);
  Executor ex(c);
  ex.add_node(sim);
  ex.add_node(client.node);

  sim->capture();  // the view at pan 0 before any command
  ASSERT_TRUE(ex.spin_until([&] { return client.image_log.size() == 1; }, 10s));
  const auto before = client.image_log.back();
  EXPECT_EQ(before->encoding, "bgr8");
  EXPECT_EQ(before->width, 320u);
  EXPECT_EQ(before->height, 240u);
  EXPECT_EQ(before->step, 960u);

  client.command(7, 60 * kDeg, -10 * kDeg, 3.0);
  ASSERT_TRUE(ex.spin_until(
      [&] {
        return client.image_log.size() == 2 && client.info_log.size() == 2 &&
               client.ptz_log.size() == 2;
      },
      10s));
  const CameraFrameInfo& info = client.info_log.back();
  EXPECT_EQ(info.ptz.command_id, 7u);
  EXPECT_TRUE(info.ptz.settled);
  EXPECT_NEAR(info.ptz.pan, 60 * kDeg, 1e-12);
  EXPECT_NEAR(info.ptz.tilt, -10 * kDeg, 1e-12);
  EXPECT_NEAR(info.ptz.zoom, 3.0, 1e-12);
  EXPECT_NEAR(info.ptz.horizontal_fov, 2 * std::atan(std::tan(47.5 * kDeg / 2) / 3.0), 1e-9);
  EXPECT_EQ(info.header.frame_id, "camera");
  EXPECT_DOUBLE_EQ(info.camera_height, 1.0);
  // Node 1 of the office, heading +x.
  EXPECT_NEAR(info.base_pose.x, 1.0, 1e-12);
  EXPECT_NEAR(info.base_pose.y, 1.8, 1e-12);
  EXPECT_EQ(info.frame_seq, client.info_log.front().frame_seq + 1);
  // Pan 60 deg at 90 deg/s takes the longest: 2/3 s of modeled time (zoom 1->3 takes 1/3 s).
  const double settle = 60.0 / 90.0;
  EXPECT_NEAR(to_seconds(info.header.stamp), settle, 1e-6);
  EXPECT_NEAR(sim->robot_time(), settle, 1e-6);
  // The frame and its info share the stamp; the view changed.
  const auto after = client.image_log.back();
  EXPECT_EQ(after->header.stamp, info.header.stamp);
  EXPECT_GT(mean_abs_diff(*before, *after), 15.0);

  // PtzState: moving (at the old pose) then settled, with the command's id.
  ASSERT_GE(client.ptz_log.size(), 2u);
  const PtzState& moving = client.ptz_log[client.ptz_log.size() - 2];
  EXPECT_EQ(moving.command_id, 7u);
  EXPECT_FALSE(moving.settled);
  EXPECT_NEAR(moving.pan, 0.0, 1e-12);
  const PtzState& settled = client.ptz_log.back();
  EXPECT_EQ(settled.command_id, 7u);
  EXPECT_TRUE(settled.settled);
  EXPECT_NEAR(settled.pan, 60 * kDeg, 1e-12);
  EXPECT_EQ(settled.header.stamp, info.header.stamp);

  // The same state again, nothing moved: the same frame, byte for byte (noise follows motions).
  sim->capture();
  ASSERT_TRUE(ex.spin_until([&] { return client.image_log.size() == 3; }, 10s));
  EXPECT_EQ(client.image_log.back()->data, after->data);
  // The same pose commanded again: a motion, new noise, far less of a change than a new view.
  client.command(8, 60 * kDeg, -10 * kDeg, 3.0);
  ASSERT_TRUE(ex.spin_until([&] { return client.image_log.size() == 4; }, 10s));
  const double noise_only = mean_abs_diff(*after, *client.image_log.back());
  EXPECT_GT(noise_only, 0.0);  // noise is on
  EXPECT_LT(noise_only, 0.5 * mean_abs_diff(*before, *after));
}

// The same commands give the same frames and scans however many free-running frames and scans
// come between them (another camera_rate, a slower process): each frame's noise is drawn from
// the motions so far, not from a count of the frames the wall clock let in. Before, a recorder
// slowing the process changed every frame the search processed, and so its course (issue 26).
TEST(SimulatorComponentTest, SameCommandsGiveTheSameFramesWhateverTheFreeRunningFramesBetween) {
  struct Taken {
    std::vector<std::shared_ptr<const Image>> frames;  // the first after each command
    std::vector<std::vector<float>> scans;             // the first after each arrival
  };
  // `extra`: free-running frames and scans taken before each command, as a timer would.
  const auto run = [](int extra) {
    auto c = Context::create();
    auto sim = std::make_shared<Simulator>(
        sim_options(c, {{"pose_error_xy", "0.05"}, {"pose_error_theta_deg", "2"}}));
    Client client(c);
    Executor ex(c);
    ex.add_node(sim);
    ex.add_node(client.node);
    Taken t;
    const double pans[] = {10, -30, 45, 45, 0};
    for (uint32_t k = 1; k <= 5; ++k) {
      for (int i = 0; i < extra * static_cast<int>(k); ++i) {
        const std::size_t scans = client.scan_log.size();
        sim->capture();
        sim->scan();
        EXPECT_TRUE(ex.spin_until(
            [&] {
              return client.image_log.size() == sim->frames_published() &&
                     client.scan_log.size() > scans;
            },
            10s));
      }
      if (k == 3) {
        const std::size_t scans = client.scan_log.size();
        client.go(k, 8);
        EXPECT_TRUE(ex.spin_until(
            [&] {
              return client.last_base(k, BaseState::ARRIVED) && client.scan_log.size() > scans;
            },
            10s));
        if (client.scan_log.size() > scans) t.scans.push_back(client.scan_log[scans].ranges);
      }
      const std::size_t images = client.image_log.size();
      client.command(k, pans[k - 1] * kDeg, -5 * kDeg, k == 4 ? 2.0 : 1.0);
      EXPECT_TRUE(ex.spin_until([&] { return client.image_log.size() > images; }, 10s));
      if (client.image_log.size() > images) t.frames.push_back(client.image_log[images]);
    }
    // Standing where it arrived, after PTZ commands: the laser, on the base, gives the same scan.
    const std::size_t scans = client.scan_log.size();
    sim->scan();
    EXPECT_TRUE(ex.spin_until([&] { return client.scan_log.size() > scans; }, 10s));
    if (client.scan_log.size() > scans) t.scans.push_back(client.scan_log[scans].ranges);
    return t;
  };
  const Taken plain = run(0), busy = run(3);
  ASSERT_EQ(plain.frames.size(), 5u);
  ASSERT_EQ(busy.frames.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(plain.frames[k]->header.stamp, busy.frames[k]->header.stamp) << "command " << k + 1;
    EXPECT_TRUE(plain.frames[k]->data == busy.frames[k]->data) << "command " << k + 1;
  }
  ASSERT_EQ(plain.scans.size(), 2u);
  ASSERT_EQ(busy.scans.size(), 2u);
  EXPECT_EQ(plain.scans[0], busy.scans[0]);
  EXPECT_EQ(plain.scans[1], plain.scans[0]);
  EXPECT_EQ(busy.scans[1], busy.scans[0]);
}

TEST(SimulatorComponentTest, FramesReachSubscribersZeroCopy) {
  auto c = Context::create();
  auto sim = std::make_shared<Simulator>(sim_options(c));
  auto a = plain_node(c, "vision");
  auto b = plain_node(c, "dashboard");
  const Image* seen_a = nullptr;
  const Image* seen_b = nullptr;
  auto sa =
      a->create_subscription<Image>("/camera/image_raw", "sensor_data",
                                    [&](std::shared_ptr<const Image> m) { seen_a = m.get(); });
  auto sb =
      b->create_subscription<Image>("/camera/image_raw", "sensor_data",
                                    [&](std::shared_ptr<const Image> m) { seen_b = m.get(); });
  Executor ex(c);
  ex.add_node(sim);
  ex.add_node(a);
  ex.add_node(b);
  sim->capture();
  ASSERT_TRUE(ex.spin_until([&] { return seen_a && seen_b; }, 10s));
  EXPECT_EQ(seen_a, seen_b);
}

TEST(SimulatorComponentTest, BaseGoalArrivesAfterPathLengthOverSpeed) {
  auto c = Context::create();
  auto sim = std::make_shared<Simulator>(sim_options(c));
  Client client(c);
  Executor ex(c);
  ex.add_node(sim);
  ex.add_node(client.node);

  // Node 1 to node 8 of the office: the shortest way is 1-4-7-8.
  const World& w = sim->world();
  double length = 0;
  const std::vector<int> path{1, 4, 7, 8};
  for (std::size_t i = 1; i < path.size(); ++i) {
    length += (w.graph.find(path[i])->position - w.graph.find(path[i - 1])->position).norm();
  }
  client.go(5, 8);
  ASSERT_TRUE(ex.spin_until(
      [&] {
        return client.last_base(5, BaseState::ARRIVED) && !client.scan_log.empty() &&
               !client.info_log.empty();
      },
      10s));
  const BaseState* moving = client.last_base(5, BaseState::MOVING);
  ASSERT_TRUE(moving);
  EXPECT_EQ(moving->robot_time, 0.0);
  EXPECT_EQ(moving->node_id, 1);
  const BaseState& arrived = *client.last_base(5, BaseState::ARRIVED);
  EXPECT_NEAR(arrived.robot_time, length / 0.5, 1e-9);
  EXPECT_NEAR(to_seconds(arrived.header.stamp), length / 0.5, 1e-6);
  EXPECT_NEAR(arrived.distance_travelled, length, 1e-9);
  EXPECT_EQ(arrived.node_id, 8);
  EXPECT_NEAR(arrived.pose.x, 3.3, 1e-9);
  EXPECT_NEAR(arrived.pose.y, 4.6, 1e-9);
  EXPECT_EQ(arrived.header.frame_id, "map");
  // A scan and a frame were taken on arrival, where the robot stands.
  const auto& scan = client.scan_log.back();
  EXPECT_EQ(scan.header.stamp, arrived.header.stamp);
  EXPECT_EQ(scan.ranges.size(), 361u);
  EXPECT_NEAR(scan.angle_min, -std::numbers::pi / 2, 1e-6);
  EXPECT_NEAR(scan.angle_max, std::numbers::pi / 2, 1e-6);
  EXPECT_TRUE(lookout::idl::validate(scan).empty()) << lookout::idl::validate(scan);
  EXPECT_NEAR(client.info_log.back().base_pose.x, 3.3, 1e-9);

  // A second goal continues the clock.
  const double leg = (w.graph.find(7)->position - w.graph.find(8)->position).norm();
  client.go(6, 7);
  ASSERT_TRUE(ex.spin_until([&] { return client.last_base(6, BaseState::ARRIVED); }, 10s));
  EXPECT_NEAR(client.last_base(6, BaseState::ARRIVED)->robot_time, (length + leg) / 0.5, 1e-9);
}

TEST(SimulatorComponentTest, BadGoalsFailWithoutMovingAndTheNextGoalWorks) {
  auto c = Context::create();
  auto sim = std::make_shared<Simulator>(sim_options(c));
  Client client(c);
  Executor ex(c);
  ex.add_node(sim);
  ex.add_node(client.node);
  client.go(1, 99);                                               // unknown node
  client.go(2, -1, std::numeric_limits<double>::quiet_NaN(), 0);  // NaN pose
  client.go(3, -1, 2.0, 2.0);                                     // a pose off the graph
  ASSERT_TRUE(ex.spin_until([&] { return client.last_base(3, BaseState::FAILED); }, 10s));
  EXPECT_TRUE(client.last_base(1, BaseState::FAILED));
  EXPECT_TRUE(client.last_base(2, BaseState::FAILED));
  EXPECT_EQ(sim->robot_time(), 0.0);
  EXPECT_EQ(client.last_base(3, BaseState::FAILED)->node_id, 1);
  // The state says why.
  EXPECT_NE(client.last_base(1, BaseState::FAILED)->error.find("goal 1 rejected"),
            std::string::npos);
  EXPECT_NE(client.last_base(3, BaseState::FAILED)->error.find("goal 3 rejected"),
            std::string::npos);
  // A pose goal at a node is driven to, and the base turns to its heading.
  client.go(4, -1, 3.0, 1.2);
  ASSERT_TRUE(ex.spin_until([&] { return client.last_base(4, BaseState::ARRIVED); }, 10s));
  EXPECT_EQ(client.last_base(4, BaseState::ARRIVED)->node_id, 2);
  EXPECT_TRUE(client.last_base(4, BaseState::ARRIVED)->error.empty());
  // Turning in place on the spot is instant in this model.
  const double t = sim->robot_time();
  client.go(5, -1, 3.0, 1.2, 1.0);
  ASSERT_TRUE(ex.spin_until([&] { return client.last_base(5, BaseState::ARRIVED); }, 10s));
  EXPECT_NEAR(client.last_base(5, BaseState::ARRIVED)->pose.theta, 1.0, 1e-9);
  EXPECT_EQ(sim->robot_time(), t);
}

// The reported pose is off by the localization's error (default 0.05 m per axis and 2 degrees):
// held while the robot stands, drawn anew on each arrival, the same per noise_seed; the frames are
// rendered from the true pose, so they are those of a robot without the error.
TEST(SimulatorComponentTest, ReportedPoseCarriesTheLocalizationsErrorAndFramesTheTruePose) {
  struct Run {
    std::vector<BaseState> arrivals;       // one per goal
    std::vector<CameraFrameInfo> at_rest;  // a settled frame after each arrival
    std::vector<std::shared_ptr<const Image>> images;
  };
  const auto run = [](std::map<std::string, std::string> params) {
    auto c = Context::create();
    auto sim = std::make_shared<Simulator>(sim_options(c, std::move(params)));
    Client client(c);
    Executor ex(c);
    ex.add_node(sim);
    ex.add_node(client.node);
    Run r;
    for (uint32_t goal = 1; goal <= 30; ++goal) {
      client.go(goal, goal % 2 ? 8 : 7);
      EXPECT_TRUE(ex.spin_until([&] { return client.last_base(goal, BaseState::ARRIVED); }, 10s));
      if (!client.last_base(goal, BaseState::ARRIVED)) return r;
      r.arrivals.push_back(*client.last_base(goal, BaseState::ARRIVED));
      const std::size_t images = client.image_log.size();
      client.command(goal, 20 * kDeg, -5 * kDeg, 1.0);
      EXPECT_TRUE(ex.spin_until(
          [&] {
            return client.image_log.size() > images && !client.info_log.empty() &&
                   client.info_log.back().ptz.command_id == goal &&
                   client.info_log.back().ptz.settled;
          },
          10s));
      r.at_rest.push_back(client.info_log.back());
      r.images.push_back(client.image_log.back());
    }
    return r;
  };
  const Run exact = run({});
  const Run noisy = run({{"pose_error_xy", "0.05"}, {"pose_error_theta_deg", "2"}});
  const Run again = run({{"pose_error_xy", "0.05"}, {"pose_error_theta_deg", "2"}});
  const Run other_seed =
      run({{"pose_error_xy", "0.05"}, {"pose_error_theta_deg", "2"}, {"noise_seed", "7"}});
  ASSERT_EQ(exact.arrivals.size(), 30u);
  ASSERT_EQ(noisy.arrivals.size(), 30u);
  ASSERT_EQ(again.arrivals.size(), 30u);
  ASSERT_EQ(other_seed.arrivals.size(), 30u);
  double sum_xy = 0, sum_theta = 0, max_xy = 0;
  std::vector<double> dxs;
  for (std::size_t i = 0; i < 30; ++i) {
    const auto& t = exact.arrivals[i].pose;
    const auto& n = noisy.arrivals[i].pose;
    const double dx = n.x - t.x, dy = n.y - t.y;
    const double dtheta = std::remainder(n.theta - t.theta, 2 * std::numbers::pi);
    dxs.push_back(dx);
    sum_xy += dx * dx + dy * dy;
    sum_theta += dtheta * dtheta;
    max_xy = std::max({max_xy, std::abs(dx), std::abs(dy)});
    EXPECT_EQ(noisy.arrivals[i].node_id, exact.arrivals[i].node_id);
    // Held at rest: the frame taken after arriving carries the arrival's reported pose.
    EXPECT_EQ(noisy.at_rest[i].base_pose.x, n.x);
    EXPECT_EQ(noisy.at_rest[i].base_pose.y, n.y);
    EXPECT_EQ(noisy.at_rest[i].base_pose.theta, n.theta);
    // Rendered where the robot truly is.
    EXPECT_EQ(mean_abs_diff(*noisy.images[i], *exact.images[i]), 0.0) << "frame " << i;
    // Reproducible per seed, different with another.
    EXPECT_EQ(again.arrivals[i].pose.x, n.x);
    EXPECT_EQ(again.arrivals[i].pose.theta, n.theta);
    EXPECT_NE(other_seed.arrivals[i].pose.x, n.x);
  }
  // Drawn anew on each arrival.
  for (std::size_t i = 1; i < dxs.size(); ++i) EXPECT_NE(dxs[i], dxs[i - 1]);
  // Of the configured size: 60 draws per axis for position, 30 for heading.
  const double sigma_xy = std::sqrt(sum_xy / 60.0), sigma_theta = std::sqrt(sum_theta / 30.0);
  EXPECT_GT(sigma_xy, 0.035);
  EXPECT_LT(sigma_xy, 0.065);
  EXPECT_LT(max_xy, 0.25);
  EXPECT_GT(sigma_theta, 1.3 * kDeg);
  EXPECT_LT(sigma_theta, 2.7 * kDeg);
}

// A pose goal is where the robot believes it should be: turning in place at the pose it reports
// works however far that is from the node, and it then reports the heading it was asked for.
TEST(SimulatorComponentTest, PoseGoalsAreTakenInTheRobotsOwnEstimate) {
  auto c = Context::create();
  auto sim = std::make_shared<Simulator>(
      sim_options(c, {{"pose_error_xy", "0.3"}, {"pose_error_theta_deg", "5"}}));
  Client client(c);
  Executor ex(c);
  ex.add_node(sim);
  ex.add_node(client.node);
  client.go(1, 2);
  ASSERT_TRUE(ex.spin_until([&] { return client.last_base(1, BaseState::ARRIVED); }, 10s));
  const BaseState at_node = *client.last_base(1, BaseState::ARRIVED);
  const Eigen::Vector2d node = sim->world().graph.find(2)->position;
  // Farther from the node than pose_goal_tolerance (0.1 m): a goal in true coordinates would fail.
  ASSERT_GT((Eigen::Vector2d(at_node.pose.x, at_node.pose.y) - node).norm(), 0.1);
  client.go(2, -1, at_node.pose.x, at_node.pose.y, 1.0);
  ASSERT_TRUE(ex.spin_until(
      [&] {
        return client.last_base(2, BaseState::ARRIVED) || client.last_base(2, BaseState::FAILED);
      },
      10s));
  ASSERT_TRUE(client.last_base(2, BaseState::ARRIVED))
      << client.last_base(2, BaseState::FAILED)->error;
  const BaseState& turned = *client.last_base(2, BaseState::ARRIVED);
  EXPECT_EQ(turned.node_id, 2);
  EXPECT_NEAR(turned.pose.theta, 1.0, 1e-9);
  EXPECT_NEAR(turned.pose.x, at_node.pose.x, 1e-12);  // the error is held while it stands
}

TEST(SimulatorComponentTest, NanAndOutOfRangePtzCommandsAreRejectedWithoutACrash) {
  auto c = Context::create();
  auto sim = std::make_shared<Simulator>(sim_options(c));
  Client client(c);
  Executor ex(c);
  ex.add_node(sim);
  ex.add_node(client.node);
  client.command(1, 20 * kDeg, 0, 1.0);
  ASSERT_TRUE(ex.spin_until([&] { return client.info_log.size() == 1; }, 10s));
  const double t = sim->robot_time();

  client.command(2, std::numeric_limits<double>::quiet_NaN(), 0, 1.0);
  client.command(3, 120 * kDeg, 0, 1.0);
  client.command(4, 0, 0, 20.0);
  ASSERT_TRUE(ex.spin_until([&] { return client.error_log.size() == 3; }, 10s));
  EXPECT_NE(client.error_log[0].find("command 2"), std::string::npos) << client.error_log[0];
  EXPECT_NE(client.error_log[1].find("command 3"), std::string::npos);
  EXPECT_NE(client.error_log[1].find("pan"), std::string::npos);
  EXPECT_NE(client.error_log[2].find("zoom"), std::string::npos);
  // Nothing moved; the state says so, still naming the last applied command.
  EXPECT_EQ(sim->robot_time(), t);
  const PtzState& state = client.ptz_log.back();
  EXPECT_EQ(state.command_id, 1u);
  EXPECT_TRUE(state.settled);
  EXPECT_NEAR(state.pan, 20 * kDeg, 1e-12);
  EXPECT_EQ(client.info_log.size(), 1u);  // no frame for a rejected command
  // The state names the rejection too.
  EXPECT_TRUE(ex.spin_until(
      [&] { return client.ptz_log.back().error.find("command 4 rejected") != std::string::npos; },
      10s));

  client.command(5, -20 * kDeg, 0, 1.0);
  ASSERT_TRUE(ex.spin_until([&] { return client.info_log.size() == 2; }, 10s));
  EXPECT_EQ(client.info_log.back().ptz.command_id, 5u);
  EXPECT_NEAR(sim->robot_time(), t + 40.0 / 90.0, 1e-6);
}

TEST(SimulatorComponentTest, LatchedMapGraphAndGroundTruthReachALateSubscriber) {
  auto c = Context::create();
  auto sim = std::make_shared<Simulator>(sim_options(c));
  Executor ex(c);
  ex.add_node(sim);
  ex.spin_until([] { return false; }, 50ms);

  auto late = plain_node(c, "planner");
  std::shared_ptr<const nav_msgs::msg::OccupancyGrid> map;
  std::shared_ptr<const lookout_msgs::msg::NavGraph> graph;
  std::string truth;
  auto s1 = late->create_subscription<nav_msgs::msg::OccupancyGrid>(
      "/map", "latched", [&](std::shared_ptr<const nav_msgs::msg::OccupancyGrid> m) { map = m; });
  auto s2 = late->create_subscription<lookout_msgs::msg::NavGraph>(
      "/nav_graph", "latched",
      [&](std::shared_ptr<const lookout_msgs::msg::NavGraph> m) { graph = m; });
  auto s3 = late->create_subscription<std_msgs::msg::String>(
      "/sim/ground_truth", "latched", [&](const std_msgs::msg::String& m) { truth = m.data; });
  ex.add_node(late);
  ASSERT_TRUE(ex.spin_until([&] { return map && graph && !truth.empty(); }, 10s));
  EXPECT_EQ(map->header.frame_id, "map");
  EXPECT_FLOAT_EQ(map->info.resolution, 0.05f);
  EXPECT_TRUE(lookout::idl::validate(*map).empty());
  // 6 x 5.5 m room plus margins.
  EXPECT_GE(map->info.width, 120u);
  EXPECT_GE(map->info.height, 110u);
  EXPECT_EQ(graph->nodes.size(), 9u);
  EXPECT_EQ(graph->edges.size(), 11u);
  EXPECT_TRUE(lookout::idl::validate(*graph).empty());
  for (const auto& n : graph->nodes) EXPECT_EQ(n.room_id, 0);  // one room, no doors
  EXPECT_NE(truth.find("rice"), std::string::npos);
  EXPECT_NE(truth.find("trackball"), std::string::npos);
}

TEST(SimulatorComponentTest, FreeRunningStreamsPublishOnTheirTimers) {
  auto c = Context::create();
  auto sim = std::make_shared<Simulator>(
      sim_options(c, {{"camera_rate", "50"}, {"scan_rate", "50"}, {"state_rate", "50"}}));
  Client client(c);
  Executor ex(c);
  ex.add_node(sim);
  ex.add_node(client.node);
  ASSERT_TRUE(ex.spin_until(
      [&] {
        return client.image_log.size() >= 3 && client.scan_log.size() >= 3 &&
               client.ptz_log.size() >= 3 && client.base_log.size() >= 3;
      },
      20s));
  EXPECT_EQ(client.base_log.back().status, BaseState::IDLE);
  EXPECT_EQ(client.base_log.back().node_id, 1);
  EXPECT_EQ(client.ptz_log.back().command_id, 0u);
  // Nothing moved: modeled time stands still however long the wall clock runs.
  EXPECT_EQ(sim->robot_time(), 0.0);
}

TEST(SimulatorComponentTest, GroundTruthFileIsWrittenWhenAsked) {
  auto c = Context::create();
  const auto path = std::filesystem::temp_directory_path() / "sim_component_truth.yaml";
  std::filesystem::remove(path);
  auto sim = std::make_shared<Simulator>(
      sim_options(c, {{"ground_truth_file", path.string()}, {"publish_ground_truth", "false"}}));
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("mousepad"), std::string::npos);
}

TEST(SimulatorComponentTest, MalformedWorldFailsConstructionWithFileLineKey) {
  auto c = Context::create();
  const auto path = std::filesystem::temp_directory_path() / "sim_component_bad.yaml";
  {
    std::ofstream out(path);
    out << "walls:\n  - {from: [0, 0], to: [3, 0]}\nnodes:\n  - {id: 1, position: [1, 1]}\n"
           "start: {node: 2}\n";
  }
  try {
    Simulator sim(sim_options(c, {{"world", path.string()}}));
    FAIL() << "a start node that does not exist was accepted";
  } catch (const WorldError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string() + ":5:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("start.node"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Simulator(sim_options(c, {{"world", "/nonexistent/world.yaml"}})), WorldError);
}

TEST(SimulatorComponentTest, BadParametersAreErrorsNamingTheKey) {
  auto c = Context::create();
  auto message = [&](std::map<std::string, std::string> p) -> std::string {
    try {
      Simulator sim(sim_options(c, std::move(p)));
    } catch (const ParameterError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message({{"world", "''"}}).find("world"), std::string::npos);
  EXPECT_NE(message({{"camera_rate", "-1"}}).find("camera_rate"), std::string::npos);
  EXPECT_NE(message({{"map_resolution", "0"}}).find("map_resolution"), std::string::npos);
  EXPECT_NE(message({{"noise_seed", "'abc'"}}).find("noise_seed"), std::string::npos);
  EXPECT_NE(message({{"laser_frame", "''"}}).find("laser_frame"), std::string::npos);
}

// Several robots in one world start at nodes of their own; a node the graph lacks is named.
TEST(SimulatorComponentTest, StartNodeParameterPlacesTheRobot) {
  auto c = Context::create();
  Simulator at_world_start(sim_options(c));
  EXPECT_EQ(at_world_start.snapshot().node, 1);
  Simulator at_three(sim_options(c, {{"start_node", "3"}}));
  EXPECT_EQ(at_three.snapshot().node, 3);
  EXPECT_NEAR(at_three.snapshot().base.x, 5.0, 1e-9);
  EXPECT_NEAR(at_three.snapshot().base.y, 1.8, 1e-9);
  try {
    Simulator nowhere(sim_options(c, {{"start_node", "99"}}));
    ADD_FAILURE() << "start_node 99 is not in office_room's graph";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("'start_node': node 99 is not in the graph"),
              std::string::npos)
        << e.what();
  }
}

TEST(SimulatorComponentTest, RegisteredForLaunchFiles) {
  ASSERT_TRUE(ComponentRegistry::instance().contains("lookout::sim::Simulator"));
  auto c = Context::create();
  auto node = ComponentRegistry::instance().create("lookout::sim::Simulator", sim_options(c));
  ASSERT_TRUE(std::dynamic_pointer_cast<Simulator>(node));
  // An unknown parameter (a typo) is an error, as for every component.
  auto typo = sim_options(c);
  typo.parameters["camera_rat"] = ParameterOverride{YAML::Load("5"), typo.where};
  EXPECT_THROW(ComponentRegistry::instance().create("lookout::sim::Simulator", typo),
               ParameterError);
}

TEST(SimulatorComponentTest, WaitLetsModeledTimePassAndRejectsBadDurations) {
  auto c = Context::create();
  auto sim = std::make_shared<Simulator>(sim_options(c));
  Client client(c);
  auto wait = client.node->create_publisher<builtin_interfaces::msg::Duration>("/sim/wait");
  Executor ex(c);
  ex.add_node(sim);
  ex.add_node(client.node);
  builtin_interfaces::msg::Duration bad;
  bad.sec = -1;
  wait->publish(bad);
  bad.sec = 0;
  bad.nanosec = 2000000000u;
  wait->publish(bad);
  builtin_interfaces::msg::Duration d;
  d.sec = 2;
  d.nanosec = 500000000u;
  wait->publish(d);
  ASSERT_TRUE(ex.spin_until([&] { return !client.base_log.empty(); }, 10s));
  EXPECT_EQ(client.base_log.size(), 1u);  // only the valid wait published a state
  EXPECT_DOUBLE_EQ(client.base_log.back().robot_time, 2.5);
  EXPECT_DOUBLE_EQ(sim->robot_time(), 2.5);
  EXPECT_EQ(client.base_log.back().node_id, 1);
}

TEST(SimulatorComponentTest, FramesNeverShowAHalfAppliedCommandUnderAMultiThreadedExecutor) {
  auto c = Context::create();
  auto sim =
      std::make_shared<Simulator>(sim_options(c, {{"camera_rate", "200"}, {"state_rate", "100"}}));
  auto node = plain_node(c, "client");
  std::mutex mutex;
  std::vector<CameraFrameInfo> infos;
  std::map<uint32_t, double> settled_pan;  // command id -> pan reported settled
  auto s1 = node->create_subscription<CameraFrameInfo>("/camera/frame_info", "default",
                                                       [&](const CameraFrameInfo& m) {
                                                         std::lock_guard lock(mutex);
                                                         infos.push_back(m);
                                                       });
  auto s2 = node->create_subscription<PtzState>("/ptz/state", "default", [&](const PtzState& m) {
    std::lock_guard lock(mutex);
    if (m.settled) settled_pan[m.command_id] = m.pan;
  });
  auto pub = node->create_publisher<PtzCommand>("/ptz/command");
  Executor ex(c, 2);
  ex.add_node(sim);
  ex.add_node(node);
  std::map<uint32_t, double> commanded{{0, 0.0}};
  for (uint32_t id = 1; id <= 12; ++id) {
    PtzCommand cmd;
    cmd.command_id = id;
    cmd.pan = (id % 2 ? 1.0 : -1.0) * static_cast<double>(id) * 7 * kDeg;
    cmd.zoom = 1.0 + id % 4;
    commanded[id] = cmd.pan;
    pub->publish(cmd);
    ASSERT_TRUE(ex.spin_until(
        [&] {
          std::lock_guard lock(mutex);
          return settled_pan.count(id) > 0;
        },
        10s));
  }
  ex.spin_until([] { return false; }, 50ms);
  std::lock_guard lock(mutex);
  ASSERT_GE(infos.size(), 12u);
  uint64_t last_seq = 0;
  for (const auto& info : infos) {
    ASSERT_TRUE(commanded.count(info.ptz.command_id)) << info.ptz.command_id;
    EXPECT_TRUE(info.ptz.settled);
    EXPECT_DOUBLE_EQ(info.ptz.pan, commanded[info.ptz.command_id]);
    EXPECT_GT(info.frame_seq, last_seq);  // published in the order taken
    last_seq = info.frame_seq;
  }
  for (const auto& [id, pan] : settled_pan) EXPECT_DOUBLE_EQ(pan, commanded[id]);
}
