// Integration over loopback DDS: the container in one process, subscribers and the
// `lookout topic` tools in others. Each test binary runs on its own DDS domain (CTest sets
// LOOKOUT_DOMAIN_ID and a loopback-only CYCLONEDDS_URI).
#include <gtest/gtest.h>

#include <signal.h>

#include <atomic>
#include <fstream>
#include <thread>
#include <vector>

#include "components/runtime/executor.hpp"
#include "components/runtime/node.hpp"
#include "msg/lookout_msgs.hpp"
#include "msg/sensor_msgs.hpp"
#include "msg/std_msgs.hpp"
#include "tests/integration/child_process.hpp"
#include "tests/integration/split_launch.hpp"
#include "tests/runtime/test_nodes.hpp"

using namespace lookout::runtime;
using lookout::testing::make_node;
using lookout::testing::occurrences;
using namespace lookout::testing;
using namespace std::chrono_literals;

namespace {

const std::string kContainer = LOOKOUT_CONTAINER;
const std::string kTopicTool = LOOKOUT_TOPIC_TOOL;

std::filesystem::path camera_launch(const TempDir& dir, const std::string& extra = "") {
  write_file(dir / "camera.launch.yaml", R"(components:
  - name: camera
    class: lookout::demo::SyntheticCamera
    parameters: {width: 320, height: 240, rate: 50.0}
    remappings: {image_raw: /camera/image_raw}
)" + extra);
  return dir / "camera.launch.yaml";
}

}  // namespace

TEST(Dds, ContainerSendsImagesToAnotherProcess) {
  const TempDir dir("lookout-launch");
  ChildProcess container({kContainer, camera_launch(dir).string()});
  auto c = Context::create();
  auto node = make_node(c, "viewer");
  std::vector<std::shared_ptr<const sensor_msgs::msg::Image>> got;
  auto sub = node->create_subscription<sensor_msgs::msg::Image>(
      "/camera/image_raw", "sensor_data",
      [&](std::shared_ptr<const sensor_msgs::msg::Image> m) { got.push_back(m); });
  Executor ex(c);
  ex.add_node(node);
  EXPECT_TRUE(ex.spin_until([&] { return got.size() >= 5; }, 30s)) << container.err();
  ASSERT_FALSE(got.empty());
  EXPECT_EQ(got[0]->width, 320u);
  EXPECT_EQ(got[0]->height, 240u);
  EXPECT_EQ(got[0]->encoding, "rgb8");
  EXPECT_EQ(got[0]->data.size(), 320u * 240u * 3u);
  EXPECT_EQ(sub->rejected_count(), 0u);
  EXPECT_EQ(container.stop(), 0) << container.err();
  EXPECT_NE(container.err().find("shutting down"), std::string::npos) << container.err();
}

TEST(Dds, SmallMessagesReachTopicEcho) {
  auto c = Context::create();
  auto node = make_node(c, "talker");
  auto pub = node->create_publisher<std_msgs::msg::String>("/chatter");
  ChildProcess echo({kTopicTool, "echo", "/chatter", "--count", "3", "--timeout", "30"});
  std::optional<int> code;
  for (int i = 0; i < 3000 && !(code = echo.wait(10ms)); ++i) {
    std_msgs::msg::String m;
    m.data = "hello " + std::to_string(i);
    pub->publish(m);
  }
  EXPECT_EQ(code, 0) << echo.err();
  EXPECT_NE(echo.out().find("data: 'hello "), std::string::npos) << echo.out();
  EXPECT_GE(pub->dds_write_count(), 3u);
}

TEST(Dds, LateJoinerGetsLatchedSampleOverDds) {
  auto c = Context::create();
  auto node = make_node(c, "mapper");
  auto pub =
      node->create_publisher<lookout_msgs::msg::NavGraph>("/nav_graph", QosProfile::latched());
  lookout_msgs::msg::NavGraph g;
  g.header.frame_id = "map";
  g.nodes = {{17, 1.25, 2.5, true, -1}, {18, 3.0, 2.5, false, 0}};
  g.edges = {{17, 18}};
  pub->publish(g);
  // The subscriber process starts only now, after the publication.
  ChildProcess echo({kTopicTool, "echo", "/nav_graph", "--count", "1", "--timeout", "30"});
  EXPECT_EQ(echo.wait(40s), 0) << echo.err();
  const std::string out = echo.out();
  EXPECT_NE(out.find("id: 17"), std::string::npos) << out;
  EXPECT_NE(out.find("is_door: true"), std::string::npos) << out;
  EXPECT_NE(out.find("frame_id: 'map'"), std::string::npos) << out;
}

