// CDR written straight from the C++ messages (idl::write_cdr), as a Publisher hands it to Cyclone:
// for every message type, the bytes are the ones Cyclone's own serializer writes from the C sample
// (so every peer, ROS 2 included, reads them as before), Cyclone's deserializer makes the message
// of them again, and a Publisher's samples read back equal through a real reader in another
// process, both as a subscription reads them and through Cyclone's deserializer.
#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "components/runtime/context.hpp"
#include "components/runtime/names.hpp"
#include "components/runtime/publisher.hpp"
#include "components/runtime/subscription.hpp"
#include "idl/cdr.hpp"
#include "msg/all_types.hpp"
#include "tests/integration/child_process.hpp"

namespace {

using namespace lookout::idl;

// Every field set, each to a value of its own. Large: sequences of numbers long enough that the
// writer references them instead of copying (kReferencedBytes).
template <class T>
void fill(T& v, int& k, bool large) {
  if constexpr (Message<T>) {
    TypeSupport<T>::visit(v, [&](const char*, auto& member) { fill(member, k, large); });
  } else if constexpr (std::is_same_v<T, bool>) {
    v = (k++ % 2) == 0;
  } else if constexpr (std::is_arithmetic_v<T>) {
    v = static_cast<T>(k++ % 120 + 1);
  } else if constexpr (std::is_same_v<T, std::string>) {
    v = "field " + std::to_string(k++);
  } else if constexpr (IsStdArray<T>::value) {
    for (auto& e : v) fill(e, k, large);
  } else {
    using E = typename T::value_type;
    const bool numbers = std::is_arithmetic_v<E> && !std::is_same_v<E, bool>;
    v.resize(numbers && large ? CdrWriter::kReferencedBytes + 3 : 2);
    for (auto& e : v) fill(e, k, large);
  }
}
template <class T>
T filled(bool large) {
  T m;
  int k = 1;
  fill(m, k, large);
  return m;
}

std::string topic_of(const char* ros_name) {
  std::string name = ros_name;
  for (char& c : name) c = c == '/' ? '_' : c;
  return "/cdr_writer_test/" + name;
}

// A participant with a writer and a reader of T on a topic of their own (the domain of this
// test's Context, so nothing else sees them).
template <class T>
class CycloneSerializer {
 public:
  using TS = TypeSupport<T>;
  explicit CycloneSerializer(dds_entity_t participant) {
    const std::string name = "cdr_writer_test_" + std::to_string(++counter_);
    topic_ = dds_create_topic(participant, TS::descriptor(), name.c_str(), nullptr, nullptr);
    dds_qos_t* q = dds_create_qos();
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
    writer_ = dds_create_writer(participant, topic_, q, nullptr);
    reader_ = dds_create_reader(participant, topic_, q, nullptr);
    dds_delete_qos(q);
  }
  ~CycloneSerializer() {
    dds_delete(reader_);
    dds_delete(writer_);
    dds_delete(topic_);
  }
  // What Cyclone writes for m, from the C sample.
  std::vector<uint8_t> bytes_of(const T& m, const ddsi_sertype** sertype) {
    typename TS::CType c{};
    BorrowArena arena;
    TS::to_c(m, c, arena);
    ddsi_serdata* sd = nullptr;
    dds_sample_info_t info;
    EXPECT_EQ(dds_write(writer_, &c), 0);
    if (dds_takecdr(reader_, &sd, 1, &info, DDS_ANY_STATE) != 1) return {};
    std::vector<uint8_t> out(ddsi_serdata_size(sd));
    ddsi_serdata_to_ser(sd, 0, out.size(), out.data());
    *sertype = sd->type;
    ddsi_serdata_unref(sd);
    return out;
  }

