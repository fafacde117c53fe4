#include "tests/ptz_visca/visca_emulator.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "drivers/ptz_visca/visca_ip.hpp"

namespace lookout::visca::testing {
namespace {

std::runtime_error failure(const std::string& what) {
  return std::runtime_error("visca emulator: " + what + ": " + std::strerror(errno));
}

// The 16-bit value of four nibble bytes, or nullopt.
std::optional<std::uint16_t> nibbles(const Bytes& m, std::size_t at) {
  std::uint16_t v = 0;
  for (std::size_t i = at; i < at + 4; ++i) {
    if (m[i] > 0x0F) return std::nullopt;
    v = static_cast<std::uint16_t>(v << 4 | m[i]);
  }
  return v;
}

void put_nibbles(Bytes& out, std::uint16_t v) {
  for (int shift = 12; shift >= 0; shift -= 4) out.push_back((v >> shift) & 0x0F);
}

double approach(double from, double to, double step) {
  const double d = to - from;
  return std::abs(d) <= step ? to : from + std::copysign(step, d);
}

}  // namespace

ViscaEmulator::ViscaEmulator(EmulatorOptions options) : options_(options) {}

ViscaEmulator::~ViscaEmulator() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  if (fd_ >= 0) ::close(fd_);
  if (slave_fd_ >= 0) ::close(slave_fd_);
}

std::string ViscaEmulator::open_serial() {
  if (fd_ >= 0) throw std::logic_error("visca emulator: already serving");
  fd_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (fd_ < 0) throw failure("posix_openpt");
  if (::grantpt(fd_) != 0 || ::unlockpt(fd_) != 0) throw failure("grantpt/unlockpt");
  const char* name = ::ptsname(fd_);
  if (name == nullptr) throw failure("ptsname");
  const std::string path = name;
  // Raw from the start, so nothing the driver writes before it configures the port is echoed.
  slave_fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (slave_fd_ < 0) throw failure("opening " + path);
  termios t{};
  if (::tcgetattr(slave_fd_, &t) == 0) {
    ::cfmakeraw(&t);
    ::tcsetattr(slave_fd_, TCSANOW, &t);
  }
  last_ = std::chrono::steady_clock::now();
  thread_ = std::thread([this] { run(); });
  return path;
}

std::uint16_t ViscaEmulator::open_udp(std::uint16_t port) {
  if (fd_ >= 0) throw std::logic_error("visca emulator: already serving");
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw failure("socket");
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    throw failure("bind to 127.0.0.1:" + std::to_string(port));
  }
  socklen_t len = sizeof a;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
  udp_ = true;
  last_ = std::chrono::steady_clock::now();
  thread_ = std::thread([this] { run(); });
  return ntohs(a.sin_port);
}

void ViscaEmulator::send_raw(const Bytes& bytes) {
  std::lock_guard lock(mutex_);
  if (udp_) {
    if (have_peer_) {
      ::sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&peer_),
               sizeof peer_);
    }
  } else if (::write(fd_, bytes.data(), bytes.size()) < 0) {
    // A pty whose buffer is full: the test's bytes are lost, as on a wire.
  }
}

ViscaEmulator::Pose ViscaEmulator::position() const {
  std::lock_guard lock(mutex_);
  return {static_cast<int>(std::lround(pan_)), static_cast<int>(std::lround(tilt_)),
          static_cast<int>(std::lround(zoom_))};
}

ViscaEmulator::Pose ViscaEmulator::target() const {
  std::lock_guard lock(mutex_);
  return target_;
}

bool ViscaEmulator::moving() const {
  std::lock_guard lock(mutex_);
  return pan_ != target_.pan || tilt_ != target_.tilt || zoom_ != target_.zoom;
}

