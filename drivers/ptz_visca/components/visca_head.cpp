#include "drivers/ptz_visca/components/visca_head.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "common/camera.hpp"
#include "components/runtime/registry.hpp"
#include "components/runtime/time.hpp"

namespace lookout::visca {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kDeg = std::numbers::pi / 180.0;

std::string hex(const Bytes& bytes) {
  std::string s;
  for (std::uint8_t b : bytes) {
    char c[4];
    std::snprintf(c, sizeof c, "%02X ", b);
    s += c;
  }
  if (!s.empty()) s.pop_back();
  return s;
}

std::string error_kind(std::uint8_t code) {
  return to_string(static_cast<ErrorCode>(code));
}

std::string degrees(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::chrono::milliseconds millis(double seconds) {
  return std::chrono::milliseconds(static_cast<int64_t>(std::llround(seconds * 1000.0)));
}

}  // namespace

void ViscaHeadDriverOptions::validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument(what); };
  if (transport != "serial" && transport != "udp") {
    fail("transport '" + transport + "' is neither 'serial' nor 'udp'");
  }
  if (transport == "serial" && device.empty()) fail("device must name the serial port");
  if (transport == "serial" && !SerialTransport::supported_baud(baud)) {
    fail("baud " + std::to_string(baud) + " is not one of 9600, 19200, 38400, 57600, 115200");
  }
  if (transport == "udp" && address.empty()) fail("address must name the camera's host");
  if (port < 1 || port > 65535) fail("port " + std::to_string(port) + " is not in 1..65535");
  if (!(reply_timeout_s >= 0.01 && reply_timeout_s <= 60.0)) {
    fail("reply_timeout " + degrees(reply_timeout_s) + " s is not in 0.01..60");
  }
  if (!(poll_period_s >= 0.01 && poll_period_s <= 10.0)) {
    fail("poll_period " + degrees(poll_period_s) + " s is not in 0.01..10");
  }
  if (!(state_rate_hz > 0.0 && state_rate_hz <= 200.0)) {
    fail("state_rate " + degrees(state_rate_hz) + " Hz is not in (0, 200]");
  }
  if (pan_tilt_tolerance_units < 0 || zoom_tolerance_units < 0) fail("tolerances are >= 0");
  if (!(hfov_deg > 0.0 && hfov_deg < 180.0) || !(vfov_deg > 0.0 && vfov_deg < 180.0)) {
    fail("hfov_deg and vfov_deg must be in (0, 180)");
  }
  if (frame_id.empty()) fail("frame_id must not be empty");
  head.validate();
}

