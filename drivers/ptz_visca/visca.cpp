#include "drivers/ptz_visca/visca.hpp"

#include <sstream>
#include <stdexcept>

namespace lookout::visca {
namespace {

void require(bool ok, const char* what, int value, const char* rule) {
  if (ok) return;
  std::ostringstream s;
  s << "visca: " << what << " " << value << " " << rule;
  throw std::invalid_argument(s.str());
}

std::uint8_t header_to(int address) {
  require(address >= 1 && address <= 7, "camera address", address, "must be in 1..7");
  return static_cast<std::uint8_t>(0x80 | address);
}

// Appends the four nibbles of `value`, most significant first.
void put_nibbles(Bytes& out, std::uint16_t value) {
  for (int shift = 12; shift >= 0; shift -= 4) {
    out.push_back(static_cast<std::uint8_t>((value >> shift) & 0x0F));
  }
}

// The 16-bit value of four nibble bytes; nullopt when a byte is above 0F.
std::optional<std::uint16_t> get_nibbles(std::span<const std::uint8_t> in) {
  std::uint16_t value = 0;
  for (std::uint8_t b : in) {
    if (b > 0x0F) return std::nullopt;
    value = static_cast<std::uint16_t>((value << 4) | b);
  }
  return value;
}

std::optional<Reply> refuse(std::string* why, std::string reason) {
  if (why != nullptr) *why = std::move(reason);
  return std::nullopt;
}

}  // namespace

Bytes pan_tilt_absolute(int address, int pan_speed, int tilt_speed, std::int16_t pan,
                        std::int16_t tilt) {
  require(pan_speed >= 1 && pan_speed <= kMaxPanSpeed, "pan speed", pan_speed,
          "must be in 1..24 (0x01..0x18)");
  require(tilt_speed >= 1 && tilt_speed <= kMaxTiltSpeed, "tilt speed", tilt_speed,
          "must be in 1..23 (0x01..0x17)");
  Bytes out{header_to(address),
            0x01,
            0x06,
            0x02,
            static_cast<std::uint8_t>(pan_speed),
            static_cast<std::uint8_t>(tilt_speed)};
  // Two's complement on the wire: -1 is 0F 0F 0F 0F.
  put_nibbles(out, static_cast<std::uint16_t>(pan));
  put_nibbles(out, static_cast<std::uint16_t>(tilt));
  out.push_back(kTerminator);
  return out;
}

Bytes zoom_direct(int address, std::uint16_t position) {
  Bytes out{header_to(address), 0x01, 0x04, 0x47};
  put_nibbles(out, position);
  out.push_back(kTerminator);
  return out;
}

Bytes pan_tilt_position_inquiry(int address) {
  return {header_to(address), 0x09, 0x06, 0x12, kTerminator};
}

Bytes zoom_position_inquiry(int address) {
  return {header_to(address), 0x09, 0x04, 0x47, kTerminator};
}

Bytes if_clear_broadcast() {
  return {0x88, 0x01, 0x00, 0x01, kTerminator};
}

Bytes address_set_broadcast() {
  return {0x88, 0x30, 0x01, kTerminator};
}

std::string to_string(ErrorCode code) {
  switch (code) {
    case ErrorCode::syntax:
      return "syntax error";
    case ErrorCode::buffer_full:
      return "command buffer full";
    case ErrorCode::cancelled:
      return "command cancelled";
    case ErrorCode::no_socket:
      return "no socket (nothing to cancel)";
    case ErrorCode::not_executable:
      return "command not executable";
  }
  std::ostringstream s;
  s << "error 0x" << std::hex << static_cast<int>(code);
  return s.str();
}

std::optional<Reply> parse_reply(std::span<const std::uint8_t> message, std::string* why) {
  if (message.size() < 3 || message.size() > kMaxMessage) {
    return refuse(why, "a message is 3..16 bytes, this one " + std::to_string(message.size()));
  }
  if (message.back() != kTerminator) return refuse(why, "the message does not end with FF");
  const std::uint8_t header = message.front();
  if ((header & 0x80) == 0 || header == kTerminator) {
    return refuse(why, "the first byte is not a header (bit 7 clear)");
  }
  for (std::size_t i = 1; i + 1 < message.size(); ++i) {
    if (message[i] == kTerminator) return refuse(why, "FF inside the message");
  }
  Reply reply;
  const auto body = message.subspan(1, message.size() - 2);
  if (header == 0x88) {
    reply.kind = ReplyKind::broadcast;
    reply.data.assign(body.begin(), body.end());
    return reply;
  }
  // A camera's reply is addressed to the controller: 1SSS 0000 with SSS the camera.
  const int sender = (header >> 4) & 0x07;
  if ((header & 0x0F) != 0 || sender == 0) {
    return refuse(why, "the header is not from a camera to the controller");
  }
  reply.address = sender;
  const std::uint8_t kind = body[0];
  reply.socket = kind & 0x0F;
  reply.data.assign(body.begin() + 1, body.end());
  switch (kind & 0xF0) {
    case 0x40:
      reply.kind = reply.data.empty() ? ReplyKind::ack : ReplyKind::other;
      break;
    case 0x50:
      reply.kind = ReplyKind::completion;
      break;
    case 0x60:
      if (reply.data.size() != 1) return refuse(why, "an error reply carries one code byte");
      reply.kind = ReplyKind::error;
      reply.error = reply.data[0];
      break;
    default:
      reply.kind = ReplyKind::other;
      reply.socket = 0;
      reply.data.assign(body.begin(), body.end());
  }
  return reply;
}

std::optional<PanTiltPosition> pan_tilt_position_of(const Reply& reply) {
  if (reply.kind != ReplyKind::completion || reply.data.size() != 8) return std::nullopt;
  const auto data = std::span<const std::uint8_t>(reply.data);
  const auto pan = get_nibbles(data.first(4));
  const auto tilt = get_nibbles(data.last(4));
  if (!pan || !tilt) return std::nullopt;
  return PanTiltPosition{static_cast<std::int16_t>(*pan), static_cast<std::int16_t>(*tilt)};
}

std::optional<std::uint16_t> zoom_position_of(const Reply& reply) {
  if (reply.kind != ReplyKind::completion || reply.data.size() != 4) return std::nullopt;
  return get_nibbles(reply.data);
}

std::vector<Bytes> StreamDecoder::feed(std::span<const std::uint8_t> chunk) {
  std::vector<Bytes> out;
  for (std::uint8_t b : chunk) {
    const bool header = (b & 0x80) != 0 && b != kTerminator;
    if (skipping_) {
      if (!header) {
        ++discarded_;
        if (b == kTerminator) skipping_ = false;
        continue;
      }
      skipping_ = false;
    }
    if (header) {
      drop_partial();  // a message cut off before its FF
      partial_.push_back(b);
      continue;
    }
    if (partial_.empty()) {  // garbage between messages
      ++discarded_;
      continue;
    }
    partial_.push_back(b);
    if (b == kTerminator) {
      if (partial_.size() >= 3) {
        out.push_back(std::move(partial_));
        partial_.clear();
      } else {
        drop_partial();  // 8x FF: no message is that short
      }
    } else if (partial_.size() >= kMaxMessage) {
      drop_partial();  // the 16th byte is not FF: too long
      skipping_ = true;
    }
  }
  return out;
}

void StreamDecoder::drop_partial() {
  discarded_ += partial_.size();
  partial_.clear();
}

}  // namespace lookout::visca
