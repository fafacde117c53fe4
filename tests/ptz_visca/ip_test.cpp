// VISCA over IP framing: the 8-byte header, worked out by hand, and the packets it must refuse.
#include <gtest/gtest.h>

#include <stdexcept>

#include "drivers/ptz_visca/visca_ip.hpp"

namespace lookout::visca {
namespace {

using B = Bytes;

TEST(ViscaIp, CommandHeaderIsByteExact) {
  // Type 0100h, length 0009h, sequence 01020304h, then CAM_Zoom Direct 4000h.
  const B datagram = encode_ip({PayloadType::command, 0x01020304, zoom_direct(1, 0x4000)});
  EXPECT_EQ(datagram, (B{0x01, 0x00, 0x00, 0x09, 0x01, 0x02, 0x03, 0x04, 0x81, 0x01, 0x04, 0x47,
                         0x04, 0x00, 0x00, 0x00, 0xFF}));
}

TEST(ViscaIp, ResetSequenceIsByteExact) {
  // Control (0200h), one byte, sequence 0, RESET (01).
  EXPECT_EQ(encode_ip(reset_sequence()), (B{0x02, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x00, 0x01}));
}

TEST(ViscaIp, RoundTripsEveryType) {
  const IpPacket packets[] = {
      {PayloadType::command, 0, pan_tilt_absolute(1, 0x18, 0x17, -2267, -400)},
      {PayloadType::inquiry, 7, pan_tilt_position_inquiry(1)},
      {PayloadType::reply, 0xFFFFFFFF, {0x90, 0x41, 0xFF}},
      {PayloadType::control, 42, {kControlReset}},
      {PayloadType::control_reply, 42, {kControlAck}},
  };
  for (const IpPacket& p : packets) {
    const IpDecoded d = decode_ip(encode_ip(p));
    ASSERT_TRUE(d.packet) << d.error;
    EXPECT_EQ(d.packet->type, p.type);
    EXPECT_EQ(d.packet->sequence, p.sequence);
    EXPECT_EQ(d.packet->payload, p.payload);
  }
}

TEST(ViscaIp, RejectsBadDatagrams) {
  const auto error_of = [](const B& datagram) {
    const IpDecoded d = decode_ip(datagram);
    EXPECT_FALSE(d.packet);
    return d.error;
  };
  EXPECT_NE(error_of(B{0x01, 0x11, 0x00}).find("shorter than the 8-byte header"),
            std::string::npos);
  B oversized{0x01, 0x11, 0x00, 0x11, 0, 0, 0, 0};
  oversized.insert(oversized.end(), 17, 0x00);
  EXPECT_NE(error_of(oversized).find("longer"), std::string::npos);
  // Says 3 bytes, carries 2.
  EXPECT_NE(error_of(B{0x01, 0x11, 0x00, 0x03, 0, 0, 0, 1, 0x90, 0xFF}).find("says 3"),
            std::string::npos);
  EXPECT_NE(
      error_of(B{0x03, 0x00, 0x00, 0x01, 0, 0, 0, 1, 0x01}).find("unknown payload type 0x0300"),
      std::string::npos);
  // A header alone: an empty payload.
  EXPECT_NE(error_of(B{0x01, 0x11, 0x00, 0x00, 0, 0, 0, 1}).find("1..16"), std::string::npos);
  // A VISCA reply cut before its FF.
  EXPECT_NE(error_of(B{0x01, 0x11, 0x00, 0x02, 0, 0, 0, 1, 0x90, 0x41}).find("end with FF"),
            std::string::npos);
}

TEST(ViscaIp, EncodeRefusesBadPayloads) {
  EXPECT_THROW(encode_ip({PayloadType::command, 0, {}}), std::invalid_argument);
  EXPECT_THROW(encode_ip({PayloadType::command, 0, B(17, 0xFF)}), std::invalid_argument);
  EXPECT_THROW(encode_ip({PayloadType::inquiry, 0, {0x81, 0x09}}), std::invalid_argument);
  EXPECT_NO_THROW(encode_ip({PayloadType::control, 0, {0x0F, 0x01}}));
}

}  // namespace
}  // namespace lookout::visca
