// The MCAP writer's record layouts byte for byte where the spec fixes them, its indexes and CRCs,
// and the reader: summary and scan, a file cut short, corrupt and malformed files refused with
// the file, offset and record named.
#include "tools/record/mcap.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "idl/type_registry.hpp"
#include "tools/record/bag_dds.hpp"

namespace {

using namespace lookout::mcap;
namespace fs = std::filesystem;

class Mcap : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("lookout-mcap-test-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  static std::vector<uint8_t> bytes(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
  }
  static void write_bytes(const std::string& p, const std::vector<uint8_t>& b) {
    std::ofstream(p, std::ios::binary)
        .write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
  }
  static uint64_t u64(const std::vector<uint8_t>& b, std::size_t at) {
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<uint64_t>(b[at + i]) << (8 * i);
    return v;
  }
  static uint32_t u32(const std::vector<uint8_t>& b, std::size_t at) {
    return static_cast<uint32_t>(u64(b, at) & 0xFFFFFFFFu);
  }

  // Three channels on two schemas, `n` messages each, in chunks of `chunk` bytes.
  void write_sample(const std::string& p, int n, std::size_t chunk, bool close = true) {
    WriterOptions wo;
    wo.chunk_size = chunk;
    Writer w(p, wo);
    const uint16_t s1 = w.add_schema("std_msgs/msg/String", "ros2msg", "string data\n");
    const uint16_t s2 = w.add_schema("builtin_interfaces/msg/Time", "ros2msg", "int32 sec\n");
    const uint16_t a = w.add_channel(s1, "/a", "cdr", {{"offered_qos_profiles", "[]\n"}});
    const uint16_t b = w.add_channel(s1, "/b", "cdr", {});
    const uint16_t c = w.add_channel(s2, "/c", "cdr", {{"k", "v"}, {"k2", "v2"}});
    for (int i = 0; i < n; ++i) {
      for (uint16_t ch : {a, b, c}) {
        std::vector<uint8_t> payload = {
            0, 1, 0, 0, static_cast<uint8_t>(i), static_cast<uint8_t>(ch)};
        w.write(ch, 1000 + static_cast<uint64_t>(i) * 10 + ch, 500 + i, payload.data(),
                payload.size());
      }
    }
    if (close) w.close();
  }
  fs::path dir_;
};

TEST(Crc32, IsZlibsCrc) {
  EXPECT_EQ(crc32("123456789", 9), 0xCBF43926u);
  EXPECT_EQ(crc32("56789", 5, crc32("1234", 4)), 0xCBF43926u);
  EXPECT_EQ(crc32("", 0), 0u);
  // Eight bytes at a time (any length, any alignment) gives what one byte at a time gives.
  std::vector<uint8_t> bytes(1003);
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<uint8_t>(i * 131 + 7);
  for (std::size_t start : {0, 1, 3}) {
    uint32_t one_by_one = 0;
    for (std::size_t i = start; i < bytes.size(); ++i) one_by_one = crc32(&bytes[i], 1, one_by_one);
    EXPECT_EQ(crc32(bytes.data() + start, bytes.size() - start), one_by_one) << start;
  }
}