TEST(Dds, TopicListAndHzSeeTheContainer) {
  const TempDir dir("lookout-launch");
  ChildProcess container({kContainer, camera_launch(dir).string()});
  ChildProcess hz({kTopicTool, "hz", "/camera/image_raw", "--count", "30", "--timeout", "40"});
  EXPECT_EQ(hz.wait(45s), 0) << hz.err();
  EXPECT_NE(hz.out().find("average rate:"), std::string::npos) << hz.out();
  ChildProcess list({kTopicTool, "list", "-v", "--wait", "2"});
  EXPECT_EQ(list.wait(20s), 0) << list.err();
  EXPECT_NE(list.out().find("/camera/image_raw [sensor_msgs/msg/Image]"), std::string::npos)
      << list.out();
  EXPECT_EQ(container.stop(), 0);
}

TEST(Dds, SplitLaunchRunsEachProcessAndTheyTalk) {
  const TempDir dir("lookout-split");
  const auto launch = write_split_launch(dir.path(), 40.0);
  ChildProcess container({kContainer, launch.string(), "--duration", "6"});
  EXPECT_EQ(container.wait(30s), 0) << container.err();
  const std::string err = container.err();
  // The monitor runs in another process than the camera: its frames came over DDS.
  EXPECT_NE(err.find("Hz, 320x240 rgb8"), std::string::npos) << err;
  EXPECT_NE(err.find("running 1 component(s)"), std::string::npos) << err;
}

// The pids of `pid`'s children (Linux /proc).
std::vector<pid_t> children_of(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/task/" + std::to_string(pid) + "/children");
  std::vector<pid_t> out;
  for (pid_t c; in >> c;) out.push_back(c);
  return out;
}

// Whether `pid` still runs: a zombie (state Z, ended but not reaped, as under an init that does
// not reap) counts as ended, which kill(pid, 0) would not say.
bool alive(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(in, line)) return false;
  // "pid (comm) S ...": the state follows the last ')' (comm may hold one).
  const auto close = line.rfind(')');
  return close != std::string::npos && close + 2 < line.size() && line[close + 2] != 'Z' &&
         line[close + 2] != 'X';
}

// The children of a split launch's supervisor, once both have started (empty after 20 s).
std::vector<pid_t> wait_for_children(const ChildProcess& supervisor) {
  std::vector<pid_t> children;
  const auto until = std::chrono::steady_clock::now() + 20s;
  while ((children = children_of(supervisor.pid())).size() < 2 &&
         std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(1ms);
  }
  return children;
}

