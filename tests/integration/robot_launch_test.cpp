// launch_scripts/robot.launch.yaml against emulators, over loopback DDS between processes: the
// real drivers' components (camera driver, VISCA head, Nav2 bridge) and the planner, vision and
// search manager in one lookout_container, with --set overrides only: the camera on one of
// opencv-doc's videos, the head on the VISCA emulator over UDP (its own process), Nav2 faked in
// this process (tests/integration/fake_nav2.hpp), the map a map_server map of office_room
// (`lookout world map`) with the graph built from it, one object. `lookout search` asks for the
// search; it must end with every planned view searched and nothing reported (no photo of the
// object is in a video of people walking), the base driven through Nav2 goals, the head
// commanded and settled through the emulator, and vision answering on frames taken settled.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include "components/runtime/executor.hpp"
#include "components/runtime/node.hpp"
#include "msg/lookout_msgs.hpp"
#include "tests/integration/child_process.hpp"
#include "tests/integration/fake_nav2.hpp"

using namespace lookout::testing;
using namespace lookout::runtime;
using namespace std::chrono_literals;

namespace {

const std::string kSource = LOOKOUT_SOURCE_DIR_PATH;
const std::string kVideo = "/usr/share/doc/opencv-doc/examples/data/vtest.avi";

// What the drivers and vision say on DDS, as the test sees it from outside the container.
struct Watcher {
  explicit Watcher(const std::shared_ptr<Context>& c) {
    NodeOptions o;
    o.context = c;
    o.name = "watcher";
    node = std::make_shared<Node>(o);
    commands = node->create_subscription<lookout_msgs::msg::PtzCommand>(
        "/ptz/command", "default", [this](const lookout_msgs::msg::PtzCommand& m) {
          std::lock_guard l(mutex);
          command_ids.insert(m.command_id);
        });
    states = node->create_subscription<lookout_msgs::msg::PtzState>(
        "/ptz/state", "default", [this](const lookout_msgs::msg::PtzState& m) {
          std::lock_guard l(mutex);
          if (m.settled && m.command_id > 0) settled_commands.insert(m.command_id);
        });
    frames = node->create_subscription<lookout_msgs::msg::CameraFrameInfo>(
        "/camera/frame_info", "default", [this](const lookout_msgs::msg::CameraFrameInfo& m) {
          std::lock_guard l(mutex);
          ++frame_infos;
          if (m.ptz.settled && m.ptz.command_id > 0) ++settled_frames;
        });
    results = node->create_subscription<lookout_msgs::msg::LookResult>(
        "/vision/result", "default", [this](const lookout_msgs::msg::LookResult& m) {
          std::lock_guard l(mutex);
          if (m.status == lookout_msgs::msg::LookResult::COMPLETED) ++completed_views;
          images += m.images;
          found += m.found.size();
        });
  }
  std::shared_ptr<Node> node;
  std::shared_ptr<Subscription<lookout_msgs::msg::PtzCommand>> commands;
  std::shared_ptr<Subscription<lookout_msgs::msg::PtzState>> states;
  std::shared_ptr<Subscription<lookout_msgs::msg::CameraFrameInfo>> frames;
  std::shared_ptr<Subscription<lookout_msgs::msg::LookResult>> results;
  std::mutex mutex;
  std::set<uint32_t> command_ids, settled_commands;
  int frame_infos = 0, settled_frames = 0, completed_views = 0;
  uint64_t images = 0, found = 0;
};

// The emulator prints its UDP port on its first line.
int port_of(ChildProcess& emulator) {
  for (int i = 0; i < 3000; ++i) {
    const std::string out = emulator.out();
    if (out.find('\n') != std::string::npos) return std::stoi(out);
    if (emulator.wait(10ms)) return -1;
  }
  return -1;
}

}  // namespace