TEST_F(Mcap, MagicHeaderFooterAndSummaryLayout) {
  write_sample(path("a.mcap"), 2, 1 << 20);
  const auto b = bytes(path("a.mcap"));
  ASSERT_GT(b.size(), 100u);
  EXPECT_EQ(std::memcmp(b.data(), kMagic, 8), 0);
  EXPECT_EQ(std::memcmp(b.data() + b.size() - 8, kMagic, 8), 0);
  // Header: opcode, length, profile "ros2", library "lookout".
  EXPECT_EQ(b[8], kHeader);
  EXPECT_EQ(u64(b, 9), 4u + 4 + 4 + 7);
  EXPECT_EQ(u32(b, 17), 4u);
  EXPECT_EQ(std::string(b.begin() + 21, b.begin() + 25), "ros2");
  // Footer: opcode 2, length 20, then summary_start, summary_offset_start, summary CRC.
  const std::size_t footer = b.size() - 8 - 29;
  EXPECT_EQ(b[footer], kFooter);
  EXPECT_EQ(u64(b, footer + 1), 20u);
  const uint64_t summary_start = u64(b, footer + 9);
  const uint64_t offsets_start = u64(b, footer + 17);
  ASSERT_LT(summary_start, offsets_start);
  ASSERT_LT(offsets_start, footer);
  EXPECT_EQ(u32(b, footer + 25), crc32(b.data() + summary_start, footer + 25 - summary_start));
  // DataEnd right before the summary, with the CRC of everything before it.
  const std::size_t data_end = summary_start - 13;
  EXPECT_EQ(b[data_end], kDataEnd);
  EXPECT_EQ(u64(b, data_end + 1), 4u);
  EXPECT_EQ(u32(b, data_end + 9), crc32(b.data(), data_end));
  // Summary offsets: one per group, each pointing at records of its opcode.
  std::vector<uint8_t> groups;
  for (std::size_t at = offsets_start; at < footer; at += 9 + 17) {
    ASSERT_EQ(b[at], kSummaryOffset);
    ASSERT_EQ(u64(b, at + 1), 17u);
    const uint8_t op = b[at + 9];
    const uint64_t start = u64(b, at + 10);
    const uint64_t length = u64(b, at + 18);
    EXPECT_EQ(b[start], op);
    EXPECT_LE(start + length, offsets_start);
    groups.push_back(op);
  }
  EXPECT_EQ(groups, (std::vector<uint8_t>{kSchema, kChannel, kStatistics, kChunkIndex}));
}

TEST_F(Mcap, ChunksAndIndexesPointAtTheirRecords) {
  write_sample(path("a.mcap"), 50, 300);
  const auto b = bytes(path("a.mcap"));
  Reader r(path("a.mcap"));
  ASSERT_TRUE(r.has_summary());
  EXPECT_EQ(r.header().profile, "ros2");
  ASSERT_GT(r.chunk_indexes().size(), 5u);
  uint64_t indexed = 0;
  for (const auto& ci : r.chunk_indexes()) {
    ASSERT_EQ(b[ci.chunk_start_offset], kChunk);
    EXPECT_EQ(u64(b, ci.chunk_start_offset + 1) + 9, ci.chunk_length);
    EXPECT_EQ(ci.compression, "");
    EXPECT_EQ(ci.compressed_size, ci.uncompressed_size);
    const std::size_t body = ci.chunk_start_offset + 9;
    EXPECT_EQ(u64(b, body), ci.message_start_time);
    EXPECT_EQ(u64(b, body + 8), ci.message_end_time);
    const uint64_t records_size = u64(b, body + 16);
    const std::size_t records = body + 8 + 8 + 8 + 4 + 4 + 8;
    EXPECT_EQ(u32(b, body + 24), crc32(b.data() + records, records_size)) << "chunk CRC";
    uint64_t index_bytes = 0;
    for (const auto& [channel, at] : ci.message_index_offsets) {
      ASSERT_EQ(b[at], kMessageIndex);
      index_bytes += 9 + u64(b, at + 1);
      EXPECT_EQ(b[at + 9] | (b[at + 10] << 8), channel);
      const uint32_t n = u32(b, at + 11) / 16;
      for (uint32_t k = 0; k < n; ++k) {
        const uint64_t time = u64(b, at + 15 + 16 * k);
        const uint64_t offset = u64(b, at + 15 + 16 * k + 8);
        ASSERT_LT(offset, records_size);
        const std::size_t m = records + offset;
        ASSERT_EQ(b[m], kMessage);
        EXPECT_EQ(b[m + 9] | (b[m + 10] << 8), channel);
        EXPECT_EQ(u64(b, m + 15), time) << "log time";
        ++indexed;
      }
    }
    EXPECT_EQ(index_bytes, ci.message_index_length);
    EXPECT_EQ(ci.chunk_start_offset + ci.chunk_length, ci.message_index_offsets.begin()->second);
  }
  EXPECT_EQ(indexed, 150u);
  ASSERT_TRUE(r.statistics());
  EXPECT_EQ(r.statistics()->message_count, 150u);
  EXPECT_EQ(r.statistics()->schema_count, 2u);
  EXPECT_EQ(r.statistics()->channel_count, 3u);
  EXPECT_EQ(r.statistics()->chunk_count, r.chunk_indexes().size());
  EXPECT_EQ(r.statistics()->channel_message_counts.at(2), 50u);
  EXPECT_EQ(r.statistics()->message_start_time, 1000u);
  EXPECT_EQ(r.statistics()->message_end_time, 1000u + 49 * 10 + 2);
}

