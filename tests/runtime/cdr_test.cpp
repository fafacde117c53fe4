// CDR from other processes through Cyclone DDS's deserializer. A first fuzz run (issue 21) saw
// raw CDR through dds_stream_normalize, byte-swapped XCDR2 for CameraInfo and PoseStamped, read
// past a buffer once in 20,000 runs of the same input. Confirmed, and it is Cyclone's (0.10.2,
// Debian 12): docs/RELIABILITY.md has the report. The read past is deterministic once the
// payload ends at a guard page; through ASan it shows only when the read leaves mapped memory,
// because Debian's libddsc is not instrumented. The project's subscriptions read only XCDR1
// (runtime::read_serdata), so whatever Cyclone's deserializer makes of XCDR2 never reaches them.
#include <dds/dds.h>
#include <dds/ddsi/ddsi_cdrstream.h>
#include <dds/ddsi/ddsi_serdata.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <spdlog/sinks/ostream_sink.h>

#include <bit>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "components/runtime/executor.hpp"
#include "components/runtime/subscription.hpp"
#include "idl/validation.hpp"
#include "msg/all_types.hpp"
#include "tests/integration/child_process.hpp"
#include "tests/runtime/test_nodes.hpp"

namespace {

using namespace lookout::idl;

// CDR as a writer of either byte order and either XCDR version writes it: 8-byte values align to 8
// in XCDR1 and to 4 in XCDR2; final types carry no header.
struct Encoding {
  bool big_endian = false;
  uint32_t xcdr = 1;
  std::string name() const {
    return std::string(big_endian ? "big-endian" : "little-endian") + " XCDR" +
           std::to_string(xcdr);
  }
};
const Encoding kEncodings[] = {{false, 1}, {false, 2}, {true, 1}, {true, 2}};

class CdrWriter {
 public:
  explicit CdrWriter(Encoding e) : e_(e) {
    // The encapsulation: CDR_BE 00 00, CDR_LE 00 01, CDR2_BE 00 06, CDR2_LE 00 07; options 0.
    const uint8_t id = static_cast<uint8_t>((e.xcdr == 2 ? 6 : 0) + (e.big_endian ? 0 : 1));
    bytes_ = {0x00, id, 0x00, 0x00};
  }
  void align(std::size_t n) {
    while ((bytes_.size() - 4) % n != 0) bytes_.push_back(0);
  }
  void u8(uint8_t v) { bytes_.push_back(v); }
  void u32(uint32_t v) {
    align(4);
    put(v, 4);
  }
  void f64(double d) {
    align(e_.xcdr == 2 ? 4 : 8);
    put(std::bit_cast<uint64_t>(d), 8);
  }
  void str(const std::string& s) {
    u32(static_cast<uint32_t>(s.size() + 1));
    for (char c : s) bytes_.push_back(static_cast<uint8_t>(c));
    bytes_.push_back(0);
  }
  void header(int32_t sec, uint32_t nanosec, const std::string& frame) {
    u32(static_cast<uint32_t>(sec));
    u32(nanosec);
    str(frame);
  }
  const std::vector<uint8_t>& bytes() const { return bytes_; }

