#include "components/runtime/executor.hpp"
#include "tests/runtime/test_nodes.hpp"

#include <gtest/gtest.h>
#include <signal.h>

#include <atomic>
#include <thread>

#include "components/runtime/node.hpp"
#include "msg/std_msgs.hpp"

using namespace lookout::runtime;
using lookout::testing::make_node;
using lookout::testing::occurrences;
using namespace std::chrono_literals;
using std_msgs::msg::String;

namespace {

String text(const std::string& s) {
  String m;
  m.data = s;
  return m;
}

}  // namespace

TEST(Executor, TimersFireRepeatedly) {
  auto c = Context::create();
  auto node = make_node(c, "n");
  std::atomic<int> ticks{0};
  auto timer = node->create_timer(5ms, [&] { ++ticks; });
  Executor ex(c);
  ex.add_node(node);
  EXPECT_TRUE(ex.spin_until([&] { return ticks >= 5; }, 10s));
  timer->cancel();
  const int after_cancel = ticks;
  ex.spin_until([] { return false; }, 50ms);
  EXPECT_EQ(ticks, after_cancel);
}

TEST(Executor, DeliversMessagesPublishedBeforeAndDuringSpin) {
  auto c = Context::create();
  auto node = make_node(c, "n");
  std::vector<std::string> got;
  auto sub = node->create_subscription<String>("chatter", "default",
                                               [&](const String& m) { got.push_back(m.data); });
  auto pub = node->create_publisher<String>("chatter");
  pub->publish(text("a"));
  auto timer = node->create_timer(2ms, [&] {
    if (got.size() == 1) pub->publish(text("b"));
  });
  Executor ex(c);
  ex.add_node(node);
  EXPECT_TRUE(ex.spin_until([&] { return got.size() >= 2; }, 10s));
  EXPECT_EQ(got[0], "a");
  EXPECT_EQ(got[1], "b");
}

TEST(Executor, CancelFromAnotherThreadEndsSpin) {
  auto c = Context::create();
  auto node = make_node(c, "n");
  Executor ex(c, 2);
  ex.add_node(node);
  std::thread t([&] {
    std::this_thread::sleep_for(50ms);
    ex.cancel();
  });
  ex.spin();  // returns only because of cancel()
  t.join();
  SUCCEED();
}

TEST(Executor, ContextShutdownEndsSpin) {
  auto c = Context::create();
  auto node = make_node(c, "n");
  Executor ex(c);
  ex.add_node(node);
  std::thread t([&] {
    std::this_thread::sleep_for(50ms);
    c->shutdown();
  });
  ex.spin();
  t.join();
  EXPECT_FALSE(c->ok());
}

TEST(Executor, MultiThreadedRunsCallbacksOfDifferentEntitiesConcurrently) {
  auto c = Context::create();
  auto node = make_node(c, "n");
  std::atomic<int> inside{0};
  std::atomic<int> max_inside{0};
  std::atomic<int> done{0};
  auto slow = [&](const String&) {
    const int now = ++inside;
    int seen = max_inside;
    while (now > seen && !max_inside.compare_exchange_weak(seen, now)) {
    }
    // Wait (bounded) for the other callback to enter: only possible if both run at once.
    for (int i = 0; i < 200 && max_inside < 2; ++i) std::this_thread::sleep_for(5ms);
    --inside;
    ++done;
  };
  auto s1 = node->create_subscription<String>("a", "default", slow);
  auto s2 = node->create_subscription<String>("b", "default", slow);
  auto pa = node->create_publisher<String>("a");
  auto pb = node->create_publisher<String>("b");
  pa->publish(text("x"));
  pb->publish(text("y"));
  Executor ex(c, 2);
  ex.add_node(node);
  std::thread spinner([&] { ex.spin(); });
  for (int i = 0; i < 400 && done < 2; ++i) std::this_thread::sleep_for(5ms);
  ex.cancel();
  spinner.join();
  EXPECT_EQ(done, 2);
  EXPECT_EQ(max_inside, 2);
}

TEST(Executor, MultiThreadedKeepsOneSubscriptionInOrderAndSerial) {
  auto c = Context::create();
  auto node = make_node(c, "n");
  std::atomic<int> inside{0};
  bool overlapped = false;
  std::vector<int> order;
  QosProfile keep_all = QosProfile::defaults();
  keep_all.history = History::kKeepAll;
  auto sub = node->create_subscription<String>("seq", keep_all, [&](const String& m) {
    if (++inside > 1) overlapped = true;
    order.push_back(std::stoi(m.data));
    std::this_thread::sleep_for(1ms);
    --inside;
  });
  auto pub = node->create_publisher<String>("seq", keep_all);
  for (int i = 0; i < 50; ++i) pub->publish(text(std::to_string(i)));
  Executor ex(c, 3);
  ex.add_node(node);
  std::thread spinner([&] { ex.spin(); });
  for (int i = 0; i < 1000 && order.size() < 50; ++i) std::this_thread::sleep_for(5ms);
  ex.cancel();
  spinner.join();
  ASSERT_EQ(order.size(), 50u);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(order[i], i);
  EXPECT_FALSE(overlapped);
}

TEST(Executor, ThrowingCallbackDoesNotStopTheExecutor) {
  auto c = Context::create();
  auto node = make_node(c, "n");
  int calls = 0;
  auto sub = node->create_subscription<String>("x", "default", [&](const String& m) {
    ++calls;
    if (m.data == "bad") throw std::runtime_error("bad message");
  });
  auto pub = node->create_publisher<String>("x");
  pub->publish(text("bad"));
  pub->publish(text("good"));
  Executor ex(c);
  ex.add_node(node);
  EXPECT_TRUE(ex.spin_until([&] { return calls == 2; }, 10s));
}

TEST(Executor, NodesAddedWhileSpinningAreServed) {
  auto c = Context::create();
  auto first = make_node(c, "first");
  Executor ex(c, 2);
  ex.add_node(first);
  std::thread spinner([&] { ex.spin(); });
  auto second = make_node(c, "second");
  std::atomic<int> ticks{0};
  auto timer = second->create_timer(2ms, [&] { ++ticks; });
  ex.add_node(second);
  for (int i = 0; i < 1000 && ticks < 3; ++i) std::this_thread::sleep_for(5ms);
  ex.cancel();
  spinner.join();
  EXPECT_GE(ticks, 3);
}

TEST(Executor, SigintShutsTheContextDown) {
  auto c = Context::create();
  install_signal_handlers(c);
  auto node = make_node(c, "n");
  Executor ex(c);
  ex.add_node(node);
  std::thread t([] {
    std::this_thread::sleep_for(50ms);
    kill(getpid(), SIGINT);
  });
  ex.spin();
  t.join();
  EXPECT_FALSE(c->ok());
}