TEST_F(Mcap, ReadsBackSchemasChannelsAndMessagesInOrder) {
  write_sample(path("a.mcap"), 20, 256);
  Reader r(path("a.mcap"));
  ASSERT_EQ(r.schemas().size(), 2u);
  EXPECT_EQ(r.schemas().at(1).name, "std_msgs/msg/String");
  EXPECT_EQ(r.schemas().at(1).encoding, "ros2msg");
  EXPECT_EQ(r.schemas().at(2).data, "int32 sec\n");
  ASSERT_EQ(r.channels().size(), 3u);
  EXPECT_EQ(r.channels().at(0).topic, "/a");
  EXPECT_EQ(r.channels().at(0).message_encoding, "cdr");
  EXPECT_EQ(r.channels().at(0).metadata_value("offered_qos_profiles"), "[]\n");
  EXPECT_EQ(r.channels().at(2).schema_id, 2u);
  EXPECT_EQ(r.channels().at(2).metadata.size(), 2u);
  uint64_t last = 0;
  std::vector<uint32_t> next_sequence(3, 0);
  int n = 0;
  r.read_messages([&](const Message& m) {
    EXPECT_GE(m.log_time, last);
    last = m.log_time;
    EXPECT_EQ(m.sequence, next_sequence.at(m.channel_id)++);
    EXPECT_EQ(m.size, 6u);
    EXPECT_EQ(m.data[5], m.channel_id);
    EXPECT_EQ(m.publish_time, 500u + m.data[4]);
    ++n;
    return true;
  });
  EXPECT_EQ(n, 60);
  // Stopping early stops.
  n = 0;
  r.read_messages([&](const Message&) { return ++n < 7; });
  EXPECT_EQ(n, 7);
}

// A writer killed before close leaves whole chunks and no summary: the reader scans them.
TEST_F(Mcap, AFileWithoutSummaryIsScanned) {
  const std::string p = path("killed.mcap");
  {
    WriterOptions wo;
    wo.chunk_size = 200;
    auto* w = new Writer(p, wo);  // never closed, as a killed recorder
    const uint16_t s = w->add_schema("std_msgs/msg/String", "ros2msg", "string data\n");
    const uint16_t c = w->add_channel(s, "/a", "cdr", {});
    for (int i = 0; i < 42; ++i) {
      std::vector<uint8_t> payload(30, static_cast<uint8_t>(i));
      w->write(c, 100 + i, 100 + i, payload.data(), payload.size());
    }
    // The file now holds what a SIGKILL leaves: copy it before the writer would close.
    fs::copy_file(p, path("copy.mcap"));
    delete w;
  }
  Reader r(path("copy.mcap"));
  EXPECT_FALSE(r.has_summary());
  EXPECT_EQ(r.truncation(), "");
  ASSERT_EQ(r.channels().size(), 1u);
  int n = 0;
  r.read_messages([&](const Message& m) {
    EXPECT_EQ(m.data[0], n);
    ++n;
    return true;
  });
  EXPECT_EQ(n, 40) << "whole chunks of 4 messages (4 x 61 bytes >= 200); the open one is lost";

  // Cut in the middle of its last chunk: the chunks before it read, the cut is reported.
  auto b = bytes(path("copy.mcap"));
  b.resize(b.size() - 79 - 50);  // its message index (79 bytes), then into the chunk
  write_bytes(path("cut.mcap"), b);
  Reader cut(path("cut.mcap"));
  EXPECT_FALSE(cut.has_summary());
  int m = 0;
  cut.read_messages([&](const Message&) { return ++m > 0; });
  EXPECT_EQ(m, n - 4);
  EXPECT_NE(cut.truncation().find("is cut short"), std::string::npos) << cut.truncation();
}

