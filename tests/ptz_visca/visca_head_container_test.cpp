// ViscaHead in lookout_container, from a launch file, against the emulator in this process on
// both transports: commands and states cross loopback DDS between processes (the test's own
// domain), and a command settles once the emulated head got there. The example launch file
// passes --check.
#include <gtest/gtest.h>

#include <numbers>

#include "components/runtime/executor.hpp"
#include "components/runtime/node.hpp"
#include "msg/lookout_msgs.hpp"
#include "msg/std_msgs.hpp"
#include "tests/integration/child_process.hpp"
#include "tests/ptz_visca/visca_emulator.hpp"

using namespace lookout::runtime;
using namespace lookout::testing;
using namespace std::chrono_literals;
using lookout::visca::testing::ViscaEmulator;
using lookout_msgs::msg::PtzCommand;
using lookout_msgs::msg::PtzState;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

class ContainerTest : public ::testing::TestWithParam<bool> {};

}  // namespace

TEST_P(ContainerTest, CommandOverDdsSettlesWhereTheHeadWent) {
  ViscaEmulator camera;
  std::string transport;
  if (GetParam()) {
    transport = "{transport: serial, reply_timeout: 2.0, device: " + camera.open_serial() + "}";
  } else {
    transport = "{transport: udp, reply_timeout: 2.0, address: 127.0.0.1, port: " +
                std::to_string(camera.open_udp()) + "}";
  }
  const TempDir dir("lookout-visca");
  write_file(dir / "head.launch.yaml", R"(components:
  - name: head
    class: lookout::visca::ViscaHead
    parameters: )" + transport + R"(
)");
  ChildProcess container({LOOKOUT_CONTAINER, (dir / "head.launch.yaml").string()});

  auto c = Context::create();
  NodeOptions o;
  o.context = c;
  o.name = "client";
  auto node = std::make_shared<Node>(o);
  std::vector<PtzState> states;
  std::vector<std::string> errors;
  auto state_sub = node->create_subscription<PtzState>(
      "/ptz/state", "default", [&](const PtzState& m) { states.push_back(m); });
  auto error_sub = node->create_subscription<std_msgs::msg::String>(
      "/ptz/error", "default", [&](const std_msgs::msg::String& m) { errors.push_back(m.data); });
  auto pub = node->create_publisher<PtzCommand>("/ptz/command");
  Executor ex(c);
  ex.add_node(node);
  ASSERT_TRUE(ex.spin_until([&] { return !states.empty(); }, 60s)) << container.err();

  PtzCommand cmd;
  cmd.command_id = 11;
  cmd.pan = -20 * kDeg;
  cmd.tilt = 10 * kDeg;
  cmd.zoom = 3.0;
  // The command is not latched: sent again until the head says it took it (discovery may lag).
  std::optional<PtzState> settled;
  bool arrived = false;
  auto next_send = Clock::now();
  ASSERT_TRUE(ex.spin_until(
      [&] {
        bool taken = false;
        for (const auto& s : states) {
          taken = taken || s.command_id == 11;
          if (s.command_id == 11 && s.settled && !settled) {
            settled = s;
            arrived = !camera.moving();
          }
        }
        if (!taken && Clock::now() >= next_send) {
          pub->publish(cmd);
          next_send = Clock::now() + 1s;
        }
        return settled.has_value();
      },
      60s))
      << container.err();
  EXPECT_TRUE(arrived);
  EXPECT_NEAR(settled->pan, -20 * kDeg, 2 * 0.075 * kDeg);
  EXPECT_NEAR(settled->tilt, 10 * kDeg, 2 * 0.075 * kDeg);
  EXPECT_NEAR(settled->zoom, 3.0, 0.02);
  EXPECT_EQ(camera.target().pan, 267);
  EXPECT_TRUE(errors.empty()) << errors.front();
  EXPECT_EQ(container.stop(), 0) << container.err();
}

INSTANTIATE_TEST_SUITE_P(Transports, ContainerTest, ::testing::Values(true, false),
                         [](const ::testing::TestParamInfo<bool>& p) {
                           return p.param ? "Serial" : "Udp";
                         });

TEST(ViscaHeadLaunchTest, ExampleLaunchFilePassesCheck) {
  ChildProcess check(
      {LOOKOUT_CONTAINER, LOOKOUT_SOURCE_DIR "/launch_scripts/visca_head.launch.yaml", "--check"});
  EXPECT_EQ(check.wait(60s), 0) << check.err();
  EXPECT_NE(check.out().find("launch file is valid: 1 component"), std::string::npos)
      << check.out() << check.err();
}
