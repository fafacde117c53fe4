// The Simulator in another process (lookout_container --run), driven over loopback DDS: frames,
// PTZ and base state cross the wire intact, the latched map reaches a late remote subscriber,
// a NaN command from outside is dropped before the simulator sees it and an out-of-range one is
// reported; the simulator keeps running and shuts down cleanly on SIGTERM.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "components/runtime/executor.hpp"
#include "components/runtime/node.hpp"
#include "msg/lookout_msgs.hpp"
#include "msg/nav_msgs.hpp"
#include "msg/sensor_msgs.hpp"
#include "msg/std_msgs.hpp"

extern char** environ;

using namespace lookout::runtime;
using namespace std::chrono_literals;
using lookout_msgs::msg::BaseState;
using lookout_msgs::msg::CameraFrameInfo;
using lookout_msgs::msg::NavGoal;
using lookout_msgs::msg::PtzCommand;
using lookout_msgs::msg::PtzState;
using sensor_msgs::msg::Image;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

class SimulatorProcess {
 public:
  SimulatorProcess() {
    std::vector<std::string> args = {
        LOOKOUT_CONTAINER,
        "--run",
        "lookout::sim::Simulator",
        "--name",
        "sim",
        "-p",
        std::string("world:=") + LOOKOUT_SOURCE_DIR + "/launch_scripts/worlds/office_room.yaml",
        "-p",
        "camera_rate:=0",
        "-p",
        "scan_rate:=0",
        "-p",
        "state_rate:=0",
        "-p",
        "octomap_resolution:=0"};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, argv[0], nullptr, nullptr, argv.data(), environ) != 0) pid_ = -1;
  }
  ~SimulatorProcess() {
    if (pid_ > 0) stop();
  }
  bool running() const { return pid_ > 0 && waitpid(pid_, nullptr, WNOHANG) == 0; }
  // SIGTERM, then the exit status (-1 if it did not exit normally).
  int stop() {
    kill(pid_, SIGTERM);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

 private:
  pid_t pid_ = -1;
};

}  // namespace

