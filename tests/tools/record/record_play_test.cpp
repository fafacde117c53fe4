// lookout record and lookout play over loopback DDS, on the test's own domain: what is
// published is what the file holds (every channel, schema, message count and field), play
// publishes it back (latched topics latched), and a recorder killed mid-way leaves a file that
// reads up to its last chunk.
//
// With $LOOKOUT_MCAP_KEEP=FILE, RecordsWhatWasPublished keeps its recording at FILE and writes
// FILE.expected.json (what was published) for the Node test (mcap_node_test.sh).
#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "components/runtime/context.hpp"
#include "components/runtime/names.hpp"
#include "idl/type_registry.hpp"
#include "msg/all_types.hpp"
#include "tests/integration/child_process.hpp"
#include "tools/record/bag_dds.hpp"
#include "tools/record/mcap.hpp"

namespace {

using namespace lookout;
using lookout::testing::ChildProcess;
using lookout::testing::TempDir;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

constexpr int kImages = 5;
constexpr int kStatuses = 3;

sensor_msgs::msg::Image image(int i) {
  sensor_msgs::msg::Image m;
  m.header.stamp.sec = 100 + i;
  m.header.stamp.nanosec = 250;
  m.header.frame_id = "camera_optical";
  m.height = 6;
  m.width = 8;
  m.encoding = "rgb8";
  m.step = 24;
  m.data.resize(6 * 24);
  for (std::size_t k = 0; k < m.data.size(); ++k) m.data[k] = static_cast<uint8_t>(k * 7 + i);
  return m;
}

nav_msgs::msg::OccupancyGrid grid() {
  nav_msgs::msg::OccupancyGrid m;
  m.header.stamp.sec = 42;
  m.header.frame_id = "map";
  m.info.resolution = 0.05f;
  m.info.width = 4;
  m.info.height = 3;
  m.info.origin.position.x = 1.5;
  m.info.origin.position.y = -2.0;
  m.info.origin.orientation.w = 1.0;
  m.data = {-1, 0, 100, 0, 0, 100, -1, -1, 50, 0, 0, 100};
  return m;
}

lookout_msgs::msg::SearchStatus status(int i) {
  lookout_msgs::msg::SearchStatus m;
  m.header.stamp.sec = 200 + i;
  m.header.frame_id = "map";
  m.request_id = 7;
  m.state = i + 1 < kStatuses ? lookout_msgs::msg::SearchStatus::LOOKING
                              : lookout_msgs::msg::SearchStatus::DONE;
  m.room_id = 1;
  m.node_id = 10 + i;
  m.view_id = static_cast<uint32_t>(i);
  m.views_done = static_cast<uint32_t>(i + 1);
  m.views_total = kStatuses;
  m.objects_left = {"book", "cup"};
  m.objects_found = {"mug"};
  m.images_taken = static_cast<uint32_t>(3 * i);
  m.robot_time = 1.5 * i;
  m.wall_time = 0.25;
  m.message = "view " + std::to_string(i);
  return m;
}

const char* tool(const char* env, const char* built) {
  const char* e = std::getenv(env);
  return e ? e : built;
}

// Writers and readers of the project's types on the test's DDS domain, raw (no runtime nodes),
// so that their QoS are exactly the test's.
class Dds {
 public:
  Dds() : context_(runtime::Context::create()) {}
  dds_entity_t participant() { return context_->participant(); }