void ViscaEmulator::run() {
  while (!stop_) {
    pollfd p{fd_, POLLIN, 0};
    const int n = ::poll(&p, 1, 5);
    {
      std::lock_guard lock(mutex_);
      advance();
    }
    if (n <= 0 || (p.revents & POLLIN) == 0) continue;
    std::uint8_t buffer[512];
    if (udp_) {
      sockaddr_in from{};
      socklen_t len = sizeof from;
      const ssize_t got =
          ::recvfrom(fd_, buffer, sizeof buffer, 0, reinterpret_cast<sockaddr*>(&from), &len);
      if (got < 0) continue;
      std::lock_guard lock(mutex_);
      peer_ = from;
      have_peer_ = true;
      if (!answering_) continue;
      handle_datagram(Bytes(buffer, buffer + got));
    } else {
      const ssize_t got = ::read(fd_, buffer, sizeof buffer);
      if (got <= 0) continue;
      std::lock_guard lock(mutex_);
      const auto messages = decoder_.feed(std::span<const std::uint8_t>(buffer, got));
      if (!answering_) continue;
      for (const Bytes& m : messages) handle(m, 0);
    }
  }
}

void ViscaEmulator::advance() {
  const auto now = std::chrono::steady_clock::now();
  const double dt = std::chrono::duration<double>(now - last_).count();
  last_ = now;
  pan_ = approach(pan_, target_.pan, pan_rate_ * dt);
  tilt_ = approach(tilt_, target_.tilt, tilt_rate_ * dt);
  zoom_ = approach(zoom_, target_.zoom, options_.zoom_max / options_.zoom_full_range_s * dt);
  if (!answering_) return;
  const std::uint8_t camera = static_cast<std::uint8_t>(0x80 | options_.address << 4);
  if (pan_tilt_owed_ && pan_ == target_.pan && tilt_ == target_.tilt) {
    reply({camera, 0x51, kTerminator}, *pan_tilt_owed_);
    pan_tilt_owed_.reset();
  }
  if (zoom_owed_ && zoom_ == target_.zoom) {
    reply({camera, 0x52, kTerminator}, *zoom_owed_);
    zoom_owed_.reset();
  }
}

void ViscaEmulator::reply(const Bytes& message, std::uint32_t sequence) {
  if (udp_) {
    if (!have_peer_) return;
    const Bytes d = encode_ip({PayloadType::reply, sequence, message});
    ::sendto(fd_, d.data(), d.size(), 0, reinterpret_cast<const sockaddr*>(&peer_), sizeof peer_);
  } else if (::write(fd_, message.data(), message.size()) < 0) {
    // Nobody reads the pty: the reply is lost, as on a wire.
  }
}

void ViscaEmulator::reply_error(std::uint8_t socket, ErrorCode code, std::uint32_t sequence) {
  ++errors_;
  const std::uint8_t camera = static_cast<std::uint8_t>(0x80 | options_.address << 4);
  reply({camera, static_cast<std::uint8_t>(0x60 | socket), static_cast<std::uint8_t>(code),
         kTerminator},
        sequence);
}

void ViscaEmulator::handle_datagram(const Bytes& datagram) {
  const IpDecoded d = decode_ip(datagram);
  auto control_reply = [&](Bytes payload, PayloadType type, std::uint32_t sequence) {
    const Bytes out = encode_ip({type, sequence, std::move(payload)});
    ::sendto(fd_, out.data(), out.size(), 0, reinterpret_cast<const sockaddr*>(&peer_),
             sizeof peer_);
  };
  if (!d.packet) {
    ++errors_;
    control_reply({0x0F, 0x02}, PayloadType::control, 0);  // abnormal message
    return;
  }
  switch (d.packet->type) {
    case PayloadType::control:
      if (d.packet->payload == Bytes{kControlReset}) {
        ++resets_;
        control_reply({kControlAck}, PayloadType::control_reply, d.packet->sequence);
      } else {
        ++errors_;
        control_reply({0x0F, 0x02}, PayloadType::control, d.packet->sequence);
      }
      return;
    case PayloadType::command:
    case PayloadType::inquiry:
      handle(d.packet->payload, d.packet->sequence);
      return;
    default:
      ++errors_;
      control_reply({0x0F, 0x02}, PayloadType::control, d.packet->sequence);
  }
}

