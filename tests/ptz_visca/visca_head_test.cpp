// The ViscaHead component against the VISCA camera emulator, on a pseudo-terminal and on VISCA
// over IP: it speaks the simulator's head interface (ptz/command in; ptz/state, ptz/error out).
// A command settles only once the emulated head got there; a command out of the limits is
// refused; the camera's error replies and garbage from it are reported, not crashed on; a camera
// that stops answering gives a clear error and no settled state, and the driver picks up again
// when it answers.
#include "drivers/ptz_visca/components/visca_head.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "common/camera.hpp"
#include "components/runtime/executor.hpp"
#include "components/runtime/registry.hpp"
#include "tests/ptz_visca/visca_emulator.hpp"

using namespace lookout::runtime;
using namespace std::chrono_literals;
using lookout::visca::testing::EmulatorOptions;
using lookout::visca::testing::ViscaEmulator;
using lookout_msgs::msg::PtzCommand;
using lookout_msgs::msg::PtzState;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// The emulator, the driver on it, and a client as vision is one.
class Rig {
 public:
  Rig(bool serial, EmulatorOptions camera_options = {},
      std::map<std::string, std::string> params = {})
      : camera(camera_options), context(Context::create()) {
    if (serial) {
      params.insert({"transport", "serial"});
      params.insert({"device", camera.open_serial()});
    } else {
      params.insert({"transport", "udp"});
      params.insert({"address", "127.0.0.1"});
      params.insert({"port", std::to_string(camera.open_udp())});
    }
    // Generous: a loaded machine may be slow to answer, and nothing here waits on the clock.
    params.insert({"reply_timeout", "2.0"});
    params.insert({"poll_period", "0.05"});
    params.insert({"state_rate", "20"});
    NodeOptions o;
    o.context = context;
    o.name = "head";
    o.class_name = "lookout::visca::ViscaHead";
    o.where = {"test.launch.yaml", 7};
    for (const auto& [k, v] : params) o.parameters[k] = ParameterOverride{YAML::Load(v), o.where};
    head = ComponentRegistry::instance().create(o.class_name, o);

    NodeOptions c;
    c.context = context;
    c.name = "client";
    client = std::make_shared<Node>(c);
    states = client->create_subscription<PtzState>(
        "/ptz/state", "default", [this](const PtzState& m) { state_log.push_back(m); });
    errors = client->create_subscription<std_msgs::msg::String>(
        "/ptz/error", "default",
        [this](const std_msgs::msg::String& m) { error_log.push_back(m.data); });
    commands = client->create_publisher<PtzCommand>("/ptz/command");
    executor = std::make_unique<Executor>(context);
    executor->add_node(head);
    executor->add_node(client);
  }
  ~Rig() {
    executor.reset();
    head.reset();
  }

  void command(uint32_t id, double pan_deg, double tilt_deg, double zoom) {
    PtzCommand c;
    c.command_id = id;
    c.pan = pan_deg * kDeg;
    c.tilt = tilt_deg * kDeg;
    c.zoom = zoom;
    commands->publish(c);
  }
  bool spin_until(const std::function<bool()>& done, Clock::duration timeout = 30s) {
    return executor->spin_until(done, timeout);
  }
  const PtzState* settled(uint32_t id) const {
    for (const auto& s : state_log) {
      if (s.command_id == id && s.settled) return &s;
    }
    return nullptr;
  }
  bool error_with(const std::string& part) const {
    for (const auto& e : error_log) {
      if (contains(e, part)) return true;
    }
    return false;
  }

  ViscaEmulator camera;
  std::shared_ptr<Context> context;
  std::shared_ptr<Node> head;
  std::shared_ptr<Node> client;
  std::shared_ptr<Subscription<PtzState>> states;
  std::shared_ptr<Subscription<std_msgs::msg::String>> errors;
  std::shared_ptr<Publisher<PtzCommand>> commands;
  std::unique_ptr<Executor> executor;
  std::vector<PtzState> state_log;
  std::vector<std::string> error_log;
};

class ViscaHeadTest : public ::testing::TestWithParam<bool> {};

}  // namespace