  template <class T>
  dds_entity_t endpoint(bool writer, const std::string& topic, bool latched, bool keep_all) {
    const dds_entity_t t =
        context_->topic(runtime::dds_topic_name(topic), idl::TypeSupport<T>::descriptor());
    dds_qos_t* q = dds_create_qos();
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
    dds_qset_durability(q, latched ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
    dds_qset_history(q, keep_all ? DDS_HISTORY_KEEP_ALL : DDS_HISTORY_KEEP_LAST, 1);
    const dds_entity_t e = writer ? dds_create_writer(participant(), t, q, nullptr)
                                  : dds_create_reader(participant(), t, q, nullptr);
    dds_delete_qos(q);
    EXPECT_GT(e, 0) << dds_strretcode(e);
    return e;
  }

  template <class T>
  static void write(dds_entity_t writer, const T& m) {
    idl::BorrowArena arena;
    typename idl::TypeSupport<T>::CType c{};
    idl::TypeSupport<T>::to_c(m, c, arena);
    ASSERT_EQ(dds_write(writer, &c), 0);
  }

  // Every valid sample the reader has.
  template <class T>
  static std::vector<T> take(dds_entity_t reader) {
    using TS = idl::TypeSupport<T>;
    std::vector<T> out;
    for (;;) {
      void* samples[1] = {nullptr};
      dds_sample_info_t info;
      const dds_return_t n = dds_take(reader, samples, &info, 1, 1);
      if (n <= 0) break;
      if (info.valid_data) {
        T m;
        TS::from_c(*static_cast<const typename TS::CType*>(samples[0]), m);
        out.push_back(std::move(m));
      }
      dds_return_loan(reader, samples, n);
    }
    return out;
  }

  // A message from its recorded CDR, through Cyclone's own deserializer.
  template <class T>
  std::optional<T> decode(const uint8_t* data, std::size_t size) {
    return bag::from_cdr<T>(participant(), data, size);
  }

 private:
  std::shared_ptr<runtime::Context> context_;
};

bool wait_matched(dds_entity_t writer, std::chrono::seconds timeout = std::chrono::seconds(60)) {
  const auto until = Clock::now() + timeout;
  while (Clock::now() < until) {
    dds_publication_matched_status_t st{};
    if (dds_get_publication_matched_status(writer, &st) == 0 && st.current_count > 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

template <class F>
bool wait_until(F&& done, std::chrono::seconds timeout = std::chrono::seconds(60)) {
  const auto until = Clock::now() + timeout;
  while (Clock::now() < until) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return done();
}

// Publishes the known run with the recorder running, then stops it: the map (latched) before
// the recorder starts, images and statuses once the recorder has subscribed.
void record_run(Dds& dds, const std::string& out) {
  const dds_entity_t map = dds.endpoint<nav_msgs::msg::OccupancyGrid>(true, "/map", true, false);
  Dds::write(map, grid());
  const dds_entity_t images =
      dds.endpoint<sensor_msgs::msg::Image>(true, "/camera/image_raw", false, true);
  const dds_entity_t statuses =
      dds.endpoint<lookout_msgs::msg::SearchStatus>(true, "/search/status", false, true);
  ChildProcess recorder({tool("LOOKOUT_RECORD", LOOKOUT_RECORD), "--all", "--out", out});
  ASSERT_TRUE(wait_matched(map) && wait_matched(images) && wait_matched(statuses))
      << "the recorder did not subscribe: " << recorder.err();
  for (int i = 0; i < kImages; ++i) {
    Dds::write(images, image(i));
    if (i < kStatuses) Dds::write(statuses, status(i));
  }
  for (dds_entity_t w : {map, images, statuses}) {
    EXPECT_EQ(dds_wait_for_acks(w, DDS_SECS(60)), 0) << "the recorder did not acknowledge";
  }
  EXPECT_EQ(recorder.stop(std::chrono::milliseconds(30000)), 0) << recorder.err();
  for (dds_entity_t w : {map, images, statuses}) dds_delete(w);
}

std::string json_string(const std::string& s) {
  return "\"" + s + "\"";
}
template <class V>
std::string json_array(const V& v) {
  std::ostringstream os;
  os << "[";
  for (std::size_t i = 0; i < v.size(); ++i) os << (i ? "," : "") << static_cast<int>(v[i]);
  os << "]";
  return os.str();
}

// What the Node test checks the file against.
void write_expected(const std::string& path) {
  const auto im = image(0);
  const auto g = grid();
  const auto st = status(0);
  std::ofstream out(path);
  out << "{\n  \"channels\": {\n"
      << "    \"/camera/image_raw\": {\"schema\": \"sensor_msgs/msg/Image\", \"count\": " << kImages
      << "},\n"
      << "    \"/map\": {\"schema\": \"nav_msgs/msg/OccupancyGrid\", \"count\": 1},\n"
      << "    \"/search/status\": {\"schema\": \"lookout_msgs/msg/SearchStatus\", \"count\": "
      << kStatuses << "}\n  },\n"
      << "  \"image\": {\"sec\": " << im.header.stamp.sec
      << ", \"nanosec\": " << im.header.stamp.nanosec
      << ", \"frame_id\": " << json_string(im.header.frame_id) << ", \"height\": " << im.height
      << ", \"width\": " << im.width << ", \"encoding\": " << json_string(im.encoding)
      << ", \"step\": " << im.step << ", \"data\": " << json_array(im.data) << "},\n"
      << "  \"grid\": {\"sec\": " << g.header.stamp.sec
      << ", \"frame_id\": " << json_string(g.header.frame_id)
      << ", \"resolution\": " << g.info.resolution << ", \"width\": " << g.info.width
      << ", \"height\": " << g.info.height << ", \"origin_x\": " << g.info.origin.position.x
      << ", \"origin_y\": " << g.info.origin.position.y << ", \"data\": " << json_array(g.data)
      << "},\n"
      << "  \"status\": {\"sec\": " << st.header.stamp.sec
      << ", \"frame_id\": " << json_string(st.header.frame_id)
      << ", \"request_id\": " << st.request_id << ", \"state\": " << static_cast<int>(st.state)
      << ", \"room_id\": " << st.room_id << ", \"node_id\": " << st.node_id
      << ", \"views_done\": " << st.views_done << ", \"views_total\": " << st.views_total
      << ", \"objects_left\": [\"book\", \"cup\"]"
      << ", \"objects_found\": [\"mug\"], \"robot_time\": " << st.robot_time
      << ", \"message\": " << json_string(st.message) << "}\n}\n";
}

// One channel per project type, each with one zeroed sample as Cyclone serializes it: every
// generated .msg text, for the Node test to parse and check against the CDR layout.
void write_all_types(Dds& dds, const std::string& path) {
  mcap::Writer w(path);
  int n = 0;
  for (const auto& type : idl::all_types()) {
    const uint16_t schema = w.add_schema(type.ros_name, "ros2msg", type.msg_definition);
    const uint16_t channel = w.add_channel(schema, "/all/" + type.ros_name, "cdr", {});
    const dds_entity_t t =
        dds_create_topic(dds.participant(), type.descriptor,
                         ("all_types_" + std::to_string(n++)).c_str(), nullptr, nullptr);
    ASSERT_GT(t, 0) << type.ros_name;
    const dds_entity_t writer = dds_create_writer(dds.participant(), t, nullptr, nullptr);
    const dds_entity_t reader = dds_create_reader(dds.participant(), t, nullptr, nullptr);
    void* sample = dds_alloc(type.descriptor->m_size);
    ASSERT_EQ(dds_write(writer, sample), 0) << type.ros_name;
    dds_free(sample);
    ddsi_serdata* sd = nullptr;
    dds_sample_info_t info;
    ASSERT_EQ(dds_takecdr(reader, &sd, 1, &info, DDS_ANY_STATE), 1) << type.ros_name;
    std::vector<uint8_t> bytes(ddsi_serdata_size(sd));
    ddsi_serdata_to_ser(sd, 0, bytes.size(), bytes.data());
    ddsi_serdata_unref(sd);
    w.write(channel, 1, 1, bytes.data(), bytes.size());
    dds_delete(reader);
    dds_delete(writer);
  }
  w.close();
}

TEST(RecordPlay, RecordsWhatWasPublished) {
  TempDir dir("lookout-record-test");
  const char* keep = std::getenv("LOOKOUT_MCAP_KEEP");
  const std::string out = keep ? keep : (dir / "run.mcap").string();
  Dds dds;
  ASSERT_NO_FATAL_FAILURE(record_run(dds, out));

  mcap::Reader reader(out);
  ASSERT_TRUE(reader.has_summary());
  EXPECT_EQ(reader.header().profile, "ros2");
  std::map<std::string, uint16_t> by_topic;
  for (const auto& [id, c] : reader.channels()) {
    by_topic[c.topic] = id;
    EXPECT_EQ(c.message_encoding, "cdr");
    const std::string qos = c.metadata_value("offered_qos_profiles");
    EXPECT_NE(qos.find("reliability: 1"), std::string::npos) << c.topic << ": " << qos;
    EXPECT_NE(qos.find(c.topic == "/map" ? "durability: 1" : "durability: 2"), std::string::npos)
        << c.topic << ": " << qos;
    const auto& schema = reader.schemas().at(c.schema_id);
    EXPECT_EQ(schema.encoding, "ros2msg");
  }
  ASSERT_EQ(by_topic.size(), 3u);
  EXPECT_EQ(reader.schemas().at(reader.channels().at(by_topic["/camera/image_raw"]).schema_id).name,
            "sensor_msgs/msg/Image");
  ASSERT_TRUE(reader.statistics());
  EXPECT_EQ(reader.statistics()->message_count, static_cast<uint64_t>(kImages + kStatuses + 1));

  std::vector<sensor_msgs::msg::Image> images;
  std::vector<lookout_msgs::msg::SearchStatus> statuses;
  std::vector<nav_msgs::msg::OccupancyGrid> grids;
  uint64_t last_log = 0;
  reader.read_messages([&](const mcap::Message& m) {
    EXPECT_GE(m.log_time, last_log);
    last_log = m.log_time;
    EXPECT_GT(m.publish_time, 0u);
    EXPECT_GE(m.size, 4u);
    EXPECT_EQ(m.data[0], 0x00) << "CDR encapsulation header";
    if (m.channel_id == by_topic["/camera/image_raw"]) {
      auto d = dds.decode<sensor_msgs::msg::Image>(m.data, m.size);
      EXPECT_TRUE(d.has_value());
      if (d) images.push_back(*d);
    } else if (m.channel_id == by_topic["/search/status"]) {
      auto d = dds.decode<lookout_msgs::msg::SearchStatus>(m.data, m.size);
      EXPECT_TRUE(d.has_value());
      if (d) statuses.push_back(*d);
    } else if (m.channel_id == by_topic["/map"]) {
      auto d = dds.decode<nav_msgs::msg::OccupancyGrid>(m.data, m.size);
      EXPECT_TRUE(d.has_value());
      if (d) grids.push_back(*d);
    }
    return true;
  });
  ASSERT_EQ(images.size(), static_cast<std::size_t>(kImages));
  for (int i = 0; i < kImages; ++i) EXPECT_EQ(images[i], image(i)) << i;
  ASSERT_EQ(statuses.size(), static_cast<std::size_t>(kStatuses));
  for (int i = 0; i < kStatuses; ++i) EXPECT_EQ(statuses[i], status(i)) << i;
  ASSERT_EQ(grids.size(), 1u);
  EXPECT_EQ(grids[0], grid());
  if (keep) {
    write_expected(std::string(keep) + ".expected.json");
    write_all_types(dds, std::string(keep) + ".all_types.mcap");
  }
}

TEST(RecordPlay, PlaysARecordingBack) {
  TempDir dir("lookout-play-test");
  const std::string file = (dir / "run.mcap").string();
  Dds dds;
  ASSERT_NO_FATAL_FAILURE(record_run(dds, file));

  // Once, to the end: exactly what was recorded, in order.
  {
    const dds_entity_t images =
        dds.endpoint<sensor_msgs::msg::Image>(false, "/camera/image_raw", false, true);
    const dds_entity_t statuses =
        dds.endpoint<lookout_msgs::msg::SearchStatus>(false, "/search/status", false, true);
    const dds_entity_t map = dds.endpoint<nav_msgs::msg::OccupancyGrid>(false, "/map", true, false);
    ChildProcess play(
        {tool("LOOKOUT_PLAY", LOOKOUT_PLAY), file, "--rate", "10", "--wait-for-subscribers"});
    EXPECT_EQ(play.wait(std::chrono::seconds(120)), 0) << play.err();
    std::vector<sensor_msgs::msg::Image> got_images;
    std::vector<lookout_msgs::msg::SearchStatus> got_statuses;
    std::vector<nav_msgs::msg::OccupancyGrid> got_maps;
    wait_until([&] {
      for (auto& m : Dds::take<sensor_msgs::msg::Image>(images)) got_images.push_back(m);
      for (auto& m : Dds::take<lookout_msgs::msg::SearchStatus>(statuses))
        got_statuses.push_back(m);
      for (auto& m : Dds::take<nav_msgs::msg::OccupancyGrid>(map)) got_maps.push_back(m);
      return got_images.size() >= kImages && got_statuses.size() >= kStatuses && !got_maps.empty();
    });
    ASSERT_EQ(got_images.size(), static_cast<std::size_t>(kImages)) << play.err();
    for (int i = 0; i < kImages; ++i) EXPECT_EQ(got_images[i], image(i)) << i;
    ASSERT_EQ(got_statuses.size(), static_cast<std::size_t>(kStatuses));
    for (int i = 0; i < kStatuses; ++i) EXPECT_EQ(got_statuses[i], status(i)) << i;
    ASSERT_EQ(got_maps.size(), 1u);
    EXPECT_EQ(got_maps[0], grid());
    for (dds_entity_t e : {images, statuses, map}) dds_delete(e);
  }

  // Looping, only the map: it is published latched, so a subscriber that comes late gets it.
  {
    ChildProcess play(
        {tool("LOOKOUT_PLAY", LOOKOUT_PLAY), file, "--topics", "/map", "--loop", "--rate", "1"});
    const dds_entity_t late =
        dds.endpoint<nav_msgs::msg::OccupancyGrid>(false, "/map", true, false);
    std::vector<nav_msgs::msg::OccupancyGrid> got;
    ASSERT_TRUE(wait_until([&] {
      for (auto& m : Dds::take<nav_msgs::msg::OccupancyGrid>(late)) got.push_back(m);
      return !got.empty();
    })) << play.err();
    EXPECT_EQ(got[0], grid());
    dds_instance_handle_t writers[4];
    const dds_return_t n = dds_get_matched_publications(late, writers, 4);
    ASSERT_GE(n, 1);
    dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(late, writers[0]);
    ASSERT_NE(ep, nullptr);
    dds_durability_kind_t durability = DDS_DURABILITY_VOLATILE;
    EXPECT_TRUE(dds_qget_durability(ep->qos, &durability));
    EXPECT_EQ(durability, DDS_DURABILITY_TRANSIENT_LOCAL) << "the map is played latched";
    dds_builtintopic_free_endpoint(ep);
    EXPECT_EQ(play.stop(std::chrono::milliseconds(30000)), 0) << play.err();
    dds_delete(late);
  }

  // Bad input: a file that is not MCAP, and bad flags, are errors that say so.
  {
    lookout::testing::write_file(dir / "not.mcap", "not an mcap file at all");
    ChildProcess bad({tool("LOOKOUT_PLAY", LOOKOUT_PLAY), (dir / "not.mcap").string()});
    EXPECT_EQ(bad.wait(std::chrono::seconds(60)), 1);
    EXPECT_NE(bad.err().find("not an MCAP file"), std::string::npos) << bad.err();
    ChildProcess rate({tool("LOOKOUT_PLAY", LOOKOUT_PLAY), file, "--rate", "0"});
    EXPECT_EQ(rate.wait(std::chrono::seconds(60)), 2);
    ChildProcess neither({tool("LOOKOUT_RECORD", LOOKOUT_RECORD), "--out", file});
    EXPECT_EQ(neither.wait(std::chrono::seconds(60)), 2);
    EXPECT_NE(neither.err().find("--topics A,B or --all"), std::string::npos) << neither.err();
  }
}

TEST(RecordPlay, AKilledRecorderLeavesAFileReadableUpToItsLastChunk) {
  TempDir dir("lookout-record-kill-test");
  const std::string file = (dir / "killed.mcap").string();
  Dds dds;
  const dds_entity_t images =
      dds.endpoint<sensor_msgs::msg::Image>(true, "/camera/image_raw", false, true);
  ChildProcess recorder({tool("LOOKOUT_RECORD", LOOKOUT_RECORD), "--topics", "/camera/image_raw",
                         "--chunk-size", "1", "--out", file});
  ASSERT_TRUE(wait_matched(images)) << recorder.err();
  // About five images a chunk: publish until several chunks are in the file, then kill it.
  int published = 0;
  const bool grew = wait_until([&] {
    Dds::write(images, image(published++));
    std::error_code ec;
    return fs::file_size(file, ec) > 6000 && !ec;
  });
  ASSERT_TRUE(grew) << recorder.err();
  recorder.signal(SIGKILL);
  EXPECT_EQ(recorder.wait(std::chrono::seconds(30)), 128 + SIGKILL);

  mcap::Reader reader(file);
  EXPECT_FALSE(reader.has_summary());
  ASSERT_EQ(reader.channels().size(), 1u);
  int n = 0;
  uint32_t sequence = 0;
  reader.read_messages([&](const mcap::Message& m) {
    EXPECT_EQ(m.sequence, sequence++);
    auto d = dds.decode<sensor_msgs::msg::Image>(m.data, m.size);
    EXPECT_TRUE(d.has_value());
    if (d) {
      EXPECT_EQ(*d, image(n));
    }
    ++n;
    return true;
  });
  EXPECT_GE(n, 10) << "whole chunks of about five";
  EXPECT_LE(n, published);

  // lookout play reads it too (by scanning), with nobody listening.
  ChildProcess play({tool("LOOKOUT_PLAY", LOOKOUT_PLAY), file, "--rate", "100"});
  EXPECT_EQ(play.wait(std::chrono::seconds(120)), 0) << play.err();
  EXPECT_NE(play.err().find("has no summary"), std::string::npos) << play.err();
  dds_delete(images);
}

// --max-size stops the recording (no split) with a whole file: summary and all.
TEST(RecordPlay, MaxSizeStopsTheRecording) {
  TempDir dir("lookout-record-max-size-test");
  const std::string file = (dir / "small.mcap").string();
  Dds dds;
  const dds_entity_t images =
      dds.endpoint<sensor_msgs::msg::Image>(true, "/camera/image_raw", false, true);
  ChildProcess recorder(
      {tool("LOOKOUT_RECORD", LOOKOUT_RECORD), "--all", "--max-size", "0.01", "--out", file});
  ASSERT_TRUE(wait_matched(images)) << recorder.err();
  int published = 0;
  std::optional<int> code;
  ASSERT_TRUE(wait_until([&] {
    Dds::write(images, image(published++));
    code = recorder.wait(std::chrono::milliseconds(0));
    return code.has_value();
  })) << recorder.err();
  EXPECT_EQ(code, 0) << recorder.err();
  EXPECT_NE(recorder.err().find("reached --max-size"), std::string::npos) << recorder.err();
  mcap::Reader reader(file);
  EXPECT_TRUE(reader.has_summary());
  ASSERT_TRUE(reader.statistics());
  EXPECT_GT(reader.statistics()->message_count, 0u);
  EXPECT_LE(reader.statistics()->message_count, static_cast<uint64_t>(published));
  EXPECT_GE(fs::file_size(file), 10240u);
  dds_delete(images);
}

}  // namespace
