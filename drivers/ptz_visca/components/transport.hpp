// The byte pipes to a VISCA camera: a serial port (RS-232/RS-422 through a tty, raw 8N1) and
// VISCA over IP (UDP, the 8-byte header with sequence numbers). The head driver speaks VISCA
// messages through one interface, so its logic runs, and is tested, over either. Each transport
// also owns its start-of-session reset: IF_Clear on serial, a sequence RESET over IP.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "drivers/ptz_visca/visca.hpp"
#include "drivers/ptz_visca/visca_ip.hpp"

namespace lookout::visca {

// An I/O failure of the port or socket (cannot open, write failed, device gone): the driver
// closes the transport and opens it again later.
class TransportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What arrived from the camera.
struct Incoming {
  enum class Kind {
    message,     // a VISCA message (header to FF), not yet parsed
    reset_done,  // the camera answered the reset (IF_Clear came back; RESET acknowledged)
    bad,         // bytes that are no message: `problem` says why
  };
  Kind kind = Kind::message;
  Bytes message;
  std::string problem;
};

class Transport {
 public:
  virtual ~Transport() = default;
  // "serial /dev/ttyUSB0 at 9600 baud", "udp 192.168.0.100:52381".
  virtual std::string describe() const = 0;
  // Throws TransportError. Opening an open transport reopens it.
  virtual void open() = 0;
  virtual void close() = 0;
  virtual bool is_open() const = 0;
  // Sends one VISCA message; `inquiry` tells VISCA over IP which payload type it is. Throws
  // TransportError.
  virtual void send(const Bytes& message, bool inquiry) = 0;
  // Sends the start-of-session reset; its answer comes as Incoming::Kind::reset_done.
  virtual void send_reset() = 0;
  // Waits up to `timeout` for input and returns what it completes (empty when nothing came).
  // Throws TransportError.
  virtual std::vector<Incoming> receive(std::chrono::milliseconds timeout) = 0;
};

// Raw 8N1 through termios on a tty (a USB serial adapter, a pseudo-terminal).
class SerialTransport : public Transport {
 public:
  // `baud` is one of 9600, 19200, 38400, 57600, 115200 (throws std::invalid_argument otherwise).
  SerialTransport(std::string device, int baud);
  ~SerialTransport() override;

  std::string describe() const override;
  void open() override;
  void close() override;
  bool is_open() const override { return fd_ >= 0; }
  void send(const Bytes& message, bool inquiry) override;
  void send_reset() override;
  std::vector<Incoming> receive(std::chrono::milliseconds timeout) override;

  static bool supported_baud(int baud);

 private:
  void write_all(const Bytes& bytes);

  std::string device_;
  int baud_;
  int fd_ = -1;
  StreamDecoder decoder_;
  std::size_t reported_discarded_ = 0;
};

// VISCA over IP: one UDP socket connected to the camera's address and port.
class UdpTransport : public Transport {
 public:
  UdpTransport(std::string address, std::uint16_t port);
  ~UdpTransport() override;

  std::string describe() const override;
  void open() override;
  void close() override;
  bool is_open() const override { return fd_ >= 0; }
  void send(const Bytes& message, bool inquiry) override;
  void send_reset() override;
  std::vector<Incoming> receive(std::chrono::milliseconds timeout) override;

 private:
  void send_packet(const IpPacket& packet);

  std::string address_;
  std::uint16_t port_;
  int fd_ = -1;
  // The controller's sequence number: RESET sets the camera's back to 0, each message after it
  // takes the next one.
  std::uint32_t sequence_ = 0;
};

}  // namespace lookout::visca
