// The Recorder component in a process with its publishers: messages reach it zero-copy (the
// publisher writes nothing to DDS for it), latched ones too, and the file holds them all, in the
// ros2 profile, decodable by Cyclone.
#include "tools/record/recorder_component.hpp"

#include <dds/ddsi/ddsi_serdata.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <map>
#include <string>

#include "components/runtime/executor.hpp"
#include "components/runtime/parameters.hpp"
#include "msg/all_types.hpp"
#include "tests/integration/child_process.hpp"
#include "tests/runtime/test_nodes.hpp"
#include "tools/record/bag_dds.hpp"

namespace {

using namespace lookout;
using namespace std::chrono_literals;

sensor_msgs::msg::Image image(int i) {
  sensor_msgs::msg::Image m;
  m.header.stamp.sec = i;
  m.header.frame_id = "camera";
  m.height = 4;
  m.width = 5;
  m.encoding = "mono8";
  m.step = 5;
  m.data.assign(20, static_cast<uint8_t>(i));
  return m;
}

nav_msgs::msg::OccupancyGrid grid() {
  nav_msgs::msg::OccupancyGrid m;
  m.header.frame_id = "map";
  m.info.resolution = 0.1f;
  m.info.width = 2;
  m.info.height = 2;
  m.data = {0, 100, -1, 0};
  return m;
}

template <class T>
std::optional<T> decode(dds_entity_t participant, const mcap::Message& msg) {
  return bag::from_cdr<T>(participant, msg.data, msg.size);
}

runtime::NodeOptions recorder_options(const std::shared_ptr<runtime::Context>& c,
                                      const std::map<std::string, std::string>& yaml) {
  runtime::NodeOptions o;
  o.context = c;
  o.name = "recorder";
  o.class_name = "lookout::record::Recorder";
  for (const auto& [k, v] : yaml) o.parameters[k] = runtime::ParameterOverride{YAML::Load(v), {}};
  return o;
}

TEST(RecorderComponent, RecordsItsOwnProcessZeroCopy) {
  lookout::testing::TempDir dir("lookout-recorder-component-test");
  const std::string file = (dir / "in_process.mcap").string();
  auto c = runtime::Context::create();
  auto camera = lookout::testing::make_node(c, "camera");
  auto images =
      camera->create_publisher<sensor_msgs::msg::Image>("/camera/image_raw", "sensor_data");
  auto map = camera->create_publisher<nav_msgs::msg::OccupancyGrid>("/map", "latched");
  map->publish(grid());  // before the recorder exists: it gets it as a late joiner

  constexpr int kImages = 12;
  {
    auto recorder = std::make_shared<record::Recorder>(
        recorder_options(c, {{"out", file}, {"topics", "[/camera/image_raw, map]"}}));
    runtime::Executor ex(c, 2);
    ex.add_node(camera);
    ex.add_node(recorder);
    ASSERT_TRUE(ex.spin_until(
        [&] {
          return images->local_subscription_count() > 0 && map->local_subscription_count() > 0;
        },
        60s));
    ASSERT_TRUE(ex.spin_until([&] { return recorder->messages_written() >= 1; }, 60s));
    for (int i = 0; i < kImages; ++i) {
      images->publish(image(i));
      ASSERT_TRUE(ex.spin_until(
          [&] { return recorder->messages_written() >= static_cast<uint64_t>(i + 2); }, 60s))
          << i;
    }
    EXPECT_EQ(recorder->messages_dropped(), 0u);
    // Zero-copy: nothing went through DDS for the recorder.
    EXPECT_EQ(images->dds_write_count(), 0u);
    ex.remove_node(recorder);
  }  // the recorder closes its file

  mcap::Reader reader(file);
  ASSERT_TRUE(reader.has_summary());
  EXPECT_EQ(reader.header().profile, "ros2");
  std::map<std::string, uint16_t> by_topic;
  for (const auto& [id, ch] : reader.channels()) by_topic[ch.topic] = id;
  ASSERT_EQ(by_topic.size(), 2u);
  EXPECT_NE(reader.channels()
                .at(by_topic["/map"])
                .metadata_value("offered_qos_profiles")
                .find("durability: 1"),
            std::string::npos);
  int n = 0, maps = 0;
  reader.read_messages([&](const mcap::Message& m) {
    if (m.channel_id == by_topic["/map"]) {
      auto g = decode<nav_msgs::msg::OccupancyGrid>(c->participant(), m);
      EXPECT_TRUE(g && *g == grid());
      ++maps;
    } else {
      auto im = decode<sensor_msgs::msg::Image>(c->participant(), m);
      EXPECT_TRUE(im && *im == image(n)) << n;
      ++n;
    }
    return true;
  });
  EXPECT_EQ(n, kImages);
  EXPECT_EQ(maps, 1);
}

// lookout_container --check constructs components: that must not truncate a recording.
TEST(RecorderComponent, ConstructedButNeverRunItWritesNoFile) {
  lookout::testing::TempDir dir("lookout-recorder-check-test");
  const std::string file = (dir / "kept.mcap").string();
  lookout::testing::write_file(file, "an earlier recording");
  auto c = runtime::Context::create();
  { record::Recorder recorder(recorder_options(c, {{"out", file}})); }
  EXPECT_EQ(lookout::testing::read_file(file), "an earlier recording");
}

TEST(RecorderComponent, WithoutAFileItIsAParameterError) {
  auto c = runtime::Context::create();
  EXPECT_THROW(record::Recorder(recorder_options(c, {})), runtime::ParameterError);
  EXPECT_THROW(record::Recorder(recorder_options(c, {{"out", "/no/such/dir/x.mcap"}})),
               runtime::ParameterError);
}

}  // namespace