TEST_P(ViscaHeadTest, StartsWithAResetAndPublishesWhereTheHeadIs) {
  Rig rig(GetParam());
  ASSERT_TRUE(rig.spin_until([&] { return !rig.state_log.empty(); }));
  EXPECT_GE(rig.camera.resets(), 1);
  const PtzState& s = rig.state_log.back();
  EXPECT_EQ(s.command_id, 0u);
  EXPECT_DOUBLE_EQ(s.pan, 0.0);
  EXPECT_DOUBLE_EQ(s.zoom, 1.0);
  EXPECT_EQ(s.header.frame_id, "base_link");
  // The EVI-D70's limits and fields of view by default.
  EXPECT_NEAR(s.pan_max, 170 * kDeg, 1e-12);
  EXPECT_NEAR(s.tilt_min, -30 * kDeg, 1e-12);
  EXPECT_DOUBLE_EQ(s.zoom_max, 18.0);
  EXPECT_NEAR(s.horizontal_fov, 48.8 * kDeg, 1e-12);
  EXPECT_NEAR(s.vertical_fov, 37.6 * kDeg, 1e-12);
  // At rest with no command: settled (two polls alike).
  EXPECT_TRUE(rig.spin_until([&] { return rig.settled(0) != nullptr; }));
}

TEST_P(ViscaHeadTest, CommandSettlesAtThePoseOnlyOnceTheHeadGotThere) {
  Rig rig(GetParam());
  ASSERT_TRUE(rig.spin_until([&] { return !rig.state_log.empty(); }));
  // 30 degrees left and 15 up at 60 degrees a second, zoom to 4x: about 0.5 s of motion.
  rig.command(1, 30.0, 15.0, 4.0);
  bool moving_seen = false;
  bool arrived_when_settled = false;
  ASSERT_TRUE(rig.spin_until([&] {
    for (const auto& s : rig.state_log)
      moving_seen = moving_seen || (s.command_id == 1 && !s.settled);
    if (!rig.settled(1)) return false;
    // The first settled state: the emulated head must be there already.
    arrived_when_settled = !rig.camera.moving();
    return true;
  })) << "errors: "
      << (rig.error_log.empty() ? "" : rig.error_log.back());
  EXPECT_TRUE(moving_seen);
  EXPECT_TRUE(arrived_when_settled);
  // VISCA pans right for positive units: 30 degrees left is -400 units.
  EXPECT_EQ(rig.camera.target(), (ViscaEmulator::Pose{-400, 200, 0x4000 * 3 / 17}));
  const PtzState& s = *rig.settled(1);
  EXPECT_NEAR(s.pan, 30.0 * kDeg, 2 * 0.075 * kDeg);
  EXPECT_NEAR(s.tilt, 15.0 * kDeg, 2 * 0.075 * kDeg);
  EXPECT_NEAR(s.zoom, 4.0, 0.02);
  EXPECT_NEAR(s.horizontal_fov, lookout::pinhole::fov_at_zoom(48.8 * kDeg, s.zoom), 1e-12);
  EXPECT_TRUE(s.error.empty()) << s.error;
  EXPECT_TRUE(rig.error_log.empty()) << rig.error_log.front();
  EXPECT_EQ(rig.camera.commands(), 2);  // Pan-tiltDrive and CAM_Zoom, once each

  // A second command, back: settled again, at the new pose.
  rig.command(2, -10.0, 0.0, 1.0);
  ASSERT_TRUE(rig.spin_until([&] { return rig.settled(2) != nullptr; }));
  EXPECT_FALSE(rig.camera.moving());
  EXPECT_NEAR(rig.settled(2)->pan, -10.0 * kDeg, 2 * 0.075 * kDeg);
  EXPECT_NEAR(rig.settled(2)->zoom, 1.0, 1e-9);
}

TEST_P(ViscaHeadTest, CommandOutOfTheLimitsIsRefused) {
  Rig rig(GetParam(), {}, {{"pan_max_deg", "100"}, {"pan_min_deg", "-100"}});
  ASSERT_TRUE(rig.spin_until([&] { return !rig.state_log.empty(); }));
  rig.command(5, 120.0, 0.0, 1.0);
  rig.command(6, 0.0, 0.0, 30.0);
  rig.command(7, 0.0, std::nan(""), 1.0);
  ASSERT_TRUE(rig.spin_until([&] { return rig.error_log.size() >= 3; }));
  EXPECT_TRUE(contains(rig.error_log[0], "PTZ command 5 rejected: pan 120 deg is out of range"))
      << rig.error_log[0];
  EXPECT_TRUE(contains(rig.error_log[1], "zoom 30x is out of range [1, 18]x")) << rig.error_log[1];
  EXPECT_TRUE(contains(rig.error_log[2], "tilt")) << rig.error_log[2];
  EXPECT_TRUE(contains(rig.state_log.back().error, "PTZ command 7 rejected"));
  EXPECT_EQ(rig.state_log.back().command_id, 0u);  // none was taken
  EXPECT_EQ(rig.camera.commands(), 0);
  EXPECT_NEAR(rig.state_log.back().pan_max, 100 * kDeg, 1e-12);
}