bool ends_within(pid_t pid, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (alive(pid) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(10ms);
  return !alive(pid);
}

TEST(Dds, SplitLaunchChildrenEndWhenTheSupervisorIsKilled) {
  const TempDir dir("lookout-split-kill");
  const auto launch = write_split_launch(dir.path(), 10.0);
  ChildProcess container({kContainer, launch.string()});
  const auto children = wait_for_children(container);
  ASSERT_EQ(children.size(), 2u) << container.err();
  // No chance to forward a signal: the children must notice on their own.
  container.signal(SIGKILL);
  EXPECT_EQ(container.wait(5s), 128 + SIGKILL);
  for (pid_t c : children) {
    EXPECT_TRUE(ends_within(c, 10s)) << "process " << c << " outlived its supervisor";
  }
}

// The supervisor killed while its children are still starting (before, during and after they
// install their signal handlers): the SIGTERM their parent's death sends is never lost.
TEST(Dds, SplitLaunchChildrenKilledWhileStartingEnd) {
  const TempDir dir("lookout-split-start");
  const auto launch = write_split_launch(dir.path(), 10.0);
  for (int delay_ms : {0, 1, 3, 10, 30, 100, 300}) {
    SCOPED_TRACE("killed " + std::to_string(delay_ms) + " ms after the children appeared");
    ChildProcess container({kContainer, launch.string()});
    const auto children = wait_for_children(container);
    ASSERT_EQ(children.size(), 2u) << container.err();
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    container.signal(SIGKILL);
    EXPECT_EQ(container.wait(5s), 128 + SIGKILL);
    for (pid_t c : children) {
      EXPECT_TRUE(ends_within(c, 10s)) << "process " << c << " outlived its supervisor";
      if (alive(c)) kill(c, SIGKILL);
    }
  }
}

// Each child in its own process group (a terminal's Ctrl-C reaches the supervisor alone, which
// forwards it once); a child that does not stop is killed, and the log says who ended and how.
TEST(Dds, SplitLaunchSupervisorStopsItsChildren) {
  const TempDir dir("lookout-split-stop");
  const auto launch = write_split_launch(dir.path(), 10.0);
  ChildProcess container({kContainer, launch.string()});
  const auto children = wait_for_children(container);
  ASSERT_EQ(children.size(), 2u) << container.err();
  std::this_thread::sleep_for(2s);  // both running (a child just forked may not have its group yet)
  for (pid_t c : children) EXPECT_EQ(getpgid(c), c);
  kill(children[1], SIGSTOP);  // a child that cannot stop itself
  container.signal(SIGINT);
  EXPECT_TRUE(ends_within(children[0], 10s));
  const auto code = container.wait(30s);
  ASSERT_TRUE(code.has_value()) << container.err();
  EXPECT_FALSE(alive(children[1]));
  const std::string err = container.err();
  EXPECT_NE(err.find("has not stopped 10 s after SIGTERM: sending SIGKILL"), std::string::npos)
      << err;
  EXPECT_NE(err.find("ended: signal 9 (137)"), std::string::npos) << err;
  EXPECT_NE(err.find("ended: exit code 0; waiting for the other 1"), std::string::npos) << err;
}

TEST(Dds, InvalidSamplesFromOutsideAreDroppedBeforeTheCallback) {
  auto c = Context::create();
  auto node = make_node(c, "vision");
  int valid = 0, invalid = 0;
  auto sub = node->create_subscription<sensor_msgs::msg::Image>(
      "/camera/image_raw", "default", [&](const sensor_msgs::msg::Image& m) {
        const bool ok = m.encoding == "rgb8" && m.step == 12 && m.data.size() == 36;
        (ok ? valid : invalid)++;
      });
  ChildProcess raw({LOOKOUT_RAW_PUBLISHER, "/camera/image_raw", "20"});
  Executor ex(c);
  ex.add_node(node);
  EXPECT_TRUE(ex.spin_until([&] { return valid >= 5 && sub->rejected_count() >= 15; }, 30s))
      << raw.err();
  EXPECT_EQ(invalid, 0);
  EXPECT_GE(sub->rejected_count(), 15u);
  raw.signal(SIGKILL);
}

TEST(Dds, LocalSubscriberGetsEachMessageOnceWhenARemoteReaderExists) {
  auto c = Context::create();
  auto node = make_node(c, "both");
  QosProfile q = QosProfile::defaults();
  q.history = History::kKeepAll;
  std::vector<std::string> local;
  auto sub = node->create_subscription<std_msgs::msg::String>(
      "/once", q, [&](const std_msgs::msg::String& m) { local.push_back(m.data); });
  auto pub = node->create_publisher<std_msgs::msg::String>("/once", q);
  ChildProcess echo({kTopicTool, "echo", "/once", "--count", "1000", "--timeout", "60"});
  Executor ex(c);
  ex.add_node(node);
  // Our own reader is ignored (ignore-local): only the other process counts as remote.
  ASSERT_TRUE(ex.spin_until([&] { return pub->remote_subscription_count() > 0; }, 30s));
  EXPECT_EQ(pub->remote_subscription_count(), 1u);
  EXPECT_EQ(sub->remote_publisher_count(), 0u);
  for (int i = 0; i < 20; ++i) {
    std_msgs::msg::String m;
    m.data = std::to_string(i);
    pub->publish(m);
  }
  ex.spin_until([&] { return local.size() >= 20; }, 10s);
  ex.spin_until([] { return false; }, 300ms);  // a duplicate via DDS would arrive by now
  ASSERT_EQ(local.size(), 20u);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(local[i], std::to_string(i));
  EXPECT_EQ(pub->dds_write_count(), 20u);
  echo.stop();
  const std::string out = echo.out();
  EXPECT_NE(out.find("data: '19'"), std::string::npos) << out;
}
