// ViscaHead: the pan/tilt/zoom head driver for a Sony VISCA camera (EVI-D70 and its clones),
// over a serial port or VISCA over IP. It speaks the simulator's head interface, so the search
// runs unchanged on it:
//
//   subscribes  ptz/command   lookout_msgs/PtzCommand   default
//   publishes   ptz/state     lookout_msgs/PtzState     default, at state_rate, and on each
//                                                        command taken or refused
//               ptz/error     std_msgs/String           default: refused commands, the camera's
//                                                        error replies, a camera not answering
//
// A command within the limits becomes Pan-tiltDrive AbsolutePosition and CAM_Zoom Direct; the
// head's pose comes from Pan-tiltPosInq and CAM_ZoomPosInq every poll_period. The state is
// settled only when those answers show the head at the commanded pose (within the tolerances)
// and stopped: both motions completed, or two answers in a row the same. All camera I/O runs on
// the driver's own thread (started when the executor first runs the component), so a slow or
// silent camera never holds up the executor.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "components/runtime/logging.hpp"
#include "components/runtime/node.hpp"
#include "drivers/ptz_visca/components/transport.hpp"
#include "drivers/ptz_visca/head_options.hpp"
#include "msg/lookout_msgs.hpp"
#include "msg/std_msgs.hpp"

namespace lookout::visca {

// The driver's options, as the component's parameters give them (one place: ViscaHead's
// constructor loads them, validate() checks them).
struct ViscaHeadDriverOptions {
  std::string transport = "serial";  // "serial" or "udp"
  std::string device = "/dev/ttyUSB0";
  int baud = 9600;
  std::string address = "192.168.0.100";  // VISCA over IP: the camera's host
  int port = kViscaIpPort;
  double reply_timeout_s = 0.5;  // an ACK or inquiry answer later than this: not answering
  double poll_period_s = 0.1;    // position inquiries
  double state_rate_hz = 10.0;   // ptz/state
  // How far (position units) the inquiries may be from the command and still be at it.
  int pan_tilt_tolerance_units = 2;
  int zoom_tolerance_units = 16;
  // Field of view at the wide end (zoom 1), degrees; narrower zooms follow the pinhole model
  // (common/camera.hpp) through the zoom table's magnifications. The EVI-D70's 48.8 x 37.6.
  double hfov_deg = 48.8;
  double vfov_deg = 37.6;
  std::string frame_id = "base_link";
  ViscaHeadOptions head;

  // Throws std::invalid_argument naming the first bad option.
  void validate() const;
};

class ViscaHead : public runtime::Node {
 public:
  // Throws ParameterError for a bad parameter. The camera need not answer yet: the driver keeps
  // trying and says so on ptz/error.
  explicit ViscaHead(const runtime::NodeOptions& options);
  ~ViscaHead() override;

  const ViscaHeadDriverOptions& options() const { return options_; }

 private:
  // A command in the camera's units.
  struct Target {
    uint32_t id = 0;
    std::int16_t pan = 0;
    std::int16_t tilt = 0;
    std::uint16_t zoom = 0;
  };
  enum class Wait { reset, ack, pan_tilt, zoom };
  struct Answer {
    bool timed_out = true;
    std::optional<Reply> reply;  // the ACK, the inquiry's answer or an error reply
  };

  void on_command(const lookout_msgs::msg::PtzCommand& command);
  void publish_state();
  lookout_msgs::msg::PtzState state_locked() const;
  void flush_errors();

  // The I/O thread and its steps; only it touches the transport and the fields below it.
  void run();
  void send_pending_command();
  void poll_position();
  Answer await(Wait what);
  void not_answering(const std::string& what);
  void answering();
  void refused(const std::string& what, std::uint8_t code, std::optional<uint32_t> command_id);
  void bad_input(const std::string& problem);
  void pause(std::chrono::milliseconds how_long);
  bool stopping() const;

  ViscaHeadDriverOptions options_;
  std::chrono::milliseconds reply_timeout_{500};
  std::chrono::milliseconds poll_period_{100};

  std::shared_ptr<runtime::Publisher<lookout_msgs::msg::PtzState>> state_pub_;
  std::shared_ptr<runtime::Publisher<std_msgs::msg::String>> error_pub_;
  std::shared_ptr<runtime::Subscription<lookout_msgs::msg::PtzCommand>> command_sub_;
  std::shared_ptr<runtime::Timer> state_timer_;

  // Shared between the executor and the I/O thread.
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::optional<Target> wanted_;  // the last command taken
  uint64_t wanted_seq_ = 0;       // grows with each command taken
  uint32_t command_id_ = 0;
  bool known_ = false;  // an inquiry has answered
  PanTiltPosition position_;
  std::uint16_t zoom_position_ = 0;
  bool settled_ = false;
  std::string error_;               // the state's error: why the last command is not done
  std::deque<std::string> errors_;  // for ptz/error, oldest first

  // The I/O thread's own.
  std::unique_ptr<Transport> transport_;
  std::once_flag started_;
  std::thread thread_;
  bool session_ = false;          // the reset was answered since the transport opened
  bool answering_ = true;         // false from a missed reply until the next one
  uint64_t sent_seq_ = 0;         // wanted_seq_ of the command the camera took
  std::optional<Target> active_;  // that command
  bool active_failed_ = false;    // the camera refused it
  int pan_tilt_socket_ = -1;      // where the camera runs its motions, and whether they are done
  int zoom_socket_ = -1;
  bool pan_tilt_done_ = false;
  bool zoom_done_ = false;
  std::optional<PanTiltPosition> last_pan_tilt_;  // the previous poll, for "stopped"
  std::optional<std::uint16_t> last_zoom_;
  std::string last_transport_error_;  // the last I/O failure said, until the port opens
  std::string last_refusal_;          // the last error reply published (mutex_)
  runtime::RateLimitedLog bad_log_{5.0};
};

}  // namespace lookout::visca