 private:
  void put(uint64_t v, int n) {
    for (int i = 0; i < n; ++i) {
      const int shift = e_.big_endian ? (n - 1 - i) * 8 : i * 8;
      bytes_.push_back(static_cast<uint8_t>(v >> shift));
    }
  }
  Encoding e_;
  std::vector<uint8_t> bytes_;
};

std::vector<uint8_t> camera_info_bytes(Encoding e) {
  CdrWriter w(e);
  w.header(12, 34, "camera_optical");
  w.u32(240);
  w.u32(320);
  w.str("plumb_bob");
  w.u32(5);
  for (int i = 0; i < 5; ++i) w.f64(0.01 * i);
  for (int i = 0; i < 9; ++i) w.f64(i + 0.5);                                 // k
  for (int i = 0; i < 9; ++i) w.f64(i == 0 || i == 4 || i == 8 ? 1.0 : 0.0);  // r
  for (int i = 0; i < 12; ++i) w.f64(i + 0.25);                               // p
  w.u32(1);
  w.u32(2);
  w.u32(3);  // roi
  w.u32(4);
  w.u32(5);
  w.u32(6);
  w.u8(1);
  return w.bytes();
}

std::vector<uint8_t> pose_stamped_bytes(Encoding e, const std::string& frame) {
  CdrWriter w(e);
  w.header(7, 8, frame);
  for (double v : {1.5, -2.5, 0.25, 0.0, 0.0, 0.6, 0.8}) w.f64(v);
  return w.bytes();
}
std::vector<uint8_t> pose_stamped_bytes(Encoding e) {
  return pose_stamped_bytes(e, "map");
}

// A participant with a writer and a reader of T, and the sertype Cyclone deserializes T with.
template <class T>
class CdrPath {
 public:
  using TS = TypeSupport<T>;
  CdrPath() {
    participant_ = dds_create_participant(DDS_DOMAIN_DEFAULT, nullptr, nullptr);
    EXPECT_GT(participant_, 0) << dds_strretcode(participant_);
    std::string name = std::string("cdr_test_") + TS::kRosName;
    for (char& ch : name) ch = ch == '/' ? '_' : ch;
    const dds_entity_t topic =
        dds_create_topic(participant_, TS::descriptor(), name.c_str(), nullptr, nullptr);
    EXPECT_GT(topic, 0) << dds_strretcode(topic);
    dds_qos_t* qos = dds_create_qos();
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
    writer_ = dds_create_writer(participant_, topic, qos, nullptr);
    reader_ = dds_create_reader(participant_, topic, qos, nullptr);
    dds_delete_qos(qos);
    EXPECT_GT(writer_, 0) << dds_strretcode(writer_);
    EXPECT_GT(reader_, 0) << dds_strretcode(reader_);
    T m;
    BorrowArena arena;
    typename TS::CType c{};
    TS::to_c(m, c, arena);
    ddsi_serdata* sd = nullptr;
    dds_sample_info_t info;
    EXPECT_EQ(dds_write(writer_, &c), 0);
    EXPECT_EQ(dds_takecdr(reader_, &sd, 1, &info, 0), 1);
    if (sd == nullptr) return;
    sertype_ = sd->type;
    ddsi_serdata_unref(sd);
  }
  ~CdrPath() { dds_delete(participant_); }

  // The sample read from `bytes`, when it is accepted: straight through Cyclone's deserializer
  // (ddsi_serdata_to_sample), or through a real writer and reader and what a subscription reads
  // with (dds_writecdr, dds_takecdr, runtime::read_serdata). problem() says why not, if known.
  std::optional<T> read(const std::vector<uint8_t>& bytes, bool via_reader) {
    problem_.clear();
    if (sertype_ == nullptr) {
      ADD_FAILURE() << "no sertype";
      return std::nullopt;
    }
    std::vector<uint8_t> copy(bytes);  // the exact length, so ASan sees a read past it
    ddsrt_iovec_t iov;
    iov.iov_base = copy.data();
    iov.iov_len = static_cast<ddsrt_iov_len_t>(copy.size());
    ddsi_serdata* sd = ddsi_serdata_from_ser_iov(sertype_, SDK_DATA, 1, &iov, copy.size());
    if (sd == nullptr) {
      problem_ = "refused by Cyclone";
      return std::nullopt;
    }
    std::optional<T> out;
    if (via_reader) {
      EXPECT_EQ(dds_writecdr(writer_, sd), 0);
      ddsi_serdata* taken = nullptr;
      dds_sample_info_t info;
      if (dds_takecdr(reader_, &taken, 1, &info, 0) == 1 && info.valid_data) {
        T m;
        problem_ = lookout::runtime::read_serdata(taken, ddsi_serdata_size(taken), m);
        if (problem_.empty()) out = m;
      }
      if (taken != nullptr) ddsi_serdata_unref(taken);
      return out;
    }
    typename TS::CType c{};
    if (ddsi_serdata_to_sample(sd, &c, nullptr, nullptr)) {
      T m;
      TS::from_c(c, m);
      out = m;
    }
    ddsi_serdata_unref(sd);
    dds_sample_free(&c, TS::descriptor(), DDS_FREE_CONTENTS);
    return out;
  }
  const std::string& problem() const { return problem_; }

