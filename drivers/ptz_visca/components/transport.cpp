#include "drivers/ptz_visca/components/transport.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace lookout::visca {
namespace {

std::string errno_text() {
  return std::strerror(errno);
}

speed_t speed_of(int baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
  }
  return B0;
}

// Waits up to `timeout` for `fd` to be readable; false when it is not. EINTR counts as nothing.
// On a UDP socket POLLERR is an ICMP error (no one listening) that the next recv reports.
bool readable(int fd, std::chrono::milliseconds timeout, const std::string& what,
              bool socket = false) {
  pollfd p{fd, POLLIN, 0};
  const int n = ::poll(&p, 1, static_cast<int>(timeout.count()));
  if (n < 0) {
    if (errno == EINTR) return false;
    throw TransportError(what + ": poll failed: " + errno_text());
  }
  if (n == 0) return false;
  if (socket && (p.revents & POLLERR) != 0) return true;
  if ((p.revents & (POLLERR | POLLNVAL)) != 0) throw TransportError(what + ": the port failed");
  return (p.revents & (POLLIN | POLLHUP)) != 0;
}

}  // namespace

// --- serial ---

SerialTransport::SerialTransport(std::string device, int baud)
    : device_(std::move(device)), baud_(baud) {
  if (!supported_baud(baud)) {
    throw std::invalid_argument("serial baud " + std::to_string(baud) +
                                " is not one VISCA uses (9600, 19200, 38400, 57600, 115200)");
  }
}

SerialTransport::~SerialTransport() {
  close();
}

bool SerialTransport::supported_baud(int baud) {
  return speed_of(baud) != B0;
}

std::string SerialTransport::describe() const {
  return "serial " + device_ + " at " + std::to_string(baud_) + " baud";
}

void SerialTransport::open() {
  close();
  const int fd = ::open(device_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw TransportError(describe() + ": cannot open: " + errno_text());
  termios t{};
  if (::tcgetattr(fd, &t) != 0) {
    const std::string why = errno_text();
    ::close(fd);
    throw TransportError(describe() + ": not a serial port (tcgetattr: " + why + ")");
  }
  // Raw 8N1, no flow control, no modem lines: VISCA is binary and its cables carry no RTS/CTS.
  ::cfmakeraw(&t);
  t.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS | CSIZE);
  t.c_cflag |= CS8 | CLOCAL | CREAD;
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  ::cfsetispeed(&t, speed_of(baud_));
  ::cfsetospeed(&t, speed_of(baud_));
  if (::tcsetattr(fd, TCSANOW, &t) != 0) {
    const std::string why = errno_text();
    ::close(fd);
    throw TransportError(describe() + ": cannot set raw 8N1: " + why);
  }
  ::tcflush(fd, TCIOFLUSH);  // what a previous session left in the buffers
  fd_ = fd;
  decoder_ = StreamDecoder();
  reported_discarded_ = 0;
}

void SerialTransport::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void SerialTransport::write_all(const Bytes& bytes) {
  if (fd_ < 0) throw TransportError(describe() + ": not open");
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno == EAGAIN) {
        pollfd p{fd_, POLLOUT, 0};
        if (::poll(&p, 1, 1000) <= 0) throw TransportError(describe() + ": write timed out");
        continue;
      }
      throw TransportError(describe() + ": write failed: " + errno_text());
    }
    done += static_cast<std::size_t>(n);
  }
}

void SerialTransport::send(const Bytes& message, bool /*inquiry*/) {
  write_all(message);
}

void SerialTransport::send_reset() {
  write_all(if_clear_broadcast());
}

std::vector<Incoming> SerialTransport::receive(std::chrono::milliseconds timeout) {
  if (fd_ < 0) throw TransportError(describe() + ": not open");
  std::vector<Incoming> out;
  if (!readable(fd_, timeout, describe())) return out;
  std::uint8_t buffer[256];
  const ssize_t n = ::read(fd_, buffer, sizeof buffer);
  if (n < 0) {
    if (errno == EAGAIN || errno == EINTR) return out;
    throw TransportError(describe() + ": read failed: " + errno_text());
  }
  if (n == 0) return out;  // a pty whose other side is not open yet
  const Bytes if_clear = if_clear_broadcast();
  for (Bytes& m :
       decoder_.feed(std::span<const std::uint8_t>(buffer, static_cast<std::size_t>(n)))) {
    Incoming in;
    // IF_Clear passes round the chain and comes back unchanged.
    in.kind = m == if_clear ? Incoming::Kind::reset_done : Incoming::Kind::message;
    in.message = std::move(m);
    out.push_back(std::move(in));
  }
  if (decoder_.discarded() > reported_discarded_) {
    Incoming in;
    in.kind = Incoming::Kind::bad;
    in.problem = std::to_string(decoder_.discarded() - reported_discarded_) +
                 " bytes that are no VISCA message dropped";
    reported_discarded_ = decoder_.discarded();
    out.push_back(std::move(in));
  }
  return out;
}

