// The serial (pty) and VISCA over IP (UDP loopback) transports against the emulator, without
// DDS: the reset is answered, a command is ACKed and completed once the emulator got there, the
// inquiries answer the moving position, bad packets get the camera's error, and a silent camera
// gives nothing (no exception, no hang).
#include "drivers/ptz_visca/components/transport.hpp"

#include <gtest/gtest.h>

#include <memory>

#include "tests/ptz_visca/visca_emulator.hpp"

using namespace lookout::visca;
using namespace std::chrono_literals;
using lookout::visca::testing::EmulatorOptions;
using lookout::visca::testing::ViscaEmulator;

namespace {

struct Rig {
  std::unique_ptr<ViscaEmulator> camera;
  std::unique_ptr<Transport> transport;
};

Rig make(bool serial, EmulatorOptions options = {}) {
  Rig s;
  s.camera = std::make_unique<ViscaEmulator>(options);
  if (serial) {
    s.transport = std::make_unique<SerialTransport>(s.camera->open_serial(), 9600);
  } else {
    s.transport = std::make_unique<UdpTransport>("127.0.0.1", s.camera->open_udp());
  }
  s.transport->open();
  return s;
}

// The replies that arrive within `timeout` until `done` holds for one; nullopt otherwise.
std::optional<Incoming> wait_for(Transport& t, const std::function<bool(const Incoming&)>& done,
                                 std::chrono::milliseconds timeout = 10s,
                                 std::vector<Incoming>* others = nullptr) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    for (Incoming& in : t.receive(50ms)) {
      if (done(in)) return in;
      if (others) others->push_back(in);
    }
  }
  return std::nullopt;
}

std::optional<Reply> reply_of(const Incoming& in) {
  if (in.kind != Incoming::Kind::message) return std::nullopt;
  return parse_reply(in.message);
}

bool is(const Incoming& in, ReplyKind kind, bool with_data = false) {
  const auto r = reply_of(in);
  return r && r->kind == kind && (r->data.empty() != with_data);
}

class TransportTest : public ::testing::TestWithParam<bool> {};

}  // namespace

TEST_P(TransportTest, ResetIsAnswered) {
  Rig s = make(GetParam());
  s.transport->send_reset();
  EXPECT_TRUE(wait_for(*s.transport, [](const Incoming& in) {
    return in.kind == Incoming::Kind::reset_done ||
           (in.kind == Incoming::Kind::message && is(in, ReplyKind::completion));
  }));
  EXPECT_EQ(s.camera->resets(), 1);
}

TEST_P(TransportTest, CommandIsAckedThenCompletedWhereItWasSent) {
  Rig s = make(GetParam());
  // 30 degrees right at 60 degrees a second: half a second of motion.
  s.transport->send(pan_tilt_absolute(1, kMaxPanSpeed, kMaxTiltSpeed, 400, 100), false);
  const auto ack =
      wait_for(*s.transport, [](const Incoming& in) { return is(in, ReplyKind::ack); });
  ASSERT_TRUE(ack);
  EXPECT_EQ(reply_of(*ack)->socket, 1);
  EXPECT_TRUE(s.camera->moving());

  // While it moves the inquiry answers where it is, between start and target.
  s.transport->send(pan_tilt_position_inquiry(1), true);
  std::vector<Incoming> others;
  const auto answer = wait_for(
      *s.transport, [](const Incoming& in) { return is(in, ReplyKind::completion, true); }, 10s,
      &others);
  ASSERT_TRUE(answer);
  const auto moving = pan_tilt_position_of(*reply_of(*answer));
  ASSERT_TRUE(moving);
  EXPECT_GE(moving->pan, 0);
  EXPECT_LE(moving->pan, 400);

  bool completed = false;
  for (const Incoming& in : others) completed = completed || is(in, ReplyKind::completion);
  if (!completed) {
    completed = wait_for(*s.transport, [](const Incoming& in) {
                  return is(in, ReplyKind::completion);
                }).has_value();
  }
  EXPECT_TRUE(completed);
  EXPECT_FALSE(s.camera->moving());
  EXPECT_EQ(s.camera->position(), (ViscaEmulator::Pose{400, 100, 0}));

  s.transport->send(pan_tilt_position_inquiry(1), true);
  const auto there = wait_for(
      *s.transport, [](const Incoming& in) { return is(in, ReplyKind::completion, true); });
  ASSERT_TRUE(there);
  const auto p = pan_tilt_position_of(*reply_of(*there));
  ASSERT_TRUE(p);
  EXPECT_EQ(p->pan, 400);
  EXPECT_EQ(p->tilt, 100);
}

