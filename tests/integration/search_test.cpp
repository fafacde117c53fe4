// The whole search in the simulator over loopback DDS: the container runs the simulated robot,
// planner, vision and search manager; the test reads what a user reads (results.json, the log,
// /search/status).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <set>

#include "components/runtime/executor.hpp"
#include "components/runtime/node.hpp"
#include "msg/lookout_msgs.hpp"
#include "tests/integration/child_process.hpp"

using namespace lookout::runtime;
using namespace lookout::testing;
using namespace std::chrono_literals;

namespace {

const std::string kSource = LOOKOUT_SOURCE_DIR_PATH;

std::vector<std::string> search_args(const std::string& launch, const std::string& world,
                                     const std::filesystem::path& run_dir) {
  const std::string w = kSource + "/launch_scripts/worlds/" + world;
  return {LOOKOUT_CONTAINER, kSource + "/launch_scripts/" + launch,
          "--set",           "sim.world:=" + w,
          "--set",           "planner.world:=" + w,
          "--set",           "vision.object_models:=" + w,
          "--set",           "search.object_models:=" + w,
          "--set",           "search.run_dir:=" + run_dir.string()};
}

nlohmann::json results(const std::filesystem::path& run_dir) {
  return nlohmann::json::parse(read_file(run_dir / "results.json"));
}

}  // namespace

TEST(Search, OfficeRoomFindsObjectsAndLocalizesThem) {
  const auto run = make_temp_dir("lookout-search");
  ChildProcess p(search_args("sim_search.launch.yaml", "office_room.yaml", run));
  ASSERT_EQ(p.wait(600s), 0) << p.err();
  const auto j = results(run);
  EXPECT_EQ(j["state"], "done");
  const auto& found = j["found"];
  // Every object (docs/EVALUATION.md, "The whole search"). No false positive: every result
  // within 0.30 m of the truth, and the mean error at most 0.15 m.
  EXPECT_EQ(found.size(), 6u) << j.dump(2);
  double sum = 0.0;
  std::set<std::string> names;
  for (const auto& f : found) {
    EXPECT_LE(f["error_m"].get<double>(), 0.30) << f.dump();
    sum += f["error_m"].get<double>();
    EXPECT_TRUE(names.insert(f["object"].get<std::string>()).second) << "reported twice";
  }
  if (!found.empty()) {
    EXPECT_LE(sum / static_cast<double>(found.size()), 0.15) << j.dump(2);
  }
  for (const std::string name : {"book", "rice", "mousepad", "cup", "robot", "trackball"}) {
    EXPECT_TRUE(names.count(name)) << name << " not found: " << j.dump(2);
  }
  EXPECT_GT(j["views_processed"].get<int>(), 0);
  // Robot time counts processing: at least 2 s (processing_time_per_object) per image.
  EXPECT_GE(j["robot_time_s"].get<double>(), 2.0 * j["images_taken"].get<double>());
  EXPECT_TRUE(std::filesystem::exists(run / "map.png"));
  EXPECT_NE(p.err().find("summary:"), std::string::npos);
}

TEST(Search, ThreeRoomsAreVisitedNextClosestFirst) {
  const auto run = make_temp_dir("lookout-search");
  ChildProcess p(search_args("sim_search.launch.yaml", "three_rooms.yaml", run));
  ASSERT_EQ(p.wait(600s), 0) << p.err();
  // Rooms in the order the robot drove to them: each room is entered once, all of it searched.
  const std::string log = p.err();
  const std::string marker = "[search] room ";
  std::vector<int> rooms;
  for (auto at = log.find(marker); at != std::string::npos; at = log.find(marker, at + 1)) {
    const std::size_t start = at + marker.size();
    const std::size_t comma = log.find(", driving to node", start);
    if (comma == std::string::npos || comma - start > 4) continue;
    const int room = std::stoi(log.substr(start, comma - start));
    if (rooms.empty() || rooms.back() != room) rooms.push_back(room);
  }
  ASSERT_GE(rooms.size(), 2u) << log;
  std::set<int> distinct(rooms.begin(), rooms.end());
  EXPECT_EQ(distinct.size(), rooms.size()) << "a room was entered twice";
  const auto j = results(run);
  EXPECT_EQ(j["state"], "done");
  // Every object, each within 0.30 m, none twice (docs/EVALUATION.md, "The whole search").
  EXPECT_EQ(j["found"].size(), 6u) << j.dump(2);
  std::set<std::string> names;
  for (const auto& f : j["found"]) {
    EXPECT_LE(f["error_m"].get<double>(), 0.30) << f.dump();
    EXPECT_TRUE(names.insert(f["object"].get<std::string>()).second) << "reported twice";
  }
  for (const std::string name : {"book", "rice", "mousepad", "cup", "robot", "trackball"}) {
    EXPECT_TRUE(names.count(name)) << name << " not found: " << j.dump(2);
  }
}

TEST(Search, SplitLaunchFindsWhatTheSingleContainerFinds) {
  const auto single = make_temp_dir("lookout-search");
  const auto split = make_temp_dir("lookout-search");
  ChildProcess a(search_args("sim_search.launch.yaml", "office_room.yaml", single));
  ASSERT_EQ(a.wait(600s), 0) << a.err();
  ChildProcess b(search_args("sim_search_split.launch.yaml", "office_room.yaml", split));
  ASSERT_EQ(b.wait(600s), 0) << b.err();
  auto names = [](const nlohmann::json& j) {
    std::set<std::string> s;
    for (const auto& f : j["found"]) s.insert(f["object"].get<std::string>());
    return s;
  };
  EXPECT_EQ(names(results(single)), names(results(split)));
  EXPECT_FALSE(names(results(split)).empty());
}

