#include "drivers/ptz_visca/visca_ip.hpp"

#include <stdexcept>

namespace lookout::visca {
namespace {

bool is_known(std::uint16_t type) {
  switch (static_cast<PayloadType>(type)) {
    case PayloadType::command:
    case PayloadType::inquiry:
    case PayloadType::reply:
    case PayloadType::device_setting:
    case PayloadType::control:
    case PayloadType::control_reply:
      return true;
  }
  return false;
}

bool carries_visca(PayloadType type) {
  return type != PayloadType::control && type != PayloadType::control_reply;
}

std::string hex4(std::uint16_t v) {
  static constexpr char digits[] = "0123456789ABCDEF";
  std::string s = "0x";
  for (int shift = 12; shift >= 0; shift -= 4) s += digits[(v >> shift) & 0x0F];
  return s;
}

}  // namespace

std::string payload_problem(PayloadType type, std::span<const std::uint8_t> payload) {
  if (payload.empty() || payload.size() > kMaxIpPayload) {
    return "payload of " + std::to_string(payload.size()) + " bytes, VISCA over IP carries 1..16";
  }
  if (carries_visca(type) && payload.back() != kTerminator) {
    return "a VISCA payload (type " + hex4(static_cast<std::uint16_t>(type)) + ") must end with FF";
  }
  return {};
}

Bytes encode_ip(const IpPacket& packet) {
  if (const std::string problem = payload_problem(packet.type, packet.payload); !problem.empty()) {
    throw std::invalid_argument("visca over ip: " + problem);
  }
  // Byte by byte into a reserved buffer: GCC 12 misreads an insert after a list-initialized
  // vector as out of bounds (-Warray-bounds).
  const auto type = static_cast<std::uint16_t>(packet.type);
  const auto length = static_cast<std::uint16_t>(packet.payload.size());
  Bytes out;
  out.reserve(kIpHeaderSize + packet.payload.size());
  out.push_back(static_cast<std::uint8_t>(type >> 8));
  out.push_back(static_cast<std::uint8_t>(type));
  out.push_back(static_cast<std::uint8_t>(length >> 8));
  out.push_back(static_cast<std::uint8_t>(length));
  for (int shift = 24; shift >= 0; shift -= 8) {
    out.push_back(static_cast<std::uint8_t>(packet.sequence >> shift));
  }
  for (std::uint8_t b : packet.payload) out.push_back(b);
  return out;
}

IpDecoded decode_ip(std::span<const std::uint8_t> datagram) {
  IpDecoded out;
  if (datagram.size() < kIpHeaderSize) {
    out.error = "datagram of " + std::to_string(datagram.size()) +
                " bytes is shorter than the 8-byte header";
    return out;
  }
  if (datagram.size() > kIpHeaderSize + kMaxIpPayload) {
    out.error = "datagram of " + std::to_string(datagram.size()) +
                " bytes is longer than a header and 16 payload bytes";
    return out;
  }
  const auto type = static_cast<std::uint16_t>(datagram[0] << 8 | datagram[1]);
  const auto length = static_cast<std::uint16_t>(datagram[2] << 8 | datagram[3]);
  if (!is_known(type)) {
    out.error = "unknown payload type " + hex4(type);
    return out;
  }
  const auto payload = datagram.subspan(kIpHeaderSize);
  if (length != payload.size()) {
    out.error = "the header says " + std::to_string(length) + " payload bytes, the datagram has " +
                std::to_string(payload.size());
    return out;
  }
  if (std::string problem = payload_problem(static_cast<PayloadType>(type), payload);
      !problem.empty()) {
    out.error = std::move(problem);
    return out;
  }
  IpPacket packet;
  packet.type = static_cast<PayloadType>(type);
  packet.sequence = static_cast<std::uint32_t>(datagram[4]) << 24 |
                    static_cast<std::uint32_t>(datagram[5]) << 16 |
                    static_cast<std::uint32_t>(datagram[6]) << 8 | datagram[7];
  packet.payload.assign(payload.begin(), payload.end());
  out.packet = std::move(packet);
  return out;
}

IpPacket reset_sequence(std::uint32_t sequence) {
  return {PayloadType::control, sequence, {kControlReset}};
}

}  // namespace lookout::visca