TEST_F(Mcap, ACorruptChunkIsRefusedNamingItsOffset) {
  write_sample(path("a.mcap"), 10, 1 << 20);
  Reader good(path("a.mcap"));
  const uint64_t chunk = good.chunk_indexes().at(0).chunk_start_offset;
  auto b = bytes(path("a.mcap"));
  b[chunk + 9 + 36 + 30] ^= 0xFF;  // a byte inside a message
  write_bytes(path("bad.mcap"), b);
  Reader bad(path("bad.mcap"));
  try {
    bad.read_messages([](const Message&) { return true; });
    FAIL() << "a corrupt chunk was read";
  } catch (const McapError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("offset " + std::to_string(chunk) + ", Chunk record"), std::string::npos)
        << what;
    EXPECT_NE(what.find("CRC"), std::string::npos) << what;
  }
  ReaderOptions no_crc;
  no_crc.validate_crcs = false;
  Reader lax(path("bad.mcap"), no_crc);
  int n = 0;
  lax.read_messages([&](const Message&) { return ++n > 0; });
  EXPECT_EQ(n, 30);
}

TEST_F(Mcap, ACorruptSummaryIsRefused) {
  write_sample(path("a.mcap"), 3, 1 << 20);
  auto b = bytes(path("a.mcap"));
  const std::size_t footer = b.size() - 8 - 29;
  b[u64(b, footer + 9) + 3] ^= 0x01;
  write_bytes(path("bad.mcap"), b);
  EXPECT_THROW(Reader(path("bad.mcap")), McapError);
}

