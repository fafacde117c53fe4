// The VISCA codec against bytes worked out by hand from Sony's command list.
#include <gtest/gtest.h>

#include <stdexcept>

#include "drivers/ptz_visca/visca.hpp"

namespace lookout::visca {
namespace {

using B = Bytes;

TEST(ViscaCommands, PanTiltAbsoluteIsByteExact) {
  // Camera 1 (header 81), pan speed 18, tilt speed 14; pan -2267 = F725h (the EVI-D70's -170
  // degrees) as 0F 07 02 05, tilt 1200 = 04B0h (+90 degrees) as 00 04 0B 00; then FF.
  EXPECT_EQ(pan_tilt_absolute(1, 0x18, 0x14, -2267, 1200),
            (B{0x81, 0x01, 0x06, 0x02, 0x18, 0x14, 0x0F, 0x07, 0x02, 0x05, 0x00, 0x04, 0x0B, 0x00,
               0xFF}));
  // Camera 3 (83), slowest speeds; pan -1 = FFFFh, tilt 0.
  EXPECT_EQ(pan_tilt_absolute(3, 1, 1, -1, 0), (B{0x83, 0x01, 0x06, 0x02, 0x01, 0x01, 0x0F, 0x0F,
                                                  0x0F, 0x0F, 0x00, 0x00, 0x00, 0x00, 0xFF}));
}

TEST(ViscaCommands, ZoomDirectIsByteExact) {
  // 4000h, the optical tele end: 0p 0q 0r 0s = 04 00 00 00.
  EXPECT_EQ(zoom_direct(1, 0x4000), (B{0x81, 0x01, 0x04, 0x47, 0x04, 0x00, 0x00, 0x00, 0xFF}));
  // Camera 2, 16A1h: 01 06 0A 01.
  EXPECT_EQ(zoom_direct(2, 0x16A1), (B{0x82, 0x01, 0x04, 0x47, 0x01, 0x06, 0x0A, 0x01, 0xFF}));
}

TEST(ViscaCommands, InquiriesAndBroadcastsAreByteExact) {
  EXPECT_EQ(pan_tilt_position_inquiry(1), (B{0x81, 0x09, 0x06, 0x12, 0xFF}));
  EXPECT_EQ(zoom_position_inquiry(7), (B{0x87, 0x09, 0x04, 0x47, 0xFF}));
  EXPECT_EQ(if_clear_broadcast(), (B{0x88, 0x01, 0x00, 0x01, 0xFF}));
  EXPECT_EQ(address_set_broadcast(), (B{0x88, 0x30, 0x01, 0xFF}));
}

TEST(ViscaCommands, RefusesBadAddressAndSpeed) {
  EXPECT_THROW(zoom_direct(0, 0), std::invalid_argument);
  EXPECT_THROW(zoom_direct(8, 0), std::invalid_argument);
  EXPECT_THROW(pan_tilt_absolute(1, 0, 1, 0, 0), std::invalid_argument);
  EXPECT_THROW(pan_tilt_absolute(1, 0x19, 1, 0, 0), std::invalid_argument);
  EXPECT_THROW(pan_tilt_absolute(1, 1, 0x18, 0, 0), std::invalid_argument);
}

TEST(ViscaReplies, AckAndCompletion) {
  const auto ack = parse_reply(B{0x90, 0x41, 0xFF});
  ASSERT_TRUE(ack);
  EXPECT_EQ(ack->kind, ReplyKind::ack);
  EXPECT_EQ(ack->address, 1);
  EXPECT_EQ(ack->socket, 1);
  const auto done = parse_reply(B{0xB0, 0x52, 0xFF});  // camera 3, socket 2
  ASSERT_TRUE(done);
  EXPECT_EQ(done->kind, ReplyKind::completion);
  EXPECT_EQ(done->address, 3);
  EXPECT_EQ(done->socket, 2);
  EXPECT_TRUE(done->data.empty());
}

TEST(ViscaReplies, PositionAnswersRoundTripTheCommandsNibbles) {
  // The answer carries the command's position nibbles after 90 50.
  const B command = pan_tilt_absolute(1, 1, 1, -1234, 567);
  B answer{0x90, 0x50};
  answer.insert(answer.end(), command.begin() + 6, command.end());  // 8 nibbles and FF
  const auto reply = parse_reply(answer);
  ASSERT_TRUE(reply);
  const auto pt = pan_tilt_position_of(*reply);
  ASSERT_TRUE(pt);
  EXPECT_EQ(pt->pan, -1234);
  EXPECT_EQ(pt->tilt, 567);
  EXPECT_FALSE(zoom_position_of(*reply));

  const auto zoom = parse_reply(B{0x90, 0x50, 0x03, 0x0A, 0x0B, 0x0C, 0xFF});
  ASSERT_TRUE(zoom);
  EXPECT_EQ(zoom_position_of(*zoom), std::optional<std::uint16_t>(0x3ABC));
  EXPECT_FALSE(pan_tilt_position_of(*zoom));
  // A byte above 0F is no nibble.
  const auto bad = parse_reply(B{0x90, 0x50, 0x10, 0x00, 0x00, 0x00, 0xFF});
  ASSERT_TRUE(bad);
  EXPECT_FALSE(zoom_position_of(*bad));
}

TEST(ViscaReplies, EveryErrorCode) {
  struct Case {
    B bytes;
    int socket;
    ErrorCode code;
    const char* text;
  };
  const Case cases[] = {
      {{0x90, 0x60, 0x02, 0xFF}, 0, ErrorCode::syntax, "syntax error"},
      {{0x90, 0x60, 0x03, 0xFF}, 0, ErrorCode::buffer_full, "command buffer full"},
      {{0x90, 0x61, 0x04, 0xFF}, 1, ErrorCode::cancelled, "command cancelled"},
      {{0x90, 0x62, 0x05, 0xFF}, 2, ErrorCode::no_socket, "no socket (nothing to cancel)"},
      {{0x90, 0x61, 0x41, 0xFF}, 1, ErrorCode::not_executable, "command not executable"},
  };
  for (const Case& c : cases) {
    const auto reply = parse_reply(c.bytes);
    ASSERT_TRUE(reply);
    EXPECT_EQ(reply->kind, ReplyKind::error);
    EXPECT_EQ(reply->socket, c.socket);
    EXPECT_EQ(reply->error, static_cast<std::uint8_t>(c.code));
    EXPECT_EQ(to_string(c.code), c.text);
  }
  EXPECT_EQ(to_string(static_cast<ErrorCode>(0x7A)), "error 0x7a");
}

TEST(ViscaReplies, BroadcastAndMalformed) {
  const auto clear = parse_reply(if_clear_broadcast());
  ASSERT_TRUE(clear);
  EXPECT_EQ(clear->kind, ReplyKind::broadcast);
  EXPECT_EQ(clear->data, (B{0x01, 0x00, 0x01}));

  std::string why;
  EXPECT_FALSE(parse_reply(B{0x90, 0xFF}, &why));
  EXPECT_NE(why.find("3..16"), std::string::npos) << why;
  EXPECT_FALSE(parse_reply(B{0x90, 0x41, 0x00}, &why));
  EXPECT_NE(why.find("FF"), std::string::npos) << why;
  EXPECT_FALSE(parse_reply(B{0x10, 0x41, 0xFF}, &why));
  EXPECT_FALSE(parse_reply(B{0x81, 0x41, 0xFF}, &why));  // to camera 1, not from one
  EXPECT_NE(why.find("controller"), std::string::npos) << why;
  EXPECT_FALSE(parse_reply(B{0x90, 0x60, 0xFF}, &why));  // error without a code
  EXPECT_FALSE(parse_reply(B(17, 0x01), &why));
}

TEST(ViscaStream, SplitChunksMakeWholeMessages) {
  StreamDecoder d;
  EXPECT_TRUE(d.feed(B{0x90}).empty());
  EXPECT_TRUE(d.feed(B{0x41}).empty());
  auto out = d.feed(B{0xFF, 0x90, 0x51});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0], (B{0x90, 0x41, 0xFF}));
  EXPECT_EQ(d.buffered(), 2u);
  out = d.feed(B{0xFF, 0x90, 0x50, 0x01, 0x02, 0x03, 0x04, 0xFF});
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0], (B{0x90, 0x51, 0xFF}));
  EXPECT_EQ(out[1], (B{0x90, 0x50, 0x01, 0x02, 0x03, 0x04, 0xFF}));
  EXPECT_EQ(d.discarded(), 0u);
  EXPECT_EQ(d.buffered(), 0u);
}