TEST_P(ViscaHeadTest, CamerasErrorReplyIsPublishedWithItsKind) {
  EmulatorOptions narrow;
  narrow.pan_max = 1000;  // 75 degrees right; the driver allows 170
  Rig rig(GetParam(), narrow);
  ASSERT_TRUE(rig.spin_until([&] { return !rig.state_log.empty(); }));
  rig.command(3, -80.0, 0.0, 1.0);  // 80 degrees right
  ASSERT_TRUE(rig.spin_until([&] { return rig.error_with("command not executable"); }));
  EXPECT_TRUE(rig.error_with("PTZ command 3: the camera answered Pan-tiltDrive AbsolutePosition"));
  // It never settles; the state says why.
  rig.spin_until([] { return false; }, 500ms);
  EXPECT_EQ(rig.settled(3), nullptr);
  EXPECT_TRUE(contains(rig.state_log.back().error, "command not executable"));
  // The next command works.
  rig.command(4, 10.0, 0.0, 1.0);
  EXPECT_TRUE(rig.spin_until([&] { return rig.settled(4) != nullptr; }));
}

TEST_P(ViscaHeadTest, GarbageFromTheCameraDoesNotStopIt) {
  Rig rig(GetParam());
  ASSERT_TRUE(rig.spin_until([&] { return !rig.state_log.empty(); }));
  const std::vector<lookout::visca::Bytes> garbage = {
      {0x12, 0x34, 0xFF},                    // no header
      {0x90, 0x50, 0x01},                    // cut off: no FF
      {0xA0, 0x41, 0xFF},                    // from camera 2
      {0x90, 0x50, 0x0F, 0x0F, 0xFF},        // an answer that matches no inquiry
      {0x90, 0x60, 0xFF},                    // an error without its code
      lookout::visca::Bytes(20, 0x01),       // far too long
      {0x90, 0x41, 0xFF, 0x90, 0x51, 0xFF},  // an ACK and a completion nobody waits for
  };
  for (const auto& g : garbage) rig.camera.send_raw(g);
  rig.command(1, 20.0, -10.0, 2.0);
  ASSERT_TRUE(rig.spin_until([&] { return rig.settled(1) != nullptr; }));
  EXPECT_FALSE(rig.camera.moving());
  EXPECT_NEAR(rig.settled(1)->pan, 20.0 * kDeg, 2 * 0.075 * kDeg);
}

TEST_P(ViscaHeadTest, SilentCameraIsAClearErrorAndNeverSettled) {
  Rig rig(GetParam());
  rig.command(1, 5.0, 0.0, 1.0);
  ASSERT_TRUE(rig.spin_until([&] { return rig.settled(1) != nullptr; }));
  rig.camera.set_answering(false);
  rig.command(2, 25.0, 5.0, 2.0);
  ASSERT_TRUE(rig.spin_until([&] { return rig.error_with("the camera is not answering"); }));
  // Said once, not at every retry.
  rig.spin_until([] { return false; }, 1500ms);
  int said = 0;
  for (const auto& e : rig.error_log) said += contains(e, "not answering") ? 1 : 0;
  EXPECT_EQ(said, 1);
  EXPECT_TRUE(rig.error_with(GetParam() ? "serial " : "udp 127.0.0.1:")) << rig.error_log.back();
  EXPECT_EQ(rig.settled(2), nullptr);
  ASSERT_FALSE(rig.state_log.empty());
  EXPECT_FALSE(rig.state_log.back().settled);
  EXPECT_TRUE(contains(rig.state_log.back().error, "not answering"));
  EXPECT_EQ(rig.state_log.back().command_id, 2u);

  // It keeps trying: once the camera answers, the command goes through and settles.
  rig.camera.set_answering(true);
  ASSERT_TRUE(rig.spin_until([&] { return rig.settled(2) != nullptr; }));
  EXPECT_FALSE(rig.camera.moving());
  EXPECT_NEAR(rig.settled(2)->pan, 25.0 * kDeg, 2 * 0.075 * kDeg);
  EXPECT_TRUE(rig.settled(2)->error.empty()) << rig.settled(2)->error;
}

