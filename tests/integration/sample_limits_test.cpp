// Per-topic sample size limits over DDS: a raw Cyclone publisher in another process sends a
// 640x480 image (921600 bytes of pixels) then a 4x3 one, over and over. A subscription limited to
// 100000 bytes refuses the large ones before they are deserialized, with a rate-limited warning
// naming the topic, the size and the limit, and still gets every small one after them; a
// subscription at the default limit (64 MiB for images) gets both.
#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>

#include <signal.h>

#include <atomic>
#include <sstream>

#include "components/runtime/executor.hpp"
#include "components/runtime/node.hpp"
#include "msg/sensor_msgs.hpp"
#include "tests/integration/child_process.hpp"
#include "tests/runtime/test_nodes.hpp"

using namespace lookout::runtime;
using lookout::testing::make_node;
using lookout::testing::occurrences;
using namespace lookout::testing;
using namespace std::chrono_literals;
using sensor_msgs::msg::Image;

namespace {}  // namespace

TEST(SampleLimits, OversizedImageIsRefusedBeforeTheCallbackAndTheNextOneArrives) {
  auto c = Context::create();
  auto vision = make_node(c, "vision");
  auto dashboard = make_node(c, "dashboard");
  std::ostringstream log;
  vision->logger_ptr()->sinks().push_back(std::make_shared<spdlog::sinks::ostream_sink_mt>(log));

  int small = 0, large = 0, other_small = 0, other_large = 0;
  SubscriptionOptions limited;
  limited.max_sample_bytes = 100000;
  auto sub = vision->create_subscription<Image>(
      "/camera/image_raw", "default",
      [&](const Image& m) { (m.width == 4 && m.data.size() == 36 ? small : large)++; }, limited);
  auto unlimited = dashboard->create_subscription<Image>(
      "/camera/image_raw", "default",
      [&](const Image& m) { (m.width == 640 ? other_large : other_small)++; });
  EXPECT_EQ(sub->max_sample_bytes(), 100000u);
  EXPECT_EQ(unlimited->max_sample_bytes(), 64u << 20);

  ChildProcess raw({LOOKOUT_RAW_PUBLISHER, "/camera/image_raw", "30", "oversized"});
  Executor ex(c);
  ex.add_node(vision);
  ex.add_node(dashboard);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_TRUE(ex.spin_until(
      [&] { return small >= 20 && sub->oversized_count() >= 20 && other_large >= 5; }, 60s))
      << raw.err() << "small " << small << ", refused " << sub->oversized_count()
      << ", large at the default limit " << other_large;
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  raw.signal(SIGKILL);

  // The callback never saw a large one; the small ones after each refused one arrived.
  EXPECT_EQ(large, 0);
  EXPECT_GE(small, 20);
  EXPECT_EQ(sub->rejected_count(), 0u);
  EXPECT_GE(other_small, 5);
  EXPECT_EQ(unlimited->oversized_count(), 0u);

  // One warning per topic every 5 s at most, naming the topic, the size and the limit.
  vision->logger_ptr()->flush();
  const std::string text = log.str();
  std::cout << text;
  EXPECT_NE(text.find("refused a sensor_msgs/msg/Image sample on '/camera/image_raw' of 9216"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("the limit is 100000 bytes"), std::string::npos) << text;
  EXPECT_NE(text.find("refused on this topic so far"), std::string::npos) << text;
  const std::size_t warnings = occurrences(text, "refused a sensor_msgs/msg/Image");
  EXPECT_GE(warnings, 1u);
  EXPECT_LE(warnings, 1u + static_cast<std::size_t>(seconds / 5.0)) << text;
}
