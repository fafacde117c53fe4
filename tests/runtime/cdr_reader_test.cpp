// idl/cdr.hpp, the CDR reader subscriptions use: for every message type of the project, the bytes
// Cyclone writes from the C type (the wire format ROS 2 reads, and what was deserialized before)
// read back into the very message; cut or garbled CDR is refused with an error naming what and
// where, never read past its end.
#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <string>
#include <type_traits>
#include <vector>

#include "msg/all_types.hpp"

namespace {

using namespace lookout::idl;

// Gives every field a value of its own (numbers from a counter, strings and sequences of
// lengths that vary), so a field read into its neighbour's place shows.
struct Filler {
  uint32_t next = 1;
  template <class T>
  void operator()(const char*, T& v) {
    if constexpr (Message<T>) {
      TypeSupport<T>::visit(v, *this);
    } else if constexpr (std::is_same_v<T, bool>) {
      v = (next++ % 2) == 1;
    } else if constexpr (std::is_arithmetic_v<T>) {
      v = static_cast<T>(next++ * 3 + 1);
    } else if constexpr (std::is_same_v<T, std::string>) {
      v = "s" + std::to_string(next++);
    } else if constexpr (IsStdArray<T>::value) {
      for (auto& e : v) (*this)("", e);
    } else {
      v.resize(1 + next++ % 3);
      for (std::size_t i = 0; i < v.size(); ++i) {
        typename T::value_type e{};
        (*this)("", e);
        v[i] = e;
      }
    }
  }
};

// The CDR Cyclone writes for `m` through the C type: a writer and a reader of one participant
// (which, unlike the runtime's, does not ignore its own samples).
template <class T>
std::vector<uint8_t> cyclone_bytes(const T& m) {
  using TS = TypeSupport<T>;
  // The test's own domain (CTest gives each test one), so parallel tests never see its samples.
  const char* id = std::getenv("LOOKOUT_DOMAIN_ID");
  const dds_domainid_t domain = id ? static_cast<dds_domainid_t>(std::atoi(id)) : 0;
  const dds_entity_t pp = dds_create_participant(domain, nullptr, nullptr);
  EXPECT_GT(pp, 0) << dds_strretcode(pp);
  std::string name = std::string("cdr_reader_test_") + TS::kRosName;
  for (char& ch : name) ch = ch == '/' ? '_' : ch;
  const dds_entity_t topic = dds_create_topic(pp, TS::descriptor(), name.c_str(), nullptr, nullptr);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  const dds_entity_t writer = dds_create_writer(pp, topic, qos, nullptr);
  const dds_entity_t reader = dds_create_reader(pp, topic, qos, nullptr);
  dds_delete_qos(qos);
  BorrowArena arena;
  typename TS::CType c{};
  TS::to_c(m, c, arena);
  std::vector<uint8_t> bytes;
  ddsi_serdata* sd = nullptr;
  dds_sample_info_t info;
  EXPECT_EQ(dds_write(writer, &c), 0);
  if (dds_takecdr(reader, &sd, 1, &info, 0) == 1) {
    bytes.resize(ddsi_serdata_size(sd));
    ddsi_serdata_to_ser(sd, 0, bytes.size(), bytes.data());
    ddsi_serdata_unref(sd);
  }
  dds_delete(pp);
  return bytes;
}

// The bytes that hold fields: the encapsulation's options give the padding after them.
std::size_t payload_end(const std::vector<uint8_t>& bytes) {
  return bytes.size() - (bytes[3] & 3u);
}

TEST(CdrReader, EveryMessageTypeReadsBackFromCyclonesBytes) {
  int types = 0;
  for_each_message_type([&]<class T>() {
    T m;
    Filler fill;
    TypeSupport<T>::visit(m, fill);
    const auto bytes = cyclone_bytes(m);
    ASSERT_FALSE(bytes.empty()) << TypeSupport<T>::kRosName;
    EXPECT_EQ(cdr_encoding(bytes.data(), bytes.size()), CdrEncoding::kXcdr1LittleEndian);
    T back;
    ASSERT_NO_THROW(read_cdr(bytes.data(), bytes.size(), back)) << TypeSupport<T>::kRosName;
    EXPECT_TRUE(back == m) << TypeSupport<T>::kRosName;
    // Cut anywhere inside its fields, the sample is refused, naming its type.
    for (std::size_t n = 0; n < payload_end(bytes); ++n) {
      const std::vector<uint8_t> cut(bytes.begin(), bytes.begin() + static_cast<long>(n));
      T partial;
      try {
        read_cdr(cut.data(), cut.size(), partial);
        ADD_FAILURE() << TypeSupport<T>::kRosName << " cut to " << n << " bytes was read";
      } catch (const CdrError& e) {
        EXPECT_NE(std::string(e.what()).find(TypeSupport<T>::kRosName), std::string::npos)
            << e.what();
      }
    }
    ++types;
  });
  EXPECT_GT(types, 30);
}

// A little-endian sample byte-swapped field by field reads the same (as ROS 2 on a big-endian
// machine writes it).
TEST(CdrReader, BigEndianReadsTheSame) {
  geometry_msgs::msg::PoseStamped m;
  m.header.stamp.sec = 7;
  m.header.frame_id = "map";
  m.pose.position.y = -2.5;
  m.pose.orientation.w = 0.8;
  auto bytes = cyclone_bytes(m);
  ASSERT_EQ(bytes.size(), 4u + 4 + 4 + 8 + 8 * 7);  // stamp, "map\0" and its length, 7 doubles
  std::vector<uint8_t> be = {0x00, 0x00, 0x00, 0x00};
  auto swapped = [&](std::size_t at, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) be.push_back(bytes[at + n - 1 - i]);
  };
  swapped(4, 4);
  swapped(8, 4);
  swapped(12, 4);                                               // string length
  be.insert(be.end(), bytes.begin() + 16, bytes.begin() + 20);  // "map\0"
  for (std::size_t at = 20; at < bytes.size(); at += 8) swapped(at, 8);
  geometry_msgs::msg::PoseStamped back;
  read_cdr(be.data(), be.size(), back);
  EXPECT_TRUE(back == m);
}

