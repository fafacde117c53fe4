// In-process QoS request/offer rules: publishers and subscriptions of one process match as DDS
// matches them between processes. A subscription requesting reliable gets nothing from a
// best-effort publisher, one requesting transient local nothing from a volatile one, and the
// context warns once per pair, naming the topic and both QoS; compatible pairs still get samples.
#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>

#include <sstream>

#include "components/runtime/executor.hpp"
#include "components/runtime/node.hpp"
#include "msg/std_msgs.hpp"
#include "tests/runtime/test_nodes.hpp"

using namespace lookout::runtime;
using lookout::testing::make_node;
using lookout::testing::occurrences;
using namespace std::chrono_literals;
using std_msgs::msg::String;

namespace {

// The context's warnings, as a user reads them.
struct CapturedLog {
  explicit CapturedLog(const std::shared_ptr<Context>& c) : logger(c->logger()) {
    logger->sinks().push_back(std::make_shared<spdlog::sinks::ostream_sink_mt>(out));
  }
  std::string text() {
    logger->flush();
    return out.str();
  }
  std::shared_ptr<spdlog::logger> logger;
  std::ostringstream out;
};

String text(const std::string& s) {
  String m;
  m.data = s;
  return m;
}

}  // namespace

TEST(QosMatching, IncompatiblePoliciesFollowDds) {
  const auto reliable = QosProfile::defaults();
  const auto best_effort = QosProfile::sensor_data();
  const auto latched = QosProfile::latched();
  auto best_effort_latched = latched;
  best_effort_latched.reliability = Reliability::kBestEffort;
  // incompatible_policies(offered, requested)
  EXPECT_EQ(incompatible_policies(best_effort, reliable), "reliability");
  EXPECT_EQ(incompatible_policies(reliable, latched), "durability");
  EXPECT_EQ(incompatible_policies(best_effort, latched), "reliability and durability");
  EXPECT_EQ(incompatible_policies(reliable, best_effort), "");
  EXPECT_EQ(incompatible_policies(latched, reliable), "");
  EXPECT_EQ(incompatible_policies(latched, best_effort), "");
  EXPECT_EQ(incompatible_policies(best_effort_latched, best_effort), "");
  EXPECT_EQ(incompatible_policies(best_effort_latched, latched), "reliability");
  EXPECT_EQ(incompatible_policies(latched, latched), "");
}

TEST(QosMatching, ReliableSubscriptionGetsNothingFromABestEffortPublisherAndIsWarnedOnce) {
  auto c = Context::create();
  CapturedLog log(c);
  auto node = make_node(c, "n");
  int reliable_got = 0, best_effort_got = 0;
  auto pub = node->create_publisher<String>("/chatter", "sensor_data");
  auto reliable = node->create_subscription<String>("/chatter", "default",
                                                    [&](const String&) { ++reliable_got; });
  auto best_effort = node->create_subscription<String>("/chatter", "sensor_data",
                                                       [&](const String&) { ++best_effort_got; });
  Executor ex(c);
  ex.add_node(node);
  for (int i = 0; i < 5; ++i) pub->publish(text("hello"));
  ASSERT_TRUE(ex.spin_until([&] { return best_effort_got == 5; }, 10s));
  ex.spin_until([] { return false; }, 200ms);
  EXPECT_EQ(reliable_got, 0);
  EXPECT_EQ(c->incompatible_qos_count(), 1u);
  const std::string t = log.text();
  EXPECT_NE(t.find("incompatible QoS on '/chatter': a subscription requesting reliable, volatile, "
                   "keep_last 10 gets nothing from a publisher offering best_effort, volatile, "
                   "keep_last 5 in this process (reliability"),
            std::string::npos)
      << t;
  // Once per pair, however many samples.
  EXPECT_EQ(occurrences(t, "incompatible QoS"), 1u) << t;
}

TEST(QosMatching, TransientLocalSubscriptionGetsNothingFromAVolatilePublisher) {
  auto c = Context::create();
  CapturedLog log(c);
  auto node = make_node(c, "n");
  int latched_got = 0, volatile_got = 0;
  // The subscription first: the pair is checked when the publisher comes, too.
  auto latched =
      node->create_subscription<String>("/map", "latched", [&](const String&) { ++latched_got; });
  auto pub = node->create_publisher<String>("/map", "default");
  auto vol =
      node->create_subscription<String>("/map", "default", [&](const String&) { ++volatile_got; });
  Executor ex(c);
  ex.add_node(node);
  pub->publish(text("map"));
  ASSERT_TRUE(ex.spin_until([&] { return volatile_got == 1; }, 10s));
  ex.spin_until([] { return false; }, 200ms);
  EXPECT_EQ(latched_got, 0);
  // A later transient-local subscription gets no history from it either, and is warned of too.
  int late_got = 0;
  auto late =
      node->create_subscription<String>("/map", "latched", [&](const String&) { ++late_got; });
  ex.spin_until([] { return false; }, 200ms);
  EXPECT_EQ(late_got, 0);
  EXPECT_EQ(c->incompatible_qos_count(), 2u);
  const std::string t = log.text();
  EXPECT_EQ(occurrences(t,
                        "incompatible QoS on '/map': a subscription requesting reliable, "
                        "transient_local, keep_last 1 gets nothing from a publisher offering "
                        "reliable, volatile, keep_last 10 in this process (durability"),
            2u)
      << t;
}

TEST(QosMatching, CompatiblePairsStillGetSamples) {
  auto c = Context::create();
  CapturedLog log(c);
  auto node = make_node(c, "n");
  // Reliable offered, best effort requested; transient local offered, volatile requested; and
  // transient local both ways, whose late joiner gets the history.
  auto reliable_pub = node->create_publisher<String>("/a", "default");
  auto latched_pub = node->create_publisher<String>("/b", "latched");
  int a = 0, b_volatile = 0, b_latched = 0;
  auto sa = node->create_subscription<String>("/a", "sensor_data", [&](const String&) { ++a; });
  auto sb =
      node->create_subscription<String>("/b", "default", [&](const String&) { ++b_volatile; });
  reliable_pub->publish(text("a"));
  latched_pub->publish(text("b"));
  auto late =
      node->create_subscription<String>("/b", "latched", [&](const String&) { ++b_latched; });
  Executor ex(c);
  ex.add_node(node);
  EXPECT_TRUE(ex.spin_until([&] { return a == 1 && b_volatile == 1 && b_latched == 1; }, 10s))
      << a << " " << b_volatile << " " << b_latched;
  EXPECT_EQ(c->incompatible_qos_count(), 0u);
  EXPECT_EQ(log.text().find("incompatible QoS"), std::string::npos) << log.text();
}