TEST(ViscaStream, OneByteAtATime) {
  const B stream{0x90, 0x41, 0xFF, 0x90, 0x60, 0x02, 0xFF, 0x90, 0x51, 0xFF};
  StreamDecoder d;
  std::vector<Bytes> all;
  for (std::uint8_t b : stream) {
    for (auto& m : d.feed(std::span<const std::uint8_t>(&b, 1))) all.push_back(m);
  }
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[1], (B{0x90, 0x60, 0x02, 0xFF}));
}

TEST(ViscaStream, ResyncsAfterGarbage) {
  StreamDecoder d;
  // Line noise, then a reply cut off by a new header, an FF alone, a too-short 90 FF.
  const auto out = d.feed(
      B{0x00, 0x13, 0x7F, 0x90, 0x50, 0x01, 0x90, 0x41, 0xFF, 0xFF, 0x90, 0xFF, 0x90, 0x51, 0xFF});
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0], (B{0x90, 0x41, 0xFF}));
  EXPECT_EQ(out[1], (B{0x90, 0x51, 0xFF}));
  EXPECT_EQ(d.discarded(), 3u + 3u + 1u + 2u);
}

TEST(ViscaStream, OverlongMessageIsDroppedAndTheBufferStaysBounded) {
  StreamDecoder d;
  B junk{0x90};
  junk.insert(junk.end(), 40, 0x01);  // no FF for 41 bytes
  EXPECT_TRUE(d.feed(junk).empty());
  EXPECT_LE(d.buffered(), kMaxMessage);
  // The overlong message's tail up to its FF is dropped too, then decoding resumes.
  const auto out = d.feed(B{0x02, 0xFF, 0x90, 0x41, 0xFF});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0], (B{0x90, 0x41, 0xFF}));
  EXPECT_EQ(d.discarded(), 43u);
  // A full 16-byte message still passes.
  B longest{0x90, 0x50};
  longest.insert(longest.end(), 13, 0x00);
  longest.push_back(0xFF);
  ASSERT_EQ(longest.size(), kMaxMessage);
  const auto ok = d.feed(longest);
  ASSERT_EQ(ok.size(), 1u);
  EXPECT_EQ(ok[0], longest);
}

}  // namespace
}  // namespace lookout::visca