ViscaHead::ViscaHead(const runtime::NodeOptions& o) : Node(o) {
  ViscaHeadDriverOptions& d = options_;
  d.transport = declare_parameter<std::string>(
      "transport", d.transport,
      {"how the camera is reached: 'serial' (device, baud) or 'udp' (VISCA over IP: address, "
       "port)",
       std::vector<std::string>{"serial", "udp"}});
  d.device = declare_parameter<std::string>("device", d.device, {"serial port (a tty)"});
  d.baud = declare_parameter<int>("baud", d.baud,
                                  {"serial speed: 9600 (VISCA's default), 19200, 38400, 57600 or "
                                   "115200",
                                   9600.0, 115200.0});
  d.address = declare_parameter<std::string>("address", d.address,
                                             {"VISCA over IP: the camera's host name or address"});
  d.port = declare_parameter<int>("port", d.port, {"VISCA over IP: UDP port", 1.0, 65535.0});
  d.head.address = declare_parameter<int>("camera_address", d.head.address,
                                          {"the camera's VISCA address on its chain", 1.0, 7.0});
  d.reply_timeout_s = declare_parameter<double>(
      "reply_timeout", d.reply_timeout_s,
      {"seconds to wait for an ACK or an inquiry's answer before the camera counts as not "
       "answering",
       0.01, 60.0});
  d.poll_period_s = declare_parameter<double>("poll_period", d.poll_period_s,
                                              {"seconds between position inquiries", 0.01, 10.0});
  d.state_rate_hz =
      declare_parameter<double>("state_rate", d.state_rate_hz, {"ptz/state a second", 0.1, 200.0});
  d.pan_tilt_tolerance_units = declare_parameter<int>(
      "pan_tilt_tolerance_units", d.pan_tilt_tolerance_units,
      {"pan/tilt units the head may stop off the command and be settled", 0.0, 1000.0});
  d.zoom_tolerance_units = declare_parameter<int>(
      "zoom_tolerance_units", d.zoom_tolerance_units,
      {"zoom units the lens may stop off the command and be settled", 0.0, 16384.0});
  d.hfov_deg = declare_parameter<double>(
      "hfov_deg", d.hfov_deg, {"horizontal field of view at zoom 1, degrees", 1.0, 179.0});
  d.vfov_deg = declare_parameter<double>("vfov_deg", d.vfov_deg,
                                         {"vertical field of view at zoom 1, degrees", 1.0, 179.0});
  d.frame_id = declare_parameter<std::string>("frame_id", d.frame_id, {"frame of ptz/state"});
  ViscaHeadOptions& h = d.head;
  h.pan_deg_per_unit = declare_parameter<double>("pan_deg_per_unit", h.pan_deg_per_unit,
                                                 {"degrees per pan position unit", 1e-4, 1.0});
  h.tilt_deg_per_unit = declare_parameter<double>("tilt_deg_per_unit", h.tilt_deg_per_unit,
                                                  {"degrees per tilt position unit", 1e-4, 1.0});
  h.invert_pan = declare_parameter<bool>("invert_pan", h.invert_pan,
                                         {"VISCA pans right for positive units (Lookout: left)"});
  h.invert_tilt = declare_parameter<bool>("invert_tilt", h.invert_tilt,
                                          {"tilt the other way (a ceiling mount, image flip on)"});
  h.pan_min_deg = declare_parameter<double>("pan_min_deg", h.pan_min_deg,
                                            {"pan limit, degrees (left positive)", -180.0, 180.0});
  h.pan_max_deg = declare_parameter<double>("pan_max_deg", h.pan_max_deg,
                                            {"pan limit, degrees (left positive)", -180.0, 180.0});
  h.tilt_min_deg = declare_parameter<double>("tilt_min_deg", h.tilt_min_deg,
                                             {"tilt limit, degrees (up positive)", -90.0, 90.0});
  h.tilt_max_deg = declare_parameter<double>("tilt_max_deg", h.tilt_max_deg,
                                             {"tilt limit, degrees (up positive)", -90.0, 90.0});
  h.pan_speed = declare_parameter<int>("pan_speed", h.pan_speed,
                                       {"Pan-tiltDrive pan speed (1 slowest)", 1.0, 24.0});
  h.tilt_speed = declare_parameter<int>("tilt_speed", h.tilt_speed,
                                        {"Pan-tiltDrive tilt speed (1 slowest)", 1.0, 23.0});
  std::vector<int64_t> positions;
  std::vector<double> magnifications;
  for (const ZoomPoint& p : h.zoom_table) {
    positions.push_back(p.position);
    magnifications.push_back(p.magnification);
  }
  positions = declare_parameter<std::vector<int64_t>>(
      "zoom_positions", positions,
      {"the zoom table: CAM_Zoom positions, 0 (wide) rising to at most 16384 (optical tele)", 0.0,
       16384.0});
  magnifications = declare_parameter<std::vector<double>>(
      "zoom_magnifications", magnifications,
      {"the zoom table: the magnification at each of zoom_positions, 1 first, rising", 1.0,
       1000.0});
  if (positions.size() != magnifications.size()) {
    reject_parameter("zoom_magnifications",
                     "has " + std::to_string(magnifications.size()) + " entries, zoom_positions " +
                         std::to_string(positions.size()) + ": one magnification per position");
  }
  h.zoom_table.clear();
  for (std::size_t i = 0; i < positions.size(); ++i) {
    h.zoom_table.push_back({static_cast<std::uint16_t>(positions[i]), magnifications[i]});
  }
  try {
    d.validate();
  } catch (const std::invalid_argument& e) {
    std::string what = e.what();
    // The library's option names, as this component's parameters call them.
    if (what.find("option address ") != std::string::npos) what += " (parameter camera_address)";
    if (what.find("zoom_table") != std::string::npos) {
      what += " (parameters zoom_positions, zoom_magnifications)";
    }
    throw runtime::ParameterError(o.where.str() + ": component '" + name() + "' (" + o.class_name +
                                  "): " + what);
  }
  reply_timeout_ = millis(d.reply_timeout_s);
  poll_period_ = millis(d.poll_period_s);

  if (d.transport == "serial") {
    transport_ = std::make_unique<SerialTransport>(d.device, d.baud);
  } else {
    transport_ = std::make_unique<UdpTransport>(d.address, static_cast<std::uint16_t>(d.port));
  }

  state_pub_ = create_publisher<lookout_msgs::msg::PtzState>("ptz/state", "default");
  error_pub_ = create_publisher<std_msgs::msg::String>("ptz/error", "default");
  command_sub_ = create_subscription<lookout_msgs::msg::PtzCommand>(
      "ptz/command", "default", [this](const lookout_msgs::msg::PtzCommand& c) { on_command(c); });
  // The camera I/O starts with the first tick, so a launch file's --check opens no port.
  state_timer_ = create_timer(std::chrono::duration<double>(1.0 / d.state_rate_hz), [this] {
    std::call_once(started_, [this] { thread_ = std::thread([this] { run(); }); });
    publish_state();
  });
  logger().info(
      "VISCA head on {}, camera {}: pan {} to {} deg, tilt {} to {} deg, zoom 1x to {}x, "
      "polled every {} s",
      transport_->describe(), h.address, h.pan_min_deg, h.pan_max_deg, h.tilt_min_deg,
      h.tilt_max_deg, h.max_zoom(), d.poll_period_s);
}