TEST(SimulatorDdsTest, DrivenFromAnotherProcess) {
  SimulatorProcess sim;
  ASSERT_TRUE(sim.running());

  auto c = Context::create();
  NodeOptions o;
  o.context = c;
  o.name = "remote_client";
  auto node = std::make_shared<Node>(o);
  std::vector<std::shared_ptr<const Image>> images;
  std::vector<CameraFrameInfo> infos;
  std::vector<PtzState> ptz;
  std::vector<std::string> errors;
  std::vector<BaseState> base;
  auto s1 = node->create_subscription<Image>(
      "/camera/image_raw", "sensor_data",
      [&](std::shared_ptr<const Image> m) { images.push_back(std::move(m)); });
  auto s2 = node->create_subscription<CameraFrameInfo>(
      "/camera/frame_info", "default", [&](const CameraFrameInfo& m) { infos.push_back(m); });
  auto s3 = node->create_subscription<PtzState>("/ptz/state", "default",
                                                [&](const PtzState& m) { ptz.push_back(m); });
  auto s4 = node->create_subscription<std_msgs::msg::String>(
      "/ptz/error", "default", [&](const std_msgs::msg::String& m) { errors.push_back(m.data); });
  auto s5 = node->create_subscription<BaseState>("/base/state", "default",
                                                 [&](const BaseState& m) { base.push_back(m); });
  auto cmd = node->create_publisher<PtzCommand>("/ptz/command");
  auto goal = node->create_publisher<NavGoal>("/base/goal");
  Executor ex(c);
  ex.add_node(node);
  // Discovery: both directions of every topic used.
  ASSERT_TRUE(ex.spin_until(
      [&] {
        return s1->remote_publisher_count() > 0 && s2->remote_publisher_count() > 0 &&
               s3->remote_publisher_count() > 0 && s4->remote_publisher_count() > 0 &&
               s5->remote_publisher_count() > 0 && cmd->remote_subscription_count() > 0 &&
               goal->remote_subscription_count() > 0;
      },
      30s));

  auto command = [&](uint32_t id, double pan, double zoom) {
    PtzCommand m;
    m.command_id = id;
    m.pan = pan;
    m.zoom = zoom;
    cmd->publish(m);
  };
  // Our readers seeing the simulator's writers does not mean its writers have matched our
  // readers yet, and a sample written before that is lost. So first probe the head's topics
  // until each has delivered once, changing nothing the test measures: an out-of-range command
  // (an error) and the head's start pose (a frame, no motion). Each writer delivers in order, so
  // a probe's late samples come before those of the commands below.
  auto heard = [&] { return !images.empty() && !infos.empty() && !errors.empty() && !ptz.empty(); };
  for (uint32_t i = 0; i < 30 && !heard(); ++i) {
    command(100 + 2 * i, 2.0, 1.0);
    command(101 + 2 * i, 0.0, 1.0);
    ex.spin_until(heard, 1s);
  }
  ASSERT_TRUE(heard());

  command(1, std::numeric_limits<double>::quiet_NaN(), 1.0);  // dropped by validation
  command(2, 2.0, 1.0);                                       // 115 deg: out of range
  command(3, 30 * kDeg, 2.0);
  auto rejected_2 = [&] {
    return std::count_if(errors.begin(), errors.end(), [](const std::string& e) {
      return e.find("command 2 ") != std::string::npos;
    });
  };
  ASSERT_TRUE(ex.spin_until(
      [&] {
        return !infos.empty() && infos.back().ptz.command_id == 3 && !images.empty() &&
               images.back()->header.stamp == infos.back().header.stamp && rejected_2() > 0 &&
               !ptz.empty() && ptz.back().command_id == 3 && ptz.back().settled;
      },
      30s));
  EXPECT_TRUE(sim.running());
  EXPECT_EQ(rejected_2(), 1);
  for (const auto& s : ptz) EXPECT_NE(s.command_id, 1u);  // the NaN never reached the head
  const CameraFrameInfo& info = infos.back();
  EXPECT_EQ(info.ptz.command_id, 3u);
  EXPECT_TRUE(info.ptz.settled);
  EXPECT_NEAR(info.ptz.pan, 30 * kDeg, 1e-12);
  EXPECT_NEAR(info.ptz.zoom, 2.0, 1e-12);
  const Image& image = *images.back();
  EXPECT_EQ(image.header.stamp, info.header.stamp);
  EXPECT_EQ(image.encoding, "bgr8");
  EXPECT_EQ(image.data.size(), 320u * 240u * 3u);

  // Sent until it is heard of (see the probe above); once there, the same goal again drives
  // nowhere and adds no time.
  NavGoal g;
  g.goal_id = 9;
  g.node_id = 3;
  const auto arrived = [&] {
    return !base.empty() && base.back().goal_id == 9 && base.back().status == 2;
  };
  for (int i = 0; i < 30 && !arrived(); ++i) {
    goal->publish(g);
    ex.spin_until(arrived, 1s);
  }
  ASSERT_TRUE(arrived());
  // Node 1 (1.0, 1.8) to node 3 (5.0, 1.8) via 2 (3.0, 1.2), after 1/3 s of pan and zoom.
  const double length = 2 * std::hypot(2.0, 0.6);
  EXPECT_NEAR(base.back().robot_time, 30.0 / 90.0 + length / 0.5, 1e-6);
  EXPECT_EQ(base.back().node_id, 3);

  // A late remote subscriber gets the latched map from the simulator's DDS history.
  std::shared_ptr<const nav_msgs::msg::OccupancyGrid> map;
  auto s6 = node->create_subscription<nav_msgs::msg::OccupancyGrid>(
      "/map", "latched", [&](std::shared_ptr<const nav_msgs::msg::OccupancyGrid> m) { map = m; });
  ASSERT_TRUE(ex.spin_until([&] { return map != nullptr; }, 30s));
  EXPECT_EQ(map->data.size(), static_cast<std::size_t>(map->info.width) * map->info.height);

  EXPECT_EQ(sim.stop(), 0);
}