TEST(RobotLaunch, SearchRunsOnTheRealDriversAgainstEmulators) {
  if (!std::filesystem::exists(kVideo)) GTEST_SKIP() << kVideo << " is absent (opencv-doc)";
  const TempDir dir("lookout-robot");

  // A map_server map as slam_toolbox saves one: office_room's laser map.
  const std::string map = (dir / "map.yaml").string();
  ChildProcess mapper({LOOKOUT_WORLD_TOOL, "map", "--world",
                       kSource + "/launch_scripts/worlds/office_room.yaml", "--out", map});
  ASSERT_EQ(mapper.wait(120s), 0) << mapper.err();
  // One large object (office_room's robot), so vision trains one and few views see it all.
  const std::string objects = (dir / "objects.yaml").string();
  write_file(objects,
             "photo_dir: /usr/share/doc/opencv-doc/examples/data\nobjects:\n"
             "  - {name: robot, width: 0.55, height: 0.63, depth: 0.50, photos: [ml.png]}\n");

  ChildProcess emulator({VISCA_EMULATOR, "--udp", "0"});
  const int port = port_of(emulator);
  ASSERT_GT(port, 0) << emulator.err();

  auto context = Context::create();
  Executor executor(context, 2);
  // office_room's start: node 1 at (1.0, 1.8), facing +x.
  ArrivingNav2 nav2(context, 1.0, 1.8, 0.0);
  Watcher watch(context);
  executor.add_node(nav2.node());
  executor.add_node(watch.node);
  std::atomic<bool> stop{false};
  std::thread spinner([&] { executor.spin_until([&] { return stop.load(); }, 3600s); });
  struct Join {
    std::atomic<bool>& stop;
    std::thread& t;
    ~Join() {
      stop = true;
      t.join();
    }
  } join{stop, spinner};

  const TempDir run("lookout-robot-run");
  auto set = [](const std::string& kv) { return std::vector<std::string>{"--set", kv}; };
  std::vector<std::string> args = {LOOKOUT_CONTAINER,
                                   kSource + "/launch_scripts/robot.launch.yaml"};
  for (const std::string& kv : {
           "camera.source:=" + kVideo,
           std::string("camera.loop:=true"),
           std::string("camera.width:=320"),
           std::string("camera.height:=240"),
           std::string("camera.rate:=5.0"),
           std::string("head.transport:=udp"),
           std::string("head.address:=127.0.0.1"),
           "head.port:=" + std::to_string(port),
           // A loaded machine answers late; the emulator does not lose replies.
           std::string("head.reply_timeout:=2.0"),
           "planner.map_file:=" + map,
           "planner.objects_file:=" + objects,
           // Few views: nodes 2 m apart, one view per (object, cell) pair, four pan directions.
           std::string("planner.graph_spacing:=2.0"),
           std::string("planner.views_per_pair:=1"),
           std::string("planner.pan_directions:=4"),
           "vision.objects_file:=" + objects,
           // A settled frame may be late on a loaded machine (sanitizers): a view that timed out
           // would be no view searched.
           std::string("vision.view_timeout:=30.0"),
           "search.objects_file:=" + objects,
           "search.run_dir:=" + run.path().string(),
           std::string("search.shutdown_when_done:=true"),
       }) {
    for (auto& a : set(kv)) args.push_back(a);
  }
  ChildProcess container(args);
  // Vision trains its object before the container runs anything: lookout search gives up after
  // 30 s without an answer, so it starts once the search manager is there.
  auto probe = watch.node->create_publisher<lookout_msgs::msg::SearchRequest>("/search/request");
  for (int i = 0; i < 6000 && probe->remote_subscription_count() == 0; ++i) {
    ASSERT_FALSE(container.wait(100ms)) << container.err();
  }
  ASSERT_GT(probe->remote_subscription_count(), 0u) << container.err();

  // As a user would: lookout search follows the search to its end (exit 0 found or not).
  ChildProcess search({LOOKOUT_SEARCH_TOOL, "--objects", "robot", "--timeout", "600"});
  const auto searched = search.wait(700s);
  ASSERT_TRUE(searched) << "lookout search did not end\n" << search.out() << container.err();
  EXPECT_EQ(*searched, 0) << search.out() << search.err() << container.err();
  ASSERT_EQ(container.wait(120s), 0) << container.err();

  const auto j = nlohmann::json::parse(read_file(run / "results.json"));
  EXPECT_EQ(j["state"], "done") << j.dump(2);
  EXPECT_TRUE(j["found"].empty()) << j.dump(2);
  EXPECT_GT(j["views_processed"].get<int>(), 0) << j.dump(2);
  EXPECT_TRUE(j["unreachable_nodes"].empty()) << j.dump(2);
  EXPECT_TRUE(j["skipped_views"].empty()) << j.dump(2);
  EXPECT_GT(j["images_taken"].get<int>(), 0) << j.dump(2);

  stop = true;
  std::lock_guard l(watch.mutex);
  // The base was driven through Nav2 (the search starts at node 1's nearest built node and the
  // plan's views are at other nodes too, or it turns there: a pose goal is a goal as well).
  EXPECT_FALSE(nav2.goals().empty());
  for (const auto& g : nav2.goals()) EXPECT_EQ(g.header.frame_id, "map");
  // The head was commanded by vision and settled through the emulator for each command seen.
  EXPECT_FALSE(watch.command_ids.empty());
  EXPECT_FALSE(watch.settled_commands.empty());
  for (uint32_t id : watch.settled_commands) EXPECT_TRUE(watch.command_ids.count(id)) << id;
  // Frames from the video reached the search with settled frame info, and every view vision
  // answered was completed on them, finding nothing.
  EXPECT_GT(watch.settled_frames, 0) << watch.frame_infos << " frame infos";
  EXPECT_EQ(watch.completed_views, j["views_processed"].get<int>());
  EXPECT_GT(watch.images, 0u);
  EXPECT_EQ(watch.found, 0u);
  std::printf("robot launch: %d views, %llu images, %zu Nav2 goals, %zu head commands\n",
              watch.completed_views, static_cast<unsigned long long>(watch.images),
              nav2.goals().size(), watch.command_ids.size());
}
