// QoS request/offer rules across processes: DDS does not match a reliable reader with a
// best-effort writer, so the subscription gets nothing; it warns, naming the topic and both QoS,
// as an in-process pair does (tests/runtime/qos_matching_test.cpp). A best-effort subscription
// beside it gets the samples.
#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>

#include <signal.h>

#include <sstream>

#include "components/runtime/executor.hpp"
#include "components/runtime/node.hpp"
#include "msg/sensor_msgs.hpp"
#include "tests/integration/child_process.hpp"

using namespace lookout::runtime;
using namespace lookout::testing;
using namespace std::chrono_literals;
using sensor_msgs::msg::Image;

TEST(IncompatibleQos, ReliableSubscriptionWarnsOfABestEffortPublisherInAnotherProcess) {
  auto c = Context::create();
  NodeOptions o;
  o.context = c;
  o.name = "viewer";
  auto node = std::make_shared<Node>(o);
  std::ostringstream log;
  node->logger_ptr()->sinks().push_back(std::make_shared<spdlog::sinks::ostream_sink_mt>(log));
  int reliable_got = 0, best_effort_got = 0;
  auto reliable = node->create_subscription<Image>("/camera/image_raw", "default",
                                                   [&](const Image&) { ++reliable_got; });
  auto best_effort = node->create_subscription<Image>("/camera/image_raw", "sensor_data",
                                                      [&](const Image&) { ++best_effort_got; });
  ChildProcess raw({LOOKOUT_RAW_PUBLISHER, "/camera/image_raw", "30", "best_effort"});
  Executor ex(c);
  ex.add_node(node);
  EXPECT_TRUE(ex.spin_until(
      [&] { return best_effort_got >= 10 && reliable->incompatible_remote_count() >= 1; }, 60s))
      << raw.err();
  raw.signal(SIGKILL);
  EXPECT_EQ(reliable_got, 0);
  EXPECT_EQ(reliable->incompatible_remote_count(), 1u);
  EXPECT_EQ(best_effort->incompatible_remote_count(), 0u);
  node->logger_ptr()->flush();
  const std::string t = log.str();
  std::cout << t;
  EXPECT_NE(t.find("incompatible QoS on '/camera/image_raw': a subscription requesting reliable, "
                   "volatile, keep_last 10 gets nothing from a publisher in another process "
                   "offering best_effort (reliability)"),
            std::string::npos)
      << t;
}