// --- VISCA over IP ---

UdpTransport::UdpTransport(std::string address, std::uint16_t port)
    : address_(std::move(address)), port_(port) {
  if (address_.empty()) throw std::invalid_argument("VISCA over IP needs the camera's address");
  if (port_ == 0) throw std::invalid_argument("VISCA over IP port 0 is not a port");
}

UdpTransport::~UdpTransport() {
  close();
}

std::string UdpTransport::describe() const {
  return "udp " + address_ + ":" + std::to_string(port_);
}

void UdpTransport::open() {
  close();
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* found = nullptr;
  const std::string port = std::to_string(port_);
  if (const int rc = ::getaddrinfo(address_.c_str(), port.c_str(), &hints, &found); rc != 0) {
    throw TransportError(describe() + ": cannot resolve the address: " + ::gai_strerror(rc));
  }
  std::string why = "no address";
  for (addrinfo* a = found; a != nullptr; a = a->ai_next) {
    const int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) {
      why = errno_text();
      continue;
    }
    // Connected: the kernel drops datagrams from anyone but the camera.
    if (::connect(fd, a->ai_addr, a->ai_addrlen) != 0) {
      why = errno_text();
      ::close(fd);
      continue;
    }
    fd_ = fd;
    break;
  }
  ::freeaddrinfo(found);
  if (fd_ < 0) throw TransportError(describe() + ": cannot open a socket: " + why);
  sequence_ = 0;
}

void UdpTransport::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void UdpTransport::send_packet(const IpPacket& packet) {
  if (fd_ < 0) throw TransportError(describe() + ": not open");
  const Bytes datagram = encode_ip(packet);
  for (;;) {
    if (::send(fd_, datagram.data(), datagram.size(), 0) >= 0) return;
    // ECONNREFUSED: an earlier datagram found no one listening (ICMP); that is a camera not
    // answering, which the driver sees as no reply.
    if (errno == EINTR || errno == ECONNREFUSED) continue;
    throw TransportError(describe() + ": send failed: " + errno_text());
  }
}

void UdpTransport::send(const Bytes& message, bool inquiry) {
  send_packet({inquiry ? PayloadType::inquiry : PayloadType::command, sequence_++, message});
}

void UdpTransport::send_reset() {
  send_packet(reset_sequence(0));
  sequence_ = 0;
}

std::vector<Incoming> UdpTransport::receive(std::chrono::milliseconds timeout) {
  if (fd_ < 0) throw TransportError(describe() + ": not open");
  std::vector<Incoming> out;
  if (!readable(fd_, timeout, describe(), true)) return out;
  // Every datagram waiting, each read whole (a longer one is cut at the buffer and refused).
  for (;;) {
    std::uint8_t buffer[64];
    const ssize_t n = ::recv(fd_, buffer, sizeof buffer, MSG_DONTWAIT | MSG_TRUNC);
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR || errno == ECONNREFUSED) {
        break;
      }
      throw TransportError(describe() + ": receive failed: " + errno_text());
    }
    Incoming in;
    if (static_cast<std::size_t>(n) > sizeof buffer) {
      in.kind = Incoming::Kind::bad;
      in.problem = "datagram of " + std::to_string(n) + " bytes is longer than VISCA over IP's 24";
      out.push_back(std::move(in));
      continue;
    }
    const IpDecoded d =
        decode_ip(std::span<const std::uint8_t>(buffer, static_cast<std::size_t>(n)));
    if (!d.packet) {
      in.kind = Incoming::Kind::bad;
      in.problem = d.error;
    } else if (d.packet->type == PayloadType::reply) {
      in.message = d.packet->payload;
    } else if (d.packet->type == PayloadType::control_reply &&
               d.packet->payload == Bytes{kControlAck}) {
      in.kind = Incoming::Kind::reset_done;
    } else if (d.packet->type == PayloadType::control && d.packet->payload.size() == 2 &&
               d.packet->payload[0] == 0x0F) {
      in.kind = Incoming::Kind::bad;
      in.problem = d.packet->payload[1] == 0x01
                       ? "the camera reports a sequence number error (control 0F 01)"
                       : "the camera reports a message type error (control 0F 02)";
    } else {
      in.kind = Incoming::Kind::bad;
      char type[8];
      std::snprintf(type, sizeof type, "%04X", static_cast<unsigned>(d.packet->type));
      in.problem = std::string("unexpected packet of type 0x") + type + " from the camera";
    }
    out.push_back(std::move(in));
  }
  return out;
}

}  // namespace lookout::visca
