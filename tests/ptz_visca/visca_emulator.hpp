// A VISCA camera for tests: answers on a pseudo-terminal (as a camera on a serial port) or a UDP
// socket on loopback (VISCA over IP). It takes Pan-tiltDrive AbsolutePosition and CAM_Zoom
// Direct (ACK, then Completion when the motion ends), moves at a finite speed, answers the
// position inquiries with where it is at that moment, passes IF_Clear back, acknowledges a
// sequence RESET, and answers a bad packet as a camera does: syntax error, command not
// executable (a position beyond its travel), or a VISCA over IP control error. It can be told to
// stop answering (a camera switched off or unplugged) and to send the controller raw bytes.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <netinet/in.h>

#include "drivers/ptz_visca/visca.hpp"

namespace lookout::visca::testing {

struct EmulatorOptions {
  int address = 1;
  // Speeds at Pan-tiltDrive's fastest (24 pan, 23 tilt); slower speed bytes scale them down.
  double pan_speed_deg_s = 60.0;
  double tilt_speed_deg_s = 60.0;
  double deg_per_unit = 0.075;
  // From the wide end (0) to the optical tele end (0x4000).
  double zoom_full_range_s = 1.5;
  // The travel, in the camera's units (the EVI-D70's: F725h..08DBh, FE70h..04B0h).
  int pan_min = -2267;
  int pan_max = 2267;
  int tilt_min = -400;
  int tilt_max = 1200;
  int zoom_max = 0x4000;
};

class ViscaEmulator {
 public:
  explicit ViscaEmulator(EmulatorOptions options = {});
  ~ViscaEmulator();
  ViscaEmulator(const ViscaEmulator&) = delete;
  ViscaEmulator& operator=(const ViscaEmulator&) = delete;

  // Starts serving on a new pseudo-terminal; returns the path a driver opens (/dev/pts/N).
  std::string open_serial();
  // Starts serving on UDP 127.0.0.1:`port` (0: any free one); returns the port.
  std::uint16_t open_udp(std::uint16_t port = 0);

  // false: input is read and dropped, nothing is sent (the motion goes on).
  void set_answering(bool answering) { answering_ = answering; }
  // Bytes to the controller as they are: on serial into the stream, over IP as one datagram
  // (to the last controller heard from).
  void send_raw(const Bytes& bytes);

  struct Pose {
    int pan = 0;
    int tilt = 0;
    int zoom = 0;
    bool operator==(const Pose&) const = default;
  };
  Pose position() const;
  Pose target() const;
  bool moving() const;
  // Motion commands taken, resets (IF_Clear, RESET) seen, packets answered with an error.
  int commands() const { return commands_; }
  int resets() const { return resets_; }
  int errors() const { return errors_; }

 private:
  void run();
  void advance();
  void handle(const Bytes& message, std::uint32_t sequence);
  void reply(const Bytes& message, std::uint32_t sequence);
  void reply_error(std::uint8_t socket, ErrorCode code, std::uint32_t sequence);
  void handle_datagram(const Bytes& datagram);

  EmulatorOptions options_;
  int fd_ = -1;        // the pty's master or the UDP socket
  int slave_fd_ = -1;  // held open, so the master never reads EIO between driver sessions
  bool udp_ = false;
  sockaddr_in peer_{};
  bool have_peer_ = false;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> answering_{true};
  std::atomic<int> commands_{0};
  std::atomic<int> resets_{0};
  std::atomic<int> errors_{0};

  mutable std::mutex mutex_;
  StreamDecoder decoder_;
  // Where the head is (fractional units while it moves) and where it goes.
  double pan_ = 0, tilt_ = 0, zoom_ = 0;
  Pose target_;
  double pan_rate_ = 0, tilt_rate_ = 0;  // units a second of the running motion
  // The motions running: their socket's completion is owed, with the command's sequence.
  std::optional<std::uint32_t> pan_tilt_owed_;
  std::optional<std::uint32_t> zoom_owed_;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace lookout::visca::testing