ViscaHead::~ViscaHead() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

// --- the executor's side ---

void ViscaHead::on_command(const lookout_msgs::msg::PtzCommand& c) {
  const ViscaHeadOptions& h = options_.head;
  std::string problem;
  auto check = [&](const char* what, double v, double lo, double hi, double scale,
                   const char* unit) {
    if (!problem.empty() ||
        (std::isfinite(v) && v >= lo * scale - 1e-9 && v <= hi * scale + 1e-9)) {
      return;
    }
    std::ostringstream s;
    s << what << " " << v / scale << unit << " is out of range [" << lo << ", " << hi << "]"
      << unit;
    problem = s.str();
  };
  check("pan", c.pan, h.pan_min_deg, h.pan_max_deg, kDeg, " deg");
  check("tilt", c.tilt, h.tilt_min_deg, h.tilt_max_deg, kDeg, " deg");
  check("zoom", c.zoom, 1.0, h.max_zoom(), 1.0, "x");
  {
    std::lock_guard lock(mutex_);
    if (!problem.empty()) {
      const std::string what =
          "PTZ command " + std::to_string(c.command_id) + " rejected: " + problem;
      logger().warn("{}", what);
      error_ = what;
      errors_.push_back(what);
    } else {
      Target t;
      t.id = c.command_id;
      t.pan = pan_units(h, c.pan / kDeg);
      t.tilt = tilt_units(h, c.tilt / kDeg);
      t.zoom = zoom_position(h, c.zoom);
      wanted_ = t;
      ++wanted_seq_;
      command_id_ = c.command_id;
      settled_ = false;
      error_.clear();
      logger().debug("PTZ command {}: pan {} tilt {} zoom {} (units)", t.id, t.pan, t.tilt, t.zoom);
    }
  }
  wake_.notify_all();
  publish_state();
}

lookout_msgs::msg::PtzState ViscaHead::state_locked() const {
  const ViscaHeadOptions& h = options_.head;
  lookout_msgs::msg::PtzState m;
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  m.header.stamp = runtime::to_stamp(std::chrono::duration<double>(now).count());
  m.header.frame_id = options_.frame_id;
  m.command_id = command_id_;
  m.pan = pan_degrees(h, position_.pan) * kDeg;
  m.tilt = tilt_degrees(h, position_.tilt) * kDeg;
  m.zoom = zoom_magnification(h, zoom_position_);
  m.settled = settled_;
  m.horizontal_fov = pinhole::fov_at_zoom(options_.hfov_deg * kDeg, m.zoom);
  m.vertical_fov = pinhole::fov_at_zoom(options_.vfov_deg * kDeg, m.zoom);
  m.error = error_;
  m.pan_min = h.pan_min_deg * kDeg;
  m.pan_max = h.pan_max_deg * kDeg;
  m.tilt_min = h.tilt_min_deg * kDeg;
  m.tilt_max = h.tilt_max_deg * kDeg;
  m.zoom_min = 1.0;
  m.zoom_max = h.max_zoom();
  return m;
}