INSTANTIATE_TEST_SUITE_P(Transports, ViscaHeadTest, ::testing::Values(true, false),
                         [](const ::testing::TestParamInfo<bool>& p) {
                           return p.param ? "Serial" : "Udp";
                         });

TEST(ViscaHeadParameters, BadOnesFailEarlyNamingThem) {
  auto make = [](std::map<std::string, std::string> params) {
    NodeOptions o;
    o.context = Context::create();
    o.name = "head";
    o.class_name = "lookout::visca::ViscaHead";
    o.where = {"test.launch.yaml", 9};
    params.insert({"transport", "udp"});
    params.insert({"address", "127.0.0.1"});
    for (const auto& [k, v] : params) o.parameters[k] = ParameterOverride{YAML::Load(v), o.where};
    return ComponentRegistry::instance().create(o.class_name, o);
  };
  auto message = [&](std::map<std::string, std::string> params) -> std::string {
    try {
      make(std::move(params));
    } catch (const ParameterError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_TRUE(contains(message({{"transport", "usb"}}), "transport"));
  EXPECT_TRUE(
      contains(message({{"zoom_positions", "[0, 8192, 16384]"}, {"zoom_magnifications", "[1, 6]"}}),
               "zoom_magnifications"));
  EXPECT_TRUE(
      contains(message({{"zoom_positions", "[0, 16384]"}, {"zoom_magnifications", "[2, 6]"}}),
               "zoom_positions"));
  EXPECT_TRUE(contains(message({{"pan_min_deg", "10"}, {"pan_max_deg", "5"}}), "pan_min_deg"));
  EXPECT_TRUE(contains(message({{"camera_address", "9"}}), "camera_address"));
  EXPECT_TRUE(contains(message({{"baud", "1234"}, {"transport", "serial"}}), "baud"))
      << message({{"baud", "1234"}, {"transport", "serial"}});
  EXPECT_TRUE(contains(message({{"reply_timeout", "0"}}), "reply_timeout"));
  EXPECT_EQ(message({}), "no error");  // no camera there: the driver starts and keeps trying
}

TEST(ViscaHeadDevice, MissingSerialDeviceIsSaidOnceAndNoStateIsMadeUp) {
  NodeOptions o;
  o.context = Context::create();
  o.name = "head";
  o.class_name = "lookout::visca::ViscaHead";
  o.where = {"test.launch.yaml", 11};
  for (const auto& [k, v] : std::map<std::string, std::string>{
           {"transport", "serial"}, {"device", "/nonexistent/ttyVISCA"}, {"state_rate", "20"}}) {
    o.parameters[k] = ParameterOverride{YAML::Load(v), o.where};
  }
  auto head = ComponentRegistry::instance().create(o.class_name, o);
  NodeOptions c;
  c.context = o.context;
  c.name = "client";
  auto client = std::make_shared<Node>(c);
  std::vector<std::string> errors;
  int states = 0;
  auto error_sub = client->create_subscription<std_msgs::msg::String>(
      "/ptz/error", "default", [&](const std_msgs::msg::String& m) { errors.push_back(m.data); });
  auto state_sub = client->create_subscription<PtzState>("/ptz/state", "default",
                                                         [&](const PtzState&) { ++states; });
  Executor ex(o.context);
  ex.add_node(head);
  ex.add_node(client);
  ASSERT_TRUE(ex.spin_until([&] { return !errors.empty(); }, 30s));
  EXPECT_TRUE(contains(errors[0], "/nonexistent/ttyVISCA")) << errors[0];
  EXPECT_TRUE(contains(errors[0], "cannot open")) << errors[0];
  ex.spin_until([] { return false; }, 2500ms);  // two more retries
  EXPECT_EQ(errors.size(), 1u);
  EXPECT_EQ(states, 0);
}