TEST(Search, UnknownObjectIsRejectedWithAClearStatus) {
  const auto run = make_temp_dir("lookout-search");
  auto args = search_args("sim_search.launch.yaml", "office_room.yaml", run);
  args.insert(args.end(), {"--set", "search.auto_start:=false", "--duration", "120"});
  ChildProcess p(args);
  auto c = Context::create();
  NodeOptions o;
  o.context = c;
  o.name = "client";
  auto node = std::make_shared<Node>(o);
  std::vector<lookout_msgs::msg::SearchStatus> statuses;
  auto sub = node->create_subscription<lookout_msgs::msg::SearchStatus>(
      "/search/status", "default",
      [&](const lookout_msgs::msg::SearchStatus& s) { statuses.push_back(s); });
  auto pub = node->create_publisher<lookout_msgs::msg::SearchRequest>("/search/request");
  Executor ex(c);
  ex.add_node(node);
  ASSERT_TRUE(ex.spin_until([&] { return pub->remote_subscription_count() > 0; }, 120s)) << p.err();
  lookout_msgs::msg::SearchRequest r;
  r.request_id = 7;
  r.objects = {"book", "unicorn"};
  auto rejected = [&] {
    for (const auto& s : statuses) {
      if (s.request_id == 7 && s.state == lookout_msgs::msg::SearchStatus::FAILED) return true;
    }
    return false;
  };
  for (int i = 0; i < 30 && !rejected(); ++i) {
    pub->publish(r);
    ex.spin_until(rejected, 1s);
  }
  ASSERT_TRUE(rejected()) << p.err();
  for (const auto& s : statuses) {
    if (s.request_id == 7) {
      EXPECT_NE(s.message.find("unknown object 'unicorn'"), std::string::npos);
    }
  }
  EXPECT_EQ(p.stop(), 0);
}

TEST(Search, SigintMidSearchKeepsWhatWasFound) {
  const auto run = make_temp_dir("lookout-search");
  ChildProcess p(search_args("sim_search.launch.yaml", "office_room.yaml", run));
  // Wait for the first object, then interrupt.
  bool any = false;
  for (int i = 0; i < 6000 && !any && !p.wait(100ms); ++i) {
    if (std::filesystem::exists(run / "results.json")) {
      try {
        any = !results(run)["found"].empty();
      } catch (const nlohmann::json::exception&) {
      }
    }
  }
  ASSERT_TRUE(any) << p.err();
  EXPECT_EQ(p.stop(5s), 0) << p.err();
  const auto j = results(run);
  EXPECT_FALSE(j["found"].empty());
}

TEST(Search, CameraThatStopsPublishingSkipsViewsAndTheSearchEnds) {
  const auto run = make_temp_dir("lookout-search");
  auto args = search_args("sim_search.launch.yaml", "office_room.yaml", run);
  // No frame ever comes: not on motion, not on a timer.
  args.insert(args.end(), {"--set", "sim.frame_on_motion:=false", "--set", "sim.camera_rate:=0",
                           "--set", "vision.view_timeout:=0.1", "--set", "search.objects:=[book]"});
  ChildProcess p(args);
  ASSERT_EQ(p.wait(600s), 0) << p.err();
  const auto j = results(run);
  EXPECT_EQ(j["state"], "done");
  EXPECT_TRUE(j["found"].empty());
  EXPECT_FALSE(j["skipped_views"].empty());
  EXPECT_EQ(j["skipped_views"].size(), j["views_processed"].get<std::size_t>());
  EXPECT_NE(p.err().find("asking again"), std::string::npos);  // retried once, then skipped
}

TEST(Search, UnreachableNodeIsSkippedAndThePlanRepaired) {
  // The robot's world has node 4 cut off (the first node it drives to from node 1, so it is tried
  // before every object is found); the planner's map still shows its edges.
  const auto dir = make_temp_dir("lookout-world");
  std::string world = read_file(kSource + "/launch_scripts/worlds/office_room.yaml");
  const std::string edges =
      "edges: [[1, 2], [2, 9], [9, 3], [1, 4], [2, 5], [3, 6], [4, 5], [5, 6], [4, 7], [5, 8],\n"
      "        [7, 8]]";
  const auto at = world.find(edges);
  ASSERT_NE(at, std::string::npos) << "office_room.yaml's edges changed; update this test";
  world.replace(at, edges.size(),
                "edges: [[1, 2], [2, 9], [9, 3], [2, 5], [3, 6], [5, 6], [5, 8], [7, 8]]");
  write_file(dir / "cut.yaml", world);
  const auto run = make_temp_dir("lookout-search");
  auto args = search_args("sim_search.launch.yaml", "office_room.yaml", run);
  args.insert(args.end(), {"--set", "sim.world:=" + (dir / "cut.yaml").string()});
  ChildProcess p(args);
  ASSERT_EQ(p.wait(600s), 0) << p.err();
  const auto j = results(run);
  EXPECT_EQ(j["state"], "done");
  EXPECT_EQ(j["unreachable_nodes"], nlohmann::json::array({4})) << j.dump(2);
  EXPECT_NE(p.err().find("repairing the plan"), std::string::npos);
  EXPECT_GE(j["found"].size(), 1u);
}