void ViscaHead::publish_state() {
  std::optional<lookout_msgs::msg::PtzState> state;
  {
    std::lock_guard lock(mutex_);
    // Until an inquiry answers, where the head points is not known: no state rather than a
    // made-up pose (ptz/error says why).
    if (known_) state = state_locked();
  }
  if (state) state_pub_->publish(std::move(*state));
  flush_errors();
}

void ViscaHead::flush_errors() {
  std::deque<std::string> errors;
  {
    std::lock_guard lock(mutex_);
    errors.swap(errors_);
  }
  for (std::string& e : errors) {
    std_msgs::msg::String m;
    m.data = std::move(e);
    error_pub_->publish(std::move(m));
  }
}

// --- the I/O thread ---

bool ViscaHead::stopping() const {
  std::lock_guard lock(mutex_);
  return stop_;
}

void ViscaHead::pause(std::chrono::milliseconds how_long) {
  std::unique_lock lock(mutex_);
  wake_.wait_for(lock, how_long, [this] { return stop_; });
}

void ViscaHead::run() {
  const auto retry = std::max(reply_timeout_, std::chrono::milliseconds(1000));
  while (!stopping()) {
    try {
      if (!transport_->is_open()) {
        transport_->open();
        logger().info("opened {}", transport_->describe());
        last_transport_error_.clear();
        session_ = false;
      }
      if (!session_) {
        // IF_Clear (serial) empties the camera's command buffers; RESET (IP) restarts the
        // sequence numbers: either way the session starts clean. A command in flight goes again.
        transport_->send_reset();
        if (await(Wait::reset).timed_out) {
          not_answering("the reset (IF_Clear on serial, RESET over IP)");
          continue;
        }
        answering();
        session_ = true;
        sent_seq_ = 0;
      }
      send_pending_command();
      if (!session_) continue;
      const auto next_poll = Clock::now() + poll_period_;
      poll_position();
      if (!session_) continue;
      // Until the next poll: replies (completions) as they come, and a new command at once.
      while (!stopping() && Clock::now() < next_poll) {
        {
          std::lock_guard lock(mutex_);
          if (wanted_seq_ != sent_seq_) break;
        }
        const auto left =
            std::chrono::duration_cast<std::chrono::milliseconds>(next_poll - Clock::now());
        const auto slice =
            std::clamp(left, std::chrono::milliseconds(1), std::chrono::milliseconds(20));
        // Nothing is awaited: await() on a slice would count silence, so read directly.
        for (Incoming& in : transport_->receive(slice)) {
          if (in.kind == Incoming::Kind::bad) {
            bad_input(in.problem);
            continue;
          }
          if (in.kind != Incoming::Kind::message) continue;
          std::string why;
          const auto reply = parse_reply(in.message, &why);
          if (!reply) {
            bad_input("not a VISCA reply (" + why + "): " + hex(in.message));
          } else if (reply->kind == ReplyKind::completion && reply->data.empty()) {
            if (reply->socket == pan_tilt_socket_) pan_tilt_done_ = true;
            if (reply->socket == zoom_socket_) zoom_done_ = true;
          } else if (reply->kind == ReplyKind::error) {
            refused("a motion (socket " + std::to_string(reply->socket) + ")", reply->error,
                    active_ ? std::optional<uint32_t>(active_->id) : std::nullopt);
          }
        }
      }
    } catch (const TransportError& e) {
      // Said once while it lasts (a device unplugged fails the same way at every retry).
      if (e.what() != last_transport_error_) {
        logger().error("{}; retrying every {} s", e.what(), retry.count() / 1000.0);
        last_transport_error_ = e.what();
        std::lock_guard lock(mutex_);
        errors_.push_back(std::string("PTZ head: ") + e.what());
      }
      {
        std::lock_guard lock(mutex_);
        error_ = e.what();
        settled_ = false;
      }
      transport_->close();
      session_ = false;
      answering_ = false;
      pause(retry);
    } catch (const std::exception& e) {
      // A bug, not the camera: say so, and keep the driver alive.
      logger().error("PTZ head: unexpected failure: {}", e.what());
      session_ = false;
      pause(retry);
    }
  }
}

