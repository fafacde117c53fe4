// VISCA over IP (Sony's framing for UDP port 52381): each datagram is an 8-byte header, then one
// VISCA message or control payload. The header, big-endian: payload type (2 bytes), payload
// length (2 bytes, 1..16), sequence number (4 bytes; the camera echoes the controller's in its
// reply, and a control RESET sets it back to 0). Pure: no sockets here.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "drivers/ptz_visca/visca.hpp"

namespace lookout::visca {

inline constexpr std::uint16_t kViscaIpPort = 52381;
inline constexpr std::size_t kIpHeaderSize = 8;
inline constexpr std::size_t kMaxIpPayload = 16;

enum class PayloadType : std::uint16_t {
  command = 0x0100,
  inquiry = 0x0110,
  reply = 0x0111,
  device_setting = 0x0120,
  control = 0x0200,
  control_reply = 0x0201,
};

// Control payloads: RESET (01) from the controller, its acknowledgement (01) in a control reply;
// a camera reports a bad sequence number (0F 01) or message type (0F 02) as a control command.
inline constexpr std::uint8_t kControlReset = 0x01;
inline constexpr std::uint8_t kControlAck = 0x01;

struct IpPacket {
  PayloadType type = PayloadType::command;
  std::uint32_t sequence = 0;
  Bytes payload;
};

// The datagram; throws std::invalid_argument when the payload is empty, over 16 bytes, or a
// VISCA message (command, inquiry, reply, device setting) that does not end with FF.
Bytes encode_ip(const IpPacket& packet);

// A datagram as a packet, or why it is not one.
struct IpDecoded {
  std::optional<IpPacket> packet;
  std::string error;
};
IpDecoded decode_ip(std::span<const std::uint8_t> datagram);

// The control command that resets the camera's sequence counter (its own sequence is ignored).
IpPacket reset_sequence(std::uint32_t sequence = 0);

// Why a payload of this type is not acceptable, empty when it is.
std::string payload_problem(PayloadType type, std::span<const std::uint8_t> payload);

}  // namespace lookout::visca