 private:
  dds_entity_t participant_ = 0, writer_ = 0, reader_ = 0;
  const ddsi_sertype* sertype_ = nullptr;
  std::string problem_;
};

// The other process of Cdr.SubscriptionRefusesXcdr2FromAnotherProcess: this test binary run
// again with $LOOKOUT_CDR_TEST_WRITER naming a topic writes raw PoseStamped samples there until it
// is killed: whole XCDR2 of both byte orders and a native XCDR2 one cut 2 bytes short (which
// Cyclone's receive path accepts as whole, its defect), all framed "map", then a whole XCDR1 one
// framed "xcdr1". It runs before any test does (a global test environment), then exits.
constexpr const char* kWriterVariable = "LOOKOUT_CDR_TEST_WRITER";

[[noreturn]] void write_encodings_until_killed(const std::string& topic) {
  using Pose = geometry_msgs::msg::PoseStamped;
  using TS = TypeSupport<Pose>;
  auto context = lookout::runtime::Context::create();
  const dds_entity_t participant = context->participant();
  const dds_entity_t t = context->topic(lookout::runtime::dds_topic_name(topic), TS::descriptor());
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  const dds_entity_t writer = dds_create_writer(participant, t, qos, nullptr);
  const dds_entity_t reader = dds_create_reader(participant, t, qos, nullptr);
  dds_delete_qos(qos);
  // The sertype Cyclone serializes with: that of a sample written and taken once (framed "",
  // which the test ignores).
  Pose empty;
  BorrowArena arena;
  typename TS::CType c{};
  TS::to_c(empty, c, arena);
  ddsi_serdata* sd = nullptr;
  dds_sample_info_t info;
  if (writer < 0 || reader < 0 || dds_write(writer, &c) < 0 ||
      dds_takecdr(reader, &sd, 1, &info, 0) != 1) {
    std::fprintf(stderr, "cdr_test writer: no DDS writer or sertype on %s\n", topic.c_str());
    std::_Exit(2);
  }
  const ddsi_sertype* sertype = sd->type;
  ddsi_serdata_unref(sd);
  std::vector<std::vector<uint8_t>> samples = {pose_stamped_bytes({false, 2}),
                                               pose_stamped_bytes({true, 2}),
                                               pose_stamped_bytes({false, 2})};
  samples.back().resize(samples.back().size() - 2);
  samples.push_back(pose_stamped_bytes({false, 1}, "xcdr1"));
  for (;;) {
    for (auto& bytes : samples) {
      ddsrt_iovec_t iov;
      iov.iov_base = bytes.data();
      iov.iov_len = static_cast<ddsrt_iov_len_t>(bytes.size());
      ddsi_serdata* d = ddsi_serdata_from_ser_iov(sertype, SDK_DATA, 1, &iov, bytes.size());
      if (d == nullptr || dds_writecdr(writer, d) < 0) {
        std::fprintf(stderr, "cdr_test writer: a sample of %zu bytes was not written\n",
                     bytes.size());
        std::_Exit(3);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
}

class WriterProcess : public ::testing::Environment {
 public:
  void SetUp() override {
    if (const char* topic = std::getenv(kWriterVariable)) write_encodings_until_killed(topic);
  }
};
[[maybe_unused]] ::testing::Environment* const kWriterProcess =
    ::testing::AddGlobalTestEnvironment(new WriterProcess);

// What dds_stream_normalize_data (the check and byte swap of every received payload) does with
// the first `n` payload bytes placed right before an unmapped page, in a child process.
enum class Normalized { accepted, refused, read_past };
Normalized normalize_at_guard_page(const std::vector<uint8_t>& sample, std::size_t n, Encoding e,
                                   const dds_topic_descriptor_t* descriptor) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    // Our own handler, not the sanitizer's (which would report and exit 1): exit 4 says "read
    // past".
    struct sigaction sa {};
    sa.sa_handler = [](int) { ::_exit(4); };
    ::sigaction(SIGSEGV, &sa, nullptr);
    ::sigaction(SIGBUS, &sa, nullptr);
    const long page = ::sysconf(_SC_PAGESIZE);
    auto* map =
        static_cast<char*>(::mmap(nullptr, 2 * static_cast<std::size_t>(page),
                                  PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0));
    if (map == MAP_FAILED || ::mprotect(map + page, static_cast<std::size_t>(page), PROT_NONE))
      ::_exit(3);
    char* data = map + page - n;
    std::memcpy(data, sample.data() + 4, n);  // the payload, after the encapsulation header
    uint32_t off = 0;
    const bool ok = dds_stream_normalize_data(data, &off, static_cast<uint32_t>(n), e.big_endian,
                                              e.xcdr, descriptor->m_ops) != nullptr;
    ::_exit(ok ? 0 : 1);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFSIGNALED(status) || WEXITSTATUS(status) == 4) return Normalized::read_past;
  EXPECT_LT(WEXITSTATUS(status), 2) << "the child could not map its guard page";
  return WEXITSTATUS(status) == 0 ? Normalized::accepted : Normalized::refused;
}

struct Truncations {
  int accepted = 0;   // proper prefixes taken as a whole sample
  int read_past = 0;  // prefixes that made Cyclone read past their end
};
Truncations truncations(const std::vector<uint8_t>& sample, Encoding e,
                        const dds_topic_descriptor_t* descriptor) {
  Truncations t;
  const std::size_t payload = sample.size() - 4;
  EXPECT_EQ(normalize_at_guard_page(sample, payload, e, descriptor), Normalized::accepted)
      << e.name();
  for (std::size_t n = 0; n < payload; ++n) {
    switch (normalize_at_guard_page(sample, n, e, descriptor)) {
      case Normalized::accepted:
        ++t.accepted;
        break;
      case Normalized::read_past:
        ++t.read_past;
        break;
      case Normalized::refused:
        break;
    }
  }
  return t;
}

// Whole samples of every encoding read back right, many times over, straight from the bytes
// through Cyclone's deserializer; through a real writer and reader, as a subscription reads them,
// XCDR1 reads back right and XCDR2 is refused, naming its encoding.
template <class T, class Check>
void reads_back(std::vector<uint8_t> (*bytes_of)(Encoding), Check check) {
  CdrPath<T> path;
  for (const Encoding& e : kEncodings) {
    const auto bytes = bytes_of(e);
    for (bool via_reader : {false, true}) {
      for (int run = 0; run < 2000; ++run) {
        const auto m = path.read(bytes, via_reader);
        if (via_reader && e.xcdr == 2) {
          ASSERT_FALSE(m.has_value()) << e.name() << ", run " << run;
          // Cyclone swaps a payload to this machine's byte order on receipt, header included.
          ASSERT_NE(path.problem().find("encapsulation XCDR2 little-endian (00 07)"),
                    std::string::npos)
              << path.problem();
          ASSERT_NE(path.problem().find("is not XCDR1"), std::string::npos) << path.problem();
          continue;
        }
        ASSERT_TRUE(m.has_value()) << e.name() << ", run " << run << ": " << path.problem();
        check(*m);
        EXPECT_EQ(validate(*m), "");
      }
    }
  }
}

TEST(Cdr, CameraInfoOfEveryEncodingReadsBack) {
  reads_back<sensor_msgs::msg::CameraInfo>(camera_info_bytes, [](const auto& m) {
    EXPECT_EQ(m.header.frame_id, "camera_optical");
    EXPECT_EQ(m.width, 320u);
    EXPECT_EQ(m.distortion_model, "plumb_bob");
    ASSERT_EQ(m.d.size(), 5u);
    EXPECT_DOUBLE_EQ(m.d[4], 0.04);
    EXPECT_DOUBLE_EQ(m.k[8], 8.5);
    EXPECT_DOUBLE_EQ(m.p[11], 11.25);
    EXPECT_EQ(m.roi.width, 6u);
    EXPECT_TRUE(m.roi.do_rectify);
  });
}

TEST(Cdr, PoseStampedOfEveryEncodingReadsBack) {
  reads_back<geometry_msgs::msg::PoseStamped>(pose_stamped_bytes, [](const auto& m) {
    EXPECT_EQ(m.header.frame_id, "map");
    EXPECT_DOUBLE_EQ(m.pose.position.y, -2.5);
    EXPECT_DOUBLE_EQ(m.pose.orientation.w, 0.8);
  });
}

// XCDR1 of both byte orders: every truncated payload is refused, and nothing past its end is
// read; through the reader too.
TEST(Cdr, TruncatedXcdr1IsRefusedWithinTheBuffer) {
  for (const Encoding e : {Encoding{false, 1}, Encoding{true, 1}}) {
    for (const auto& [bytes, descriptor] :
         {std::pair{camera_info_bytes(e), &sensor_msgs_msg_dds__CameraInfo__desc},
          std::pair{pose_stamped_bytes(e), &geometry_msgs_msg_dds__PoseStamped__desc}}) {
      const Truncations t = truncations(bytes, e, descriptor);
      EXPECT_EQ(t.accepted, 0) << e.name() << " " << descriptor->m_typename;
      EXPECT_EQ(t.read_past, 0) << e.name() << " " << descriptor->m_typename;
    }
    CdrPath<geometry_msgs::msg::PoseStamped> path;
    const auto bytes = pose_stamped_bytes(e);
    for (std::size_t n = 0; n < bytes.size(); ++n) {
      const std::vector<uint8_t> cut(bytes.begin(), bytes.begin() + static_cast<long>(n));
      EXPECT_FALSE(path.read(cut, true).has_value()) << e.name() << ", " << n << " bytes";
    }
  }
}

// A subscription refuses samples that are not XCDR1 from another process, whole or truncated,
// as invalid, with the same rate-limited warning (naming the type, the topic and the encoding),
// and still gets the XCDR1 samples between them. Before the refusal, the whole XCDR2 samples read
// back through Cyclone's deserializer and reached the callback (and the truncated one read past
// its end there).
TEST(Cdr, SubscriptionRefusesXcdr2FromAnotherProcess) {
  using Pose = geometry_msgs::msg::PoseStamped;
  auto context = lookout::runtime::Context::create();
  auto node = lookout::testing::make_node(context, "cdr_reader");
  std::ostringstream log;
  node->logger_ptr()->sinks().push_back(std::make_shared<spdlog::sinks::ostream_sink_mt>(log));
  int xcdr1 = 0, xcdr2 = 0;
  const std::string topic = "/cdr_test/encodings";
  auto sub = node->create_subscription<Pose>(topic, "default", [&](const Pose& m) {
    if (m.header.frame_id == "xcdr1") ++xcdr1;
    if (m.header.frame_id == "map") ++xcdr2;
  });
  ::setenv(kWriterVariable, topic.c_str(), 1);
  lookout::testing::ChildProcess writer({std::filesystem::read_symlink("/proc/self/exe").string()});
  ::unsetenv(kWriterVariable);
  lookout::runtime::Executor ex(context);
  ex.add_node(node);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_TRUE(ex.spin_until([&] { return xcdr1 >= 5 && sub->rejected_count() >= 15; },
                            std::chrono::seconds(30)))
      << writer.err() << "XCDR1 received " << xcdr1 << ", refused " << sub->rejected_count();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  writer.signal(SIGKILL);
  EXPECT_EQ(xcdr2, 0);
  EXPECT_GE(xcdr1, 5);
  node->logger_ptr()->flush();
  const std::string text = log.str();
  EXPECT_NE(text.find("dropped an invalid geometry_msgs/msg/PoseStamped sample on "
                      "'/cdr_test/encodings': geometry_msgs/msg/PoseStamped: encapsulation XCDR2 "),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("is not XCDR1 (00 00 big-endian or 00 01 little-endian)"), std::string::npos)
      << text;
  const std::size_t warnings = lookout::testing::occurrences(text, "dropped an invalid");
  EXPECT_LE(warnings, 2u + static_cast<std::size_t>(seconds)) << "one a second at most: " << text;
}

// Cyclone 0.10.2's defect, pinned so that the report in docs/RELIABILITY.md stays true: in XCDR2,
// an 8-byte value (alone or in an array or sequence) cut short passes the bounds check; native
// byte order then accepts the truncated sample, swapped byte order swaps bytes past its end (a
// read and a write out of bounds). When a Cyclone update fixes it, this test fails: update the
// report and turn it into a plain refusal check.
TEST(Cdr, CycloneXcdr2TruncatedEightByteValuesPassItsBoundsCheck) {
  const Truncations native_pose = truncations(pose_stamped_bytes({false, 2}), {false, 2},
                                              &geometry_msgs_msg_dds__PoseStamped__desc);
  EXPECT_EQ(native_pose.read_past, 0);
  EXPECT_EQ(native_pose.accepted, 4) << "the last double cut by 1 to 4 bytes";
  const Truncations swapped_pose = truncations(pose_stamped_bytes({true, 2}), {true, 2},
                                               &geometry_msgs_msg_dds__PoseStamped__desc);
  EXPECT_EQ(swapped_pose.read_past, 28) << "each of the 7 doubles cut by 1 to 4 bytes";
  const Truncations swapped_camera =
      truncations(camera_info_bytes({true, 2}), {true, 2}, &sensor_msgs_msg_dds__CameraInfo__desc);
  EXPECT_GT(swapped_camera.read_past, 0);
  std::printf(
      "XCDR2 truncations: PoseStamped native %d accepted; swapped %d read past; "
      "CameraInfo swapped %d read past\n",
      native_pose.accepted, swapped_pose.read_past, swapped_camera.read_past);
}

}  // namespace
