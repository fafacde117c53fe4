// The VISCA protocol of Sony's pan/tilt/zoom cameras, as bytes: the commands the head driver
// sends, the replies it reads, and a decoder that cuts a serial port's byte stream into messages.
// Pure: no I/O, no DDS; the driver component owns the port or socket.
//
// A message is a header byte (bit 7 set: 1SSS0RRR, sender and receiver address), up to 14
// bytes, and the terminator FF; at most 16 bytes in all. The controller is address 0, cameras
// are 1..7, and 8 in the receiver bits is a broadcast. Multi-byte values travel one nibble a
// byte (0p 0q 0r 0s), most significant first.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace lookout::visca {

using Bytes = std::vector<std::uint8_t>;

inline constexpr std::uint8_t kTerminator = 0xFF;
inline constexpr std::size_t kMaxMessage = 16;
// Pan-tiltDrive speeds, as the EVI-D70 takes them (01 slowest).
inline constexpr int kMaxPanSpeed = 0x18;
inline constexpr int kMaxTiltSpeed = 0x17;

// Commands to camera `address` (1..7); each throws std::invalid_argument on an address or speed
// out of range.
// Pan-tiltDrive AbsolutePosition: 8x 01 06 02 VV WW 0Y 0Y 0Y 0Y 0Z 0Z 0Z 0Z FF, VV the pan
// speed, WW the tilt speed, Y the pan and Z the tilt position (signed 16-bit).
Bytes pan_tilt_absolute(int address, int pan_speed, int tilt_speed, std::int16_t pan,
                        std::int16_t tilt);
// CAM_Zoom Direct: 8x 01 04 47 0p 0q 0r 0s FF.
Bytes zoom_direct(int address, std::uint16_t position);
// Pan-tiltPosInq: 8x 09 06 12 FF; CAM_ZoomPosInq: 8x 09 04 47 FF.
Bytes pan_tilt_position_inquiry(int address);
Bytes zoom_position_inquiry(int address);
// IF_Clear to every camera on the chain (88 01 00 01 FF): empties their command buffers, as
// after a controller restart.
Bytes if_clear_broadcast();
// AddressSet (88 30 01 FF): the first camera takes address 1, the next 2, and so on.
Bytes address_set_broadcast();

enum class ReplyKind {
  ack,         // x0 4y FF: command taken into socket y
  completion,  // x0 5y ... FF: done, or an inquiry's answer (y is 0, the data follows)
  error,       // x0 6y 0z FF
  broadcast,   // 88 ... FF: a broadcast passed back round the chain (IF_Clear, AddressSet)
  other,       // well formed, none of the above (x0 38 FF, network change, among them)
};

// The error codes of an error reply.
enum class ErrorCode : std::uint8_t {
  syntax = 0x02,
  buffer_full = 0x03,  // both sockets busy
  cancelled = 0x04,
  no_socket = 0x05,  // a cancel for an empty socket
  not_executable = 0x41,
};
// "syntax error", "command buffer full", ...; "error 0x.." for a code VISCA does not list.
std::string to_string(ErrorCode code);

struct Reply {
  ReplyKind kind = ReplyKind::other;
  int address = 0;  // the camera that sent it (1..7); 0 for a broadcast
  int socket = 0;
  std::uint8_t error = 0;  // the error code of an error reply (an ErrorCode, if VISCA lists it)
  Bytes data;              // the bytes between the kind byte and FF
};

// One whole message (header to FF) as a reply; nullopt, with the reason in `why`, when it is
// not one: too short or long, no terminator, a header not from a camera to the controller.
std::optional<Reply> parse_reply(std::span<const std::uint8_t> message, std::string* why = nullptr);

// Pan-tiltPosInq's answer (y0 50 0w 0w 0w 0w 0z 0z 0z 0z FF), in the camera's units.
struct PanTiltPosition {
  std::int16_t pan = 0;
  std::int16_t tilt = 0;
};
std::optional<PanTiltPosition> pan_tilt_position_of(const Reply& reply);
// CAM_ZoomPosInq's answer (y0 50 0p 0q 0r 0s FF).
std::optional<std::uint16_t> zoom_position_of(const Reply& reply);

// Cuts a byte stream, in whatever chunks a serial port delivers it, into whole messages.
// A message starts at a byte with bit 7 set and ends at FF. Every other byte of the replies the
// driver asks for is below 80, so a header byte inside a message means the message was cut off:
// its bytes are dropped and the new one starts. Bytes before a header, a message longer than 16
// bytes and its rest up to the next header or FF are dropped too, so the buffer never holds more
// than one message.
class StreamDecoder {
 public:
  // Whole messages the chunk completes, oldest first.
  std::vector<Bytes> feed(std::span<const std::uint8_t> chunk);
  // Bytes dropped so far while resynchronizing.
  std::size_t discarded() const { return discarded_; }
  // Bytes of the message not yet terminated.
  std::size_t buffered() const { return partial_.size(); }

 private:
  void drop_partial();

  Bytes partial_;
  bool skipping_ = false;  // inside an overlong message: drop up to its end
  std::size_t discarded_ = 0;
};

}  // namespace lookout::visca