void ViscaEmulator::handle(const Bytes& m, std::uint32_t sequence) {
  const std::uint8_t camera = static_cast<std::uint8_t>(0x80 | options_.address << 4);
  if (m == if_clear_broadcast()) {
    ++resets_;
    pan_tilt_owed_.reset();
    zoom_owed_.reset();
    if (udp_) {
      reply({camera, 0x50, kTerminator}, sequence);
    } else {
      reply(m, sequence);  // passed on round the chain, back to the controller
    }
    return;
  }
  if (m.size() < 3 || m.front() != (0x80 | options_.address)) {
    if (m.front() != 0x88) return;  // for another camera on the chain
    reply_error(0, ErrorCode::syntax, sequence);
    return;
  }
  const Bytes pan_tilt_inquiry = pan_tilt_position_inquiry(options_.address);
  const Bytes zoom_inquiry = zoom_position_inquiry(options_.address);
  if (m == pan_tilt_inquiry) {
    Bytes out{camera, 0x50};
    put_nibbles(out, static_cast<std::uint16_t>(static_cast<std::int16_t>(std::lround(pan_))));
    put_nibbles(out, static_cast<std::uint16_t>(static_cast<std::int16_t>(std::lround(tilt_))));
    out.push_back(kTerminator);
    reply(out, sequence);
    return;
  }
  if (m == zoom_inquiry) {
    Bytes out{camera, 0x50};
    put_nibbles(out, static_cast<std::uint16_t>(std::lround(zoom_)));
    out.push_back(kTerminator);
    reply(out, sequence);
    return;
  }
  if (m.size() == 5 && m[1] == 0x01 && m[2] == 0x00 && m[3] == 0x01) {  // IF_Clear to this one
    ++resets_;
    pan_tilt_owed_.reset();
    zoom_owed_.reset();
    reply({camera, 0x50, kTerminator}, sequence);
    return;
  }
  if (m.size() == 15 && m[1] == 0x01 && m[2] == 0x06 && m[3] == 0x02) {
    const int vv = m[4];
    const int ww = m[5];
    const auto pan = nibbles(m, 6);
    const auto tilt = nibbles(m, 10);
    if (vv < 1 || vv > kMaxPanSpeed || ww < 1 || ww > kMaxTiltSpeed || !pan || !tilt) {
      return reply_error(0, ErrorCode::syntax, sequence);
    }
    const int p = static_cast<std::int16_t>(*pan);
    const int t = static_cast<std::int16_t>(*tilt);
    if (p < options_.pan_min || p > options_.pan_max || t < options_.tilt_min ||
        t > options_.tilt_max) {
      return reply_error(1, ErrorCode::not_executable, sequence);
    }
    ++commands_;
    reply({camera, 0x41, kTerminator}, sequence);
    target_.pan = p;
    target_.tilt = t;
    pan_rate_ = options_.pan_speed_deg_s / options_.deg_per_unit * vv / kMaxPanSpeed;
    tilt_rate_ = options_.tilt_speed_deg_s / options_.deg_per_unit * ww / kMaxTiltSpeed;
    pan_tilt_owed_ = sequence;  // a motion in progress is replaced; its completion is not sent
    return;
  }
  if (m.size() == 9 && m[1] == 0x01 && m[2] == 0x04 && m[3] == 0x47) {
    const auto zoom = nibbles(m, 4);
    if (!zoom) return reply_error(0, ErrorCode::syntax, sequence);
    if (*zoom > options_.zoom_max) return reply_error(2, ErrorCode::not_executable, sequence);
    ++commands_;
    reply({camera, 0x42, kTerminator}, sequence);
    target_.zoom = *zoom;
    zoom_owed_ = sequence;
    return;
  }
  reply_error(0, ErrorCode::syntax, sequence);
}

}  // namespace lookout::visca::testing