TEST(CdrReader, GarbageIsRefusedNamingTheField) {
  sensor_msgs::msg::Image img;
  img.header.frame_id = "camera";
  img.width = 2;
  img.height = 1;
  img.encoding = "rgb8";
  img.step = 6;
  img.data = {1, 2, 3, 4, 5, 6};
  const auto good = cyclone_bytes(img);
  auto refused = [](std::vector<uint8_t> bytes) -> std::string {
    sensor_msgs::msg::Image m;
    try {
      read_cdr(bytes.data(), bytes.size(), m);
    } catch (const CdrError& e) {
      return e.what();
    }
    return "";
  };
  // The data's length (the last u32 before the 6 bytes of data) claims 4 GB.
  auto huge = good;
  const std::size_t data_length_at = payload_end(good) - 6 - 4;
  for (std::size_t i = 0; i < 4; ++i) huge[data_length_at + i] = 0xff;
  EXPECT_NE(refused(huge).find("field 'data'"), std::string::npos) << refused(huge);
  EXPECT_NE(refused(huge).find("4294967295 elements"), std::string::npos) << refused(huge);
  // A boolean of 2: RegionOfInterest's do_rectify, after its four u32.
  sensor_msgs::msg::RegionOfInterest roi;
  auto boolean = cyclone_bytes(roi);
  ASSERT_EQ(boolean.size(), 4u + 16 + 4);
  boolean[4 + 16] = 2;
  sensor_msgs::msg::RegionOfInterest roi_back;
  try {
    read_cdr(boolean.data(), boolean.size(), roi_back);
    ADD_FAILURE() << "a boolean of 2 was read";
  } catch (const CdrError& e) {
    EXPECT_NE(std::string(e.what()).find("field 'do_rectify'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("a boolean of 2"), std::string::npos) << e.what();
  }
  // frame_id loses its NUL.
  auto unterminated = good;
  unterminated[4 + 8 + 4 + 6] = 'x';
  EXPECT_NE(refused(unterminated).find("terminating NUL"), std::string::npos)
      << refused(unterminated);
  // XCDR2, and no header at all.
  auto xcdr2 = good;
  xcdr2[1] = 0x07;
  EXPECT_NE(refused(xcdr2).find("not XCDR1"), std::string::npos) << refused(xcdr2);
  EXPECT_NE(refused({0x00, 0x01}).find("fewer than the 4"), std::string::npos);
  EXPECT_EQ(refused(good), "");
}

}  // namespace