TEST_P(TransportTest, ZoomAnswersItsPosition) {
  Rig s = make(GetParam());
  s.transport->send(zoom_direct(1, 0x2000), false);
  ASSERT_TRUE(wait_for(*s.transport, [](const Incoming& in) { return is(in, ReplyKind::ack); }));
  ASSERT_TRUE(
      wait_for(*s.transport, [](const Incoming& in) { return is(in, ReplyKind::completion); }));
  s.transport->send(zoom_position_inquiry(1), true);
  const auto z = wait_for(*s.transport,
                          [](const Incoming& in) { return is(in, ReplyKind::completion, true); });
  ASSERT_TRUE(z);
  EXPECT_EQ(zoom_position_of(*reply_of(*z)), 0x2000);
}

TEST_P(TransportTest, BadPacketsGetTheCamerasErrors) {
  EmulatorOptions narrow;
  narrow.pan_max = 1000;  // 75 degrees
  Rig s = make(GetParam(), narrow);
  s.transport->send({0x81, 0x01, 0x7E, 0x55, 0xFF}, false);  // no such command
  const auto syntax =
      wait_for(*s.transport, [](const Incoming& in) { return is(in, ReplyKind::error, true); });
  ASSERT_TRUE(syntax);
  EXPECT_EQ(reply_of(*syntax)->error, static_cast<std::uint8_t>(ErrorCode::syntax));

  s.transport->send(pan_tilt_absolute(1, 1, 1, 2000, 0), false);  // beyond this camera's travel
  const auto refused =
      wait_for(*s.transport, [](const Incoming& in) { return is(in, ReplyKind::error, true); });
  ASSERT_TRUE(refused);
  EXPECT_EQ(reply_of(*refused)->error, static_cast<std::uint8_t>(ErrorCode::not_executable));
  EXPECT_FALSE(s.camera->moving());
  EXPECT_EQ(s.camera->errors(), 2);
}

TEST_P(TransportTest, GarbageFromTheCameraIsReportedNotThrown) {
  Rig s = make(GetParam());
  // The emulator knows the controller's address over IP only once it has heard from it.
  s.transport->send(zoom_position_inquiry(1), true);
  ASSERT_TRUE(wait_for(*s.transport,
                       [](const Incoming& in) { return is(in, ReplyKind::completion, true); }));
  s.camera->send_raw({0x12, 0x34, 0x56});
  const auto bad =
      wait_for(*s.transport, [](const Incoming& in) { return in.kind == Incoming::Kind::bad; });
  ASSERT_TRUE(bad);
  EXPECT_FALSE(bad->problem.empty());
  // And the next reply still comes through.
  s.transport->send(zoom_position_inquiry(1), true);
  EXPECT_TRUE(wait_for(*s.transport,
                       [](const Incoming& in) { return is(in, ReplyKind::completion, true); }));
}

TEST_P(TransportTest, SilentCameraGivesNothing) {
  Rig s = make(GetParam());
  s.camera->set_answering(false);
  s.transport->send(pan_tilt_position_inquiry(1), true);
  EXPECT_FALSE(wait_for(
      *s.transport, [](const Incoming&) { return true; }, 300ms));
  s.camera->set_answering(true);
  s.transport->send(pan_tilt_position_inquiry(1), true);
  EXPECT_TRUE(wait_for(*s.transport,
                       [](const Incoming& in) { return is(in, ReplyKind::completion, true); }));
}

INSTANTIATE_TEST_SUITE_P(Transports, TransportTest, ::testing::Values(true, false),
                         [](const ::testing::TestParamInfo<bool>& p) {
                           return p.param ? "Serial" : "Udp";
                         });

TEST(SerialTransportTest, MissingDeviceIsAClearError) {
  SerialTransport t("/nonexistent/ttyVISCA", 9600);
  try {
    t.open();
    FAIL() << "opened a missing device";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/ttyVISCA"), std::string::npos) << e.what();
  }
  EXPECT_THROW(SerialTransport("/dev/null", 1234), std::invalid_argument);
}

TEST(SerialTransportTest, NotATtyIsAClearError) {
  SerialTransport t("/dev/null", 9600);
  try {
    t.open();
    FAIL() << "opened /dev/null as a serial port";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("not a serial port"), std::string::npos) << e.what();
  }
}

TEST(UdpTransportTest, NobodyListeningIsNoReplyNotAFailure) {
  // A port the emulator bound and released: nothing listens there any more.
  std::uint16_t port = 0;
  {
    ViscaEmulator gone;
    port = gone.open_udp();
  }
  UdpTransport t("127.0.0.1", port);
  t.open();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NO_THROW(t.send(pan_tilt_position_inquiry(1), true));
    EXPECT_NO_THROW(EXPECT_TRUE(t.receive(100ms).empty()));
  }
}