ViscaHead::Answer ViscaHead::await(Wait what) {
  const int camera = options_.head.address;
  const auto deadline = Clock::now() + reply_timeout_;
  while (!stopping()) {
    const auto now = Clock::now();
    if (now >= deadline) break;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now);
    for (Incoming& in : transport_->receive(
             std::clamp(left, std::chrono::milliseconds(1), std::chrono::milliseconds(50)))) {
      if (in.kind == Incoming::Kind::bad) {
        bad_input(in.problem);
        continue;
      }
      if (in.kind == Incoming::Kind::reset_done) {
        if (what == Wait::reset) return {false, std::nullopt};
        continue;
      }
      std::string why;
      auto reply = parse_reply(in.message, &why);
      if (!reply) {
        bad_input("not a VISCA reply (" + why + "): " + hex(in.message));
        continue;
      }
      if (reply->kind == ReplyKind::broadcast || reply->kind == ReplyKind::other) continue;
      if (reply->address != camera) {
        bad_input("a reply from camera " + std::to_string(reply->address) + ", not camera " +
                  std::to_string(camera) + ": " + hex(in.message));
        continue;
      }
      switch (reply->kind) {
        case ReplyKind::ack:
          if (what == Wait::ack) return {false, std::move(reply)};
          break;  // a late ACK of a command given up on
        case ReplyKind::completion:
          if (reply->data.empty()) {
            // Some cameras answer IF_Clear with y0 50 FF rather than passing it back.
            if (what == Wait::reset && reply->socket == 0) return {false, std::nullopt};
            if (reply->socket == pan_tilt_socket_) pan_tilt_done_ = true;
            if (reply->socket == zoom_socket_) zoom_done_ = true;
          } else if ((what == Wait::pan_tilt && pan_tilt_position_of(*reply)) ||
                     (what == Wait::zoom && zoom_position_of(*reply))) {
            return {false, std::move(reply)};
          } else if (!pan_tilt_position_of(*reply) && !zoom_position_of(*reply)) {
            bad_input("an inquiry answer that is no position: " + hex(in.message));
          }
          break;
        case ReplyKind::error:
          // The answer to what was sent: a syntax error, a full buffer, not executable.
          if (what == Wait::ack ||
              ((what == Wait::pan_tilt || what == Wait::zoom) && reply->socket == 0)) {
            return {false, std::move(reply)};
          }
          refused("a motion (socket " + std::to_string(reply->socket) + ")", reply->error,
                  active_ ? std::optional<uint32_t>(active_->id) : std::nullopt);
          break;
        default:
          break;
      }
    }
  }
  return {};
}

void ViscaHead::send_pending_command() {
  Target t;
  uint64_t seq = 0;
  {
    std::lock_guard lock(mutex_);
    if (!wanted_ || wanted_seq_ == sent_seq_) return;
    t = *wanted_;
    seq = wanted_seq_;
  }
  const ViscaHeadOptions& h = options_.head;
  const Bytes commands[] = {pan_tilt_absolute(h.address, h.pan_speed, h.tilt_speed, t.pan, t.tilt),
                            zoom_direct(h.address, t.zoom)};
  const char* names[] = {"Pan-tiltDrive AbsolutePosition", "CAM_Zoom Direct"};
  int sockets[2] = {-1, -1};
  bool failed = false;
  for (int i = 0; i < 2 && !failed; ++i) {
    transport_->send(commands[i], false);
    const Answer a = await(Wait::ack);
    if (a.timed_out) {
      not_answering(names[i]);
      return;  // still pending: sent again once the camera answers
    }
    answering();
    if (a.reply->kind == ReplyKind::error) {
      if (a.reply->error == static_cast<std::uint8_t>(ErrorCode::buffer_full)) {
        bad_log_.warn(logger(), "PTZ command {}: the camera's command buffer is full; trying again",
                      t.id);
        return;  // still pending
      }
      refused(names[i], a.reply->error, t.id);
      failed = true;
    } else {
      sockets[i] = a.reply->socket;
    }
  }
  sent_seq_ = seq;
  active_ = t;
  active_failed_ = failed;
  pan_tilt_socket_ = sockets[0];
  zoom_socket_ = sockets[1];
  pan_tilt_done_ = zoom_done_ = false;
  last_pan_tilt_.reset();
  last_zoom_.reset();
}