 private:
  static inline int counter_ = 0;
  dds_entity_t topic_ = 0, writer_ = 0, reader_ = 0;
};

// What Cyclone's deserializer makes of a serdata, or nothing when it refuses it.
template <class T>
std::optional<T> cyclone_reads(ddsi_serdata* sd) {
  using TS = TypeSupport<T>;
  typename TS::CType c{};
  std::optional<T> out;
  if (ddsi_serdata_to_sample(sd, &c, nullptr, nullptr)) {
    T m;
    TS::from_c(c, m);
    out = m;
  }
  dds_sample_free(&c, TS::descriptor(), DDS_FREE_CONTENTS);
  return out;
}

TEST(CdrWriter, EveryTypeIsWrittenAsCycloneWritesItAndReadsBack) {
  auto context = lookout::runtime::Context::create();
  const dds_entity_t participant = context->participant();
  int types = 0;
  for_each_message_type([&]<class T>() {
    ++types;
    CycloneSerializer<T> cyclone(participant);
    for (const T& m : {T{}, filled<T>(false), filled<T>(true)}) {
      const char* name = TypeSupport<T>::kRosName;
      CdrWriter w;
      write_cdr(m, w);
      const std::vector<uint8_t> ours = w.bytes();
      ASSERT_EQ(ours.size(), w.size()) << name;
      const ddsi_sertype* sertype = nullptr;
      EXPECT_EQ(ours, cyclone.bytes_of(m, &sertype)) << name << ", " << ours.size() << " bytes";
      ASSERT_NE(sertype, nullptr) << name;
      // Cyclone's deserializer, of the sample a Publisher hands over.
      ddsi_serdata* sd = lookout::runtime::serdata_of(sertype, m);
      ASSERT_NE(sd, nullptr) << name << ": Cyclone refused the bytes";
      const std::optional<T> back = cyclone_reads<T>(sd);
      ddsi_serdata_unref(sd);
      ASSERT_TRUE(back.has_value()) << name;
      EXPECT_TRUE(*back == m) << name;
      // And the project's own reader.
      T ours_back;
      read_cdr(ours.data(), ours.size(), ours_back);
      EXPECT_TRUE(ours_back == m) << name;
    }
  });
  EXPECT_GT(types, 40);
}

// The image data of a large message is referenced, not copied: the pieces hold its address.
TEST(CdrWriter, ImageDataIsReferencedWhereTheMessageHoldsIt) {
  sensor_msgs::msg::Image image;
  image.width = 1920;
  image.height = 1080;
  image.step = 1920 * 3;
  image.encoding = "rgb8";
  image.data.assign(static_cast<std::size_t>(image.step) * image.height, 7);
  CdrWriter w;
  write_cdr(image, w);
  std::vector<std::pair<const uint8_t*, std::size_t>> pieces;
  w.for_each_piece([&](const uint8_t* p, std::size_t n) { pieces.emplace_back(p, n); });
  ASSERT_GE(pieces.size(), 2u);  // header and fields, the data (then any fields and padding)
  EXPECT_EQ(pieces[1].first, image.data.data());
  EXPECT_EQ(pieces[1].second, image.data.size());
  EXPECT_LT(w.size() - image.data.size(), 100u);
}

// The other process of CdrWriter.PublishedSamplesReadBackInAnotherProcess: this test binary run
// again with $LOOKOUT_CDR_WRITER_TEST_PUBLISHER set publishes the large filled message of every
// type through a runtime::Publisher, every 50 ms, until it is killed.
constexpr const char* kPublisherVariable = "LOOKOUT_CDR_WRITER_TEST_PUBLISHER";

[[noreturn]] void publish_until_killed() {
  auto context = lookout::runtime::Context::create();
  std::vector<std::function<void()>> publish;
  for_each_message_type([&]<class T>() {
    auto pub = std::make_shared<lookout::runtime::Publisher<T>>(
        context, topic_of(TypeSupport<T>::kRosName), lookout::runtime::QosProfile::defaults());
    auto m = std::make_shared<const T>(filled<T>(true));
    publish.push_back([pub, m] { pub->publish(m); });
  });
  for (;;) {
    for (auto& p : publish) p();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

class PublisherProcess : public ::testing::Environment {
 public:
  void SetUp() override {
    if (std::getenv(kPublisherVariable) != nullptr) publish_until_killed();
  }
};
[[maybe_unused]] ::testing::Environment* const kPublisherProcess =
    ::testing::AddGlobalTestEnvironment(new PublisherProcess);

TEST(CdrWriter, PublishedSamplesReadBackInAnotherProcess) {
  auto context = lookout::runtime::Context::create();
  const dds_entity_t participant = context->participant();
  struct Reader {
    std::string name;
    dds_entity_t reader;
    std::function<std::string(ddsi_serdata*)> check;  // what is wrong, or nothing
    bool done = false;
  };
  std::vector<Reader> readers;
  for_each_message_type([&]<class T>() {
    using TS = TypeSupport<T>;
    const dds_entity_t topic =
        context->topic(lookout::runtime::dds_topic_name(topic_of(TS::kRosName)), TS::descriptor());
    dds_qos_t* q = dds_create_qos();
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    const dds_entity_t reader = dds_create_reader(participant, topic, q, nullptr);
    dds_delete_qos(q);
    ASSERT_GT(reader, 0);
    readers.push_back({TS::kRosName, reader, [](ddsi_serdata* sd) -> std::string {
                         const T expected = filled<T>(true);
                         T ours;
                         const std::string problem =
                             lookout::runtime::read_serdata(sd, ddsi_serdata_size(sd), ours);
                         if (!problem.empty()) return "read_serdata: " + problem;
                         if (!(ours == expected)) return "read_serdata read another message";
                         const std::optional<T> cyclone = cyclone_reads<T>(sd);
                         if (!cyclone) return "Cyclone's deserializer refused it";
                         if (!(*cyclone == expected)) return "Cyclone read another message";
                         return "";
                       }});
  });
  ::setenv(kPublisherVariable, "1", 1);
  lookout::testing::ChildProcess publisher(
      {std::filesystem::read_symlink("/proc/self/exe").string()});
  ::unsetenv(kPublisherVariable);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  std::size_t done = 0;
  while (done < readers.size() && std::chrono::steady_clock::now() < deadline) {
    for (Reader& r : readers) {
      if (r.done) continue;
      ddsi_serdata* sd = nullptr;
      dds_sample_info_t info;
      if (dds_takecdr(r.reader, &sd, 1, &info, DDS_ANY_STATE) != 1) continue;
      if (info.valid_data) {
        EXPECT_EQ(r.check(sd), "") << r.name;
        r.done = true;
        ++done;
      }
      ddsi_serdata_unref(sd);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  publisher.signal(SIGKILL);
  for (const Reader& r : readers) EXPECT_TRUE(r.done) << r.name << ": nothing received";
  EXPECT_EQ(done, readers.size()) << publisher.err();
}

}  // namespace
