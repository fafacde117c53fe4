// Intra-process delivery: the same immutable buffer reaches every local subscription.
#include <gtest/gtest.h>

#include "components/runtime/executor.hpp"
#include "components/runtime/node.hpp"
#include "msg/sensor_msgs.hpp"
#include "msg/std_msgs.hpp"
#include "tests/runtime/test_nodes.hpp"

using namespace lookout::runtime;
using lookout::testing::make_node;
using lookout::testing::occurrences;
using namespace std::chrono_literals;
using sensor_msgs::msg::Image;

namespace {

std::unique_ptr<Image> make_image(uint32_t w, uint32_t h) {
  auto img = std::make_unique<Image>();
  img->width = w;
  img->height = h;
  img->encoding = "rgb8";
  img->step = w * 3;
  img->data.assign(static_cast<std::size_t>(img->step) * h, 7);
  return img;
}

}  // namespace

TEST(IntraProcess, TwoSubscriptionsReceiveTheVeryBufferPublished) {
  auto c = Context::create();
  auto camera = make_node(c, "camera");
  auto vision = make_node(c, "vision");
  auto dashboard = make_node(c, "dashboard");
  const Image* seen_by_vision = nullptr;
  const Image* seen_by_dashboard = nullptr;
  const uint8_t* data_by_vision = nullptr;
  auto s1 = vision->create_subscription<Image>("/camera/image_raw", "sensor_data",
                                               [&](std::shared_ptr<const Image> m) {
                                                 seen_by_vision = m.get();
                                                 data_by_vision = m->data.data();
                                               });
  auto s2 = dashboard->create_subscription<Image>(
      "/camera/image_raw", "sensor_data",
      [&](std::shared_ptr<const Image> m) { seen_by_dashboard = m.get(); });
  auto pub = camera->create_publisher<Image>("/camera/image_raw", "sensor_data");
  std::shared_ptr<const Image> published(make_image(1920, 1080));
  pub->publish(published);
  Executor ex(c, 2);
  ex.add_node(camera);
  ex.add_node(vision);
  ex.add_node(dashboard);
  ASSERT_TRUE(ex.spin_until([&] { return seen_by_vision && seen_by_dashboard; }, 10s));
  EXPECT_EQ(seen_by_vision, published.get());
  EXPECT_EQ(seen_by_dashboard, published.get());
  EXPECT_EQ(data_by_vision, published->data.data());
  // Nothing left the process: no reader elsewhere, so nothing was serialized.
  EXPECT_EQ(pub->dds_write_count(), 0u);
  EXPECT_EQ(pub->local_subscription_count(), 2u);
  EXPECT_EQ(pub->remote_subscription_count(), 0u);
}

TEST(IntraProcess, OwnershipCallbackGetsACopyOnlyWhenItAsks) {
  auto c = Context::create();
  auto node = make_node(c, "n");
  const Image* shared_seen = nullptr;
  std::unique_ptr<Image> owned;
  auto s1 = node->create_subscription<Image>(
      "img", "default", [&](std::shared_ptr<const Image> m) { shared_seen = m.get(); });
  auto s2 = node->create_subscription<Image>("img", "default", [&](std::unique_ptr<Image> m) {
    m->data[0] = 99;  // it owns it: modifying must not affect the publisher's buffer
    owned = std::move(m);
  });
  auto pub = node->create_publisher<Image>("img");
  std::shared_ptr<const Image> published(make_image(4, 4));
  pub->publish(published);
  Executor ex(c);
  ex.add_node(node);
  ASSERT_TRUE(ex.spin_until([&] { return shared_seen && owned; }, 10s));
  EXPECT_EQ(shared_seen, published.get());
  EXPECT_NE(owned.get(), published.get());
  EXPECT_EQ(published->data[0], 7);
  EXPECT_EQ(owned->data[0], 99);
  EXPECT_EQ(owned->width, 4u);
}

TEST(IntraProcess, LateJoinerOnLatchedTopicGetsTheLastSample) {
  auto c = Context::create();
  auto node = make_node(c, "n");
  auto pub = node->create_publisher<std_msgs::msg::String>("/map_name", QosProfile::latched(1));
  std_msgs::msg::String a, b;
  a.data = "first";
  b.data = "second";
  pub->publish(a);
  pub->publish(b);
  std::vector<std::string> got;
  auto late = node->create_subscription<std_msgs::msg::String>(
      "/map_name", QosProfile::latched(1),
      [&](const std_msgs::msg::String& m) { got.push_back(m.data); });
  std::vector<std::string> volatile_got;
  auto late_volatile = node->create_subscription<std_msgs::msg::String>(
      "/map_name", "default",
      [&](const std_msgs::msg::String& m) { volatile_got.push_back(m.data); });
  Executor ex(c);
  ex.add_node(node);
  ex.spin_until([&] { return !got.empty(); }, 5s);
  ex.spin_until([] { return false; }, 50ms);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0], "second");
  EXPECT_TRUE(volatile_got.empty());  // a volatile subscription does not ask for history
}

TEST(IntraProcess, KeepLastDropsTheOldest) {
  auto c = Context::create();
  auto node = make_node(c, "n");
  QosProfile q = QosProfile::defaults();
  q.depth = 2;
  std::vector<std::string> got;
  auto sub = node->create_subscription<std_msgs::msg::String>(
      "t", q, [&](const std_msgs::msg::String& m) { got.push_back(m.data); });
  auto pub = node->create_publisher<std_msgs::msg::String>("t", q);
  for (const char* s : {"1", "2", "3", "4"}) {
    std_msgs::msg::String m;
    m.data = s;
    pub->publish(m);
  }
  Executor ex(c);
  ex.add_node(node);
  ex.spin_until([&] { return got.size() >= 2; }, 5s);
  EXPECT_EQ(got, (std::vector<std::string>{"3", "4"}));
  EXPECT_EQ(sub->dropped_count(), 2u);
}

TEST(IntraProcess, NamespacesAndRemappingsConnectTopics) {
  auto c = Context::create();
  auto camera = make_node(c, "camera", {{"image_raw", "/camera/image_raw"}}, "/robot1");
  auto vision = make_node(c, "vision", {{"image", "/camera/image_raw"}}, "/robot1");
  int got = 0;
  auto sub = vision->create_subscription<Image>("image", "default",
                                                [&](std::shared_ptr<const Image>) { ++got; });
  auto pub = camera->create_publisher<Image>("image_raw");
  EXPECT_EQ(pub->topic_name(), "/camera/image_raw");
  EXPECT_EQ(sub->topic_name(), "/camera/image_raw");
  pub->publish(make_image(2, 2));
  Executor ex(c);
  ex.add_node(camera);
  ex.add_node(vision);
  EXPECT_TRUE(ex.spin_until([&] { return got == 1; }, 5s));
}

TEST(IntraProcess, OneTopicOneType) {
  auto c = Context::create();
  auto node = make_node(c, "n");
  auto pub = node->create_publisher<Image>("shared");
  EXPECT_THROW(node->create_publisher<std_msgs::msg::String>("shared"), std::invalid_argument);
}