// Malformed input of every kind: an error naming the file, never a crash or a hang.
TEST_F(Mcap, MalformedFilesGiveErrorsNotCrashes) {
  write_bytes(path("empty.mcap"), {});
  EXPECT_THROW(Reader(path("empty.mcap")), McapError);
  write_bytes(path("text.mcap"), {'h', 'e', 'l', 'l', 'o', ' ', 'w', 'o', 'r', 'l', 'd', '!'});
  try {
    Reader r(path("text.mcap"));
    FAIL();
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("text.mcap"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Reader(path("missing.mcap")), McapError);

  // Every prefix and a byte flipped at every position of a small file: read or refused.
  write_sample(path("a.mcap"), 3, 120);
  const auto b = bytes(path("a.mcap"));
  for (std::size_t n = 0; n <= b.size(); ++n) {
    std::vector<uint8_t> cut(b.begin(), b.begin() + static_cast<long>(n));
    write_bytes(path("cut.mcap"), cut);
    try {
      Reader r(path("cut.mcap"));
      r.read_messages([](const Message& m) { return m.size < 1000; });
    } catch (const McapError&) {
    }
  }
  for (std::size_t i = 0; i < b.size(); ++i) {
    auto flipped = b;
    flipped[i] ^= 0xA5;
    write_bytes(path("flip.mcap"), flipped);
    try {
      ReaderOptions lax;
      lax.validate_crcs = (i % 2) == 0;
      Reader r(path("flip.mcap"), lax);
      r.read_messages([](const Message& m) { return m.size < 1000; });
    } catch (const McapError&) {
    }
  }
}

TEST_F(Mcap, WriterRefusesUnknownChannelsAndSchemas) {
  Writer w(path("a.mcap"));
  EXPECT_THROW(w.add_channel(3, "/x", "cdr", {}), McapError);
  const uint8_t byte = 0;
  EXPECT_THROW(w.write(0, 1, 1, &byte, 1), McapError);
  EXPECT_THROW(Writer(path("no/such/dir/a.mcap")), McapError);
}

// The schema text rosbag2 writes for sensor_msgs/msg/Image, from the IDL.
TEST(Ros2Msg, ImageDefinitionWithItsDependencies) {
  const auto* t = lookout::idl::find_ros_type("sensor_msgs/msg/Image");
  ASSERT_NE(t, nullptr);
  const std::string sep = "\n" + std::string(80, '=') + "\n";
  EXPECT_EQ(std::string(t->msg_definition),
            "std_msgs/Header header\nuint32 height\nuint32 width\nstring encoding\n"
            "uint8 is_bigendian\nuint32 step\nuint8[] data\n" +
                sep + "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n" +
                sep + "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n");
  const auto* status = lookout::idl::find_ros_type("lookout_msgs/msg/SearchStatus");
  ASSERT_NE(status, nullptr);
  const std::string s = status->msg_definition;
  EXPECT_EQ(s.rfind("uint8 IDLE=0\n", 0), 0u) << s;
  EXPECT_NE(s.find("string[] objects_left\n"), std::string::npos) << s;
  EXPECT_NE(s.find("float64 robot_time\n"), std::string::npos) << s;
  // Every type has one, and each dependency appears once.
  for (const auto& type : lookout::idl::all_types()) {
    const std::string d = type.msg_definition;
    EXPECT_FALSE(d.empty()) << type.ros_name;
    EXPECT_EQ(d.find("MSG: std_msgs/Header"), d.rfind("MSG: std_msgs/Header")) << type.ros_name;
  }
}

TEST(OfferedQos, RoundTripsAndReadsNamedEnums) {
  using lookout::bag::WriterQos;
  WriterQos a;
  a.reliable = true;
  a.transient_local = true;
  a.history_known = true;
  a.depth = 7;
  WriterQos b;
  b.lease = DDS_SECS(3);
  const std::string yaml = lookout::bag::offered_qos_profiles({a, b});
  EXPECT_NE(yaml.find("- history: 1\n  depth: 7\n  reliability: 1\n  durability: 1\n"),
            std::string::npos)
      << yaml;
  EXPECT_NE(yaml.find("sec: 9223372036\n    nsec: 854775807"), std::string::npos) << yaml;
  const auto back = lookout::bag::parse_offered_qos_profiles(yaml);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_TRUE(back[0].reliable);
  EXPECT_TRUE(back[0].transient_local);
  EXPECT_EQ(back[0].depth, 7);
  EXPECT_FALSE(back[1].reliable);
  EXPECT_EQ(back[1].deadline, DDS_INFINITY);
  EXPECT_EQ(back[1].lease, DDS_SECS(3));
  const auto named = lookout::bag::parse_offered_qos_profiles(
      "- history: keep_last\n  depth: 1\n  reliability: reliable\n  durability: "
      "transient_local\n");
  ASSERT_EQ(named.size(), 1u);
  EXPECT_TRUE(named[0].transient_local);
  EXPECT_THROW(lookout::bag::parse_offered_qos_profiles("{a: 1}"), std::runtime_error);
  EXPECT_THROW(lookout::bag::parse_offered_qos_profiles("- reliability: sometimes\n"),
               std::runtime_error);
  EXPECT_THROW(lookout::bag::parse_offered_qos_profiles("- [unclosed\n"), std::runtime_error);
}

}  // namespace