void ViscaHead::poll_position() {
  const int camera = options_.head.address;
  transport_->send(pan_tilt_position_inquiry(camera), true);
  const Answer pt = await(Wait::pan_tilt);
  if (pt.timed_out) return not_answering("Pan-tiltPosInq");
  answering();
  if (pt.reply->kind == ReplyKind::error) return refused("Pan-tiltPosInq", pt.reply->error, {});
  transport_->send(zoom_position_inquiry(camera), true);
  const Answer z = await(Wait::zoom);
  if (z.timed_out) return not_answering("CAM_ZoomPosInq");
  if (z.reply->kind == ReplyKind::error) return refused("CAM_ZoomPosInq", z.reply->error, {});
  last_refusal_.clear();
  const PanTiltPosition p = *pan_tilt_position_of(*pt.reply);
  const std::uint16_t zoom = *zoom_position_of(*z.reply);

  const int pt_tol = options_.pan_tilt_tolerance_units;
  const int z_tol = options_.zoom_tolerance_units;
  bool at = true;
  if (active_) {
    at = !active_failed_ && std::abs(p.pan - active_->pan) <= pt_tol &&
         std::abs(p.tilt - active_->tilt) <= pt_tol && std::abs(zoom - active_->zoom) <= z_tol;
  }
  // Stopped: both motions reported complete, or the head did not move since the last poll.
  const bool completed = pan_tilt_done_ && zoom_done_;
  const bool still = last_pan_tilt_ && last_zoom_ && last_pan_tilt_->pan == p.pan &&
                     last_pan_tilt_->tilt == p.tilt && *last_zoom_ == zoom;
  last_pan_tilt_ = p;
  last_zoom_ = zoom;
  std::lock_guard lock(mutex_);
  position_ = p;
  zoom_position_ = zoom;
  if (!known_) logger().info("the head is at pan {} tilt {} zoom {} (units)", p.pan, p.tilt, zoom);
  known_ = true;
  // A command taken since this one was sent is not settled by it.
  settled_ = wanted_seq_ == sent_seq_ && at && (completed || still);
}

void ViscaHead::not_answering(const std::string& what) {
  session_ = false;  // the reset goes first when it answers again (it may have restarted)
  std::string message;
  {
    std::lock_guard lock(mutex_);
    settled_ = false;
    if (!answering_ && !error_.empty()) return;
    message = "the camera is not answering: no reply to " + what + " within " +
              degrees(options_.reply_timeout_s) + " s on " + transport_->describe() + "; retrying";
    error_ = message;
    errors_.push_back(message);
  }
  answering_ = false;
  logger().error("{}", message);
}

void ViscaHead::answering() {
  if (answering_) return;
  answering_ = true;
  logger().info("the camera answers again on {}", transport_->describe());
  std::lock_guard lock(mutex_);
  if (error_.rfind("the camera is not answering", 0) == 0 ||
      error_.rfind(transport_->describe(), 0) == 0) {
    error_.clear();
  }
}

void ViscaHead::refused(const std::string& what, std::uint8_t code,
                        std::optional<uint32_t> command_id) {
  std::string message = command_id ? "PTZ command " + std::to_string(*command_id) + ": " : "";
  message += "the camera answered " + what + " with " + error_kind(code);
  logger().warn("{}", message);
  std::lock_guard lock(mutex_);
  if (command_id) {
    error_ = message;
    settled_ = false;
    active_failed_ = true;
  } else if (message == last_refusal_) {
    return;  // an inquiry refused at every poll: said once
  }
  last_refusal_ = message;
  errors_.push_back(std::move(message));
}

void ViscaHead::bad_input(const std::string& problem) {
  bad_log_.warn(logger(), "ignored from {}: {}", transport_->describe(), problem);
}

}  // namespace lookout::visca

LOOKOUT_REGISTER_COMPONENT(lookout::visca::ViscaHead, "lookout::visca::ViscaHead",
                           "the pan/tilt/zoom head of a VISCA camera (serial or VISCA over IP)")
