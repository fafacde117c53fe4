// The whole search in the simulator over loopback DDS: the container runs the simulated robot,
// planner, vision and search manager; the test reads what a user reads (results.json, the log,
// /search/status).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <set>
#include <tuple>

#include "components/runtime/executor.hpp"
#include "components/runtime/node.hpp"
#include "msg/lookout_msgs.hpp"
#include "tests/integration/child_process.hpp"

using namespace lookout::runtime;
using namespace lookout::testing;
using namespace std::chrono_literals;

namespace {

const std::string kSource = LOOKOUT_SOURCE_DIR_PATH;

// The world's own objects as an objects file in `dir` (what demo.sh does without
// --objects-file): the search reads that, never the world.
std::string objects_file_of(const std::string& world_path, const std::filesystem::path& dir) {
  const std::string out = (dir / "objects.yaml").string();
  ChildProcess tool({LOOKOUT_OBJECTS_TOOL, "--world", world_path, "--out", out});
  EXPECT_EQ(tool.wait(60s), 0) << tool.err();
  return out;
}

std::vector<std::string> search_args(const std::string& launch, const std::string& world,
                                     const std::filesystem::path& run_dir, bool true_pose = true) {
  const std::string w = kSource + "/launch_scripts/worlds/" + world;
  const std::string objects = objects_file_of(w, run_dir);
  std::vector<std::string> args{LOOKOUT_CONTAINER, kSource + "/launch_scripts/" + launch,
                                "--set",           "sim.world:=" + w,
                                "--set",           "planner.objects_file:=" + objects,
                                "--set",           "vision.objects_file:=" + objects,
                                "--set",           "search.objects_file:=" + objects,
                                "--set",           "search.run_dir:=" + run_dir.string()};
  // These searches measure the search's own localization, so the robot reports its true pose; the
  // soak test and PoseErrorIsTakenOutByTheLaser search with the simulator's localization error
  // (its default).
  if (true_pose) {
    args.insert(args.end(),
                {"--set", "sim.pose_error_xy:=0", "--set", "sim.pose_error_theta_deg:=0"});
  }
  return args;
}

nlohmann::json results(const std::filesystem::path& run_dir) {
  return nlohmann::json::parse(read_file(run_dir / "results.json"));
}

const std::vector<std::string> kAllObjects{"book", "rice", "mousepad", "cup", "robot", "trackball"};

// The names found; every result within 0.30 m of the truth (no false positive), none twice, and
// the mean error at most 0.15 m.
std::set<std::string> expect_localized(const nlohmann::json& j) {
  std::set<std::string> names;
  double sum = 0.0;
  for (const auto& f : j["found"]) {
    EXPECT_LE(f["error_m"].get<double>(), 0.30) << f.dump();
    sum += f["error_m"].get<double>();
    EXPECT_TRUE(names.insert(f["object"].get<std::string>()).second) << "reported twice";
  }
  if (!names.empty()) {
    EXPECT_LE(sum / static_cast<double>(names.size()), 0.15) << j.dump(2);
  }
  return names;
}

// The same search with the exhaustive baseline planner: every node, every pan direction (level),
// every object.
nlohmann::json exhaustive_search(const std::string& world) {
  const TempDir run("lookout-search");
  auto args = search_args("sim_search.launch.yaml", world, run);
  args.insert(args.end(), {"--set", "planner.planner:=exhaustive"});
  ChildProcess p(args);
  EXPECT_EQ(p.wait(600s), 0) << p.err();
  auto j = results(run);
  EXPECT_EQ(j["planner"], "exhaustive");
  expect_localized(j);
  return j;
}

// What each search cost, side by side (the test's output).
void print_costs(std::initializer_list<const nlohmann::json*> runs) {
  std::printf("%-10s %5s %6s %6s %6s %12s\n", "planner", "found", "views", "images", "zooms",
              "robot time");
  for (const auto* r : runs) {
    std::printf("%-10s %5zu %6d %6d %6d %10.0f s\n", (*r)["planner"].get<std::string>().c_str(),
                (*r)["found"].size(), (*r)["views_processed"].get<int>(),
                (*r)["images_taken"].get<int>(), (*r)["zooms"].get<int>(),
                (*r)["robot_time_s"].get<double>());
  }
}

void expect_every_object(const nlohmann::json& j) {
  const auto names = expect_localized(j);
  for (const auto& name : kAllObjects) {
    EXPECT_TRUE(names.count(name)) << name << " not found: " << j.dump(2);
  }
}

}  // namespace

TEST(Search, OfficeRoomFindsObjectsAndLocalizesThem) {
  const TempDir run("lookout-search");
  ChildProcess p(search_args("sim_search.launch.yaml", "office_room.yaml", run));
  ASSERT_EQ(p.wait(600s), 0) << p.err();
  const auto j = results(run);
  EXPECT_EQ(j["state"], "done");
  // Every object (docs/EVALUATION.md, "The whole search"), localized within bounds.
  EXPECT_EQ(j["found"].size(), 6u) << j.dump(2);
  expect_every_object(j);
  EXPECT_GT(j["views_processed"].get<int>(), 0);
  // Robot time counts processing: at least 2 s (processing_time_per_object) per image.
  EXPECT_GE(j["robot_time_s"].get<double>(), 2.0 * j["images_taken"].get<double>());
  EXPECT_TRUE(std::filesystem::exists(run / "map.png"));
  EXPECT_NE(p.err().find("summary:"), std::string::npos);
#ifndef LOOKOUT_SANITIZED
  // The container's peak memory, training and OctoMap included (issue 6: under 500 MB).
  std::printf("peak resident memory of the container: %.0f MB\n", p.peak_rss_kb() / 1024.0);
  EXPECT_LT(p.peak_rss_kb(), 500L * 1024) << "kB";
#endif

  // Beside it, the exhaustive baseline's search (docs/EVALUATION.md, "What planning saves"). Here,
  // where every object shows from some level view, it costs about the same; the saving is
  // asserted on occluded_room below.
  const auto e = exhaustive_search("office_room.yaml");
  print_costs({&j, &e});
  EXPECT_EQ(e["state"], "done");
}

// The robot reports its pose with AMCL's error (sigma 5 cm and 2 degrees, drawn anew at each stop):
// 2 degrees alone move an object 4.7 m away by 16 cm. The search manager matches a laser scan
// at each stop against /map and places its finds from the refined pose (without it: errors up to
// 0.32 m on this world in three runs; with it 0.01-0.05 m, once 0.107 m). The bound is the issue's
// 0.15 m: searches do not repeat exactly, and 0.10 m failed once.
TEST(Search, PoseErrorIsTakenOutByTheLaser) {
  const TempDir run("lookout-search");
  ChildProcess p(search_args("sim_search.launch.yaml", "office_room.yaml", run, false));
  ASSERT_EQ(p.wait(600s), 0) << p.err();
  const auto j = results(run);
  EXPECT_EQ(j["state"], "done");
  expect_every_object(j);
  for (const auto& f : j["found"]) EXPECT_LE(f["error_m"].get<double>(), 0.15) << f.dump();
  EXPECT_NE(p.err().find("pose refined by the laser"), std::string::npos);
}

// A camera that gives rgba8 (the channels in another order, and an alpha): the vision component,
// in the same process, converts the shared frame to BGR and finds what it finds in bgr8.
TEST(Search, CameraOfAnotherEncodingIsReadAsBgr) {
  const TempDir run("lookout-search");
  auto args = search_args("sim_search.launch.yaml", "office_room.yaml", run);
  args.insert(args.end(),
              {"--set", "sim.image_encoding:=rgba8", "--set", "search.objects:=[book, cup]"});
  ChildProcess p(args);
  ASSERT_EQ(p.wait(600s), 0) << p.err();
  const auto j = results(run);
  EXPECT_EQ(j["state"], "done");
  const auto names = expect_localized(j);
  EXPECT_EQ(names, (std::set<std::string>{"book", "cup"})) << j.dump(2);
}

// The planner with the files a robot keeps instead of its stack's topics: an OctoMap file (as
// octomap_server saves one) beside the objects file; it plans the same search.
TEST(Search, PlannerFromAnOctoMapFile) {
  const TempDir dir("lookout-octomap");
  const std::string world = kSource + "/launch_scripts/worlds/office_room.yaml";
  ChildProcess build(
      {LOOKOUT_OCTOMAP_TOOL, "--world", world, "--out", (dir / "office.bt").string()});
  ASSERT_EQ(build.wait(300s), 0) << build.err();
  const TempDir run("lookout-search");
  auto args = search_args("sim_search.launch.yaml", "office_room.yaml", run);
  args.insert(args.end(), {"--set", "planner.octomap:=" + (dir / "office.bt").string(), "--set",
                           "sim.octomap_resolution:=0"});
  ChildProcess p(args);
  ASSERT_EQ(p.wait(600s), 0) << p.err();
  EXPECT_NE(p.err().find("OctoMap from " + (dir / "office.bt").string()), std::string::npos)
      << p.err();
  const auto j = results(run);
  EXPECT_EQ(j["state"], "done");
  EXPECT_EQ(j["planner"], "octomap");
  EXPECT_EQ(j["found"].size(), 6u) << j.dump(2);
  expect_every_object(j);
}

// A request for some rooms searches only there; a room that is not in the graph is refused.
TEST(Search, RoomsRequestedAreTheOnlyOnesSearched) {
  const TempDir run("lookout-search");
  auto args = search_args("sim_search.launch.yaml", "three_rooms.yaml", run);
  args.insert(args.end(), {"--set", "search.rooms:=[1]"});
  ChildProcess p(args);
  ASSERT_EQ(p.wait(600s), 0) << p.err();
  const std::string log = p.err();
  const std::string marker = "[search] room ";
  int drives = 0;
  for (auto at = log.find(marker); at != std::string::npos; at = log.find(marker, at + 1)) {
    EXPECT_EQ(log.substr(at + marker.size(), 3), "1, ") << log.substr(at, 60);
    ++drives;
  }
  EXPECT_GT(drives, 0) << log;
  const auto j = results(run);
  EXPECT_EQ(j["state"], "done");
  EXPECT_EQ(j["rooms_requested"], nlohmann::json::array({1}));
  expect_localized(j);
  EXPECT_NE(log.find("rooms requested: 1"), std::string::npos);

  const TempDir bad("lookout-search");
  args = search_args("sim_search.launch.yaml", "three_rooms.yaml", bad);
  args.insert(args.end(), {"--set", "search.rooms:=[7]"});
  ChildProcess q(args);
  ASSERT_EQ(q.wait(600s), 0) << q.err();
  const auto f = results(bad);
  EXPECT_EQ(f["state"], "failed");
  EXPECT_NE(f["end_reason"].get<std::string>().find("room 7 is not in the graph (rooms 0 to 2)"),
            std::string::npos)
      << f.dump(2);
  EXPECT_EQ(f["views_processed"], 0);
}

TEST(Search, ThreeRoomsAreVisitedNextClosestFirst) {
  const TempDir run("lookout-search");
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
  // From node 1, room 0 (south-west) first; its plan ends at node 2, beside the door to room 1
  // (east), which is closer than room 2 (north) through the other door. (A room whose views were
  // all dropped, its objects found from elsewhere, is not entered.)
  EXPECT_EQ(rooms.front(), 0) << log;
  EXPECT_TRUE(std::is_sorted(rooms.begin(), rooms.end())) << log;
  const auto j = results(run);
  EXPECT_EQ(j["state"], "done");
  // Every object, localized within bounds (docs/EVALUATION.md, "The whole search").
  EXPECT_EQ(j["found"].size(), 6u) << j.dump(2);
  expect_every_object(j);
}

// Issue 7 end to end: the OctoMap planner (the launch default) finds every object of the room
// whose shelf and cabinet hide them from some nodes; the paper's grid planner (occupied cells,
// one view per pair, detection to one vote cell), which plans views through the furniture, misses
// some (docs/EVALUATION.md, "3D-aware planning").
TEST(Search, OccludedRoomOctoMapPlannerFindsWhatThePaperGridPlannerMisses) {
  const TempDir octo("lookout-search");
  ChildProcess a(search_args("sim_search.launch.yaml", "occluded_room.yaml", octo));
  ASSERT_EQ(a.wait(600s), 0) << a.err();
  const auto j = results(octo);
  EXPECT_EQ(j["found"].size(), 6u) << j.dump(2);
  expect_every_object(j);

  const TempDir grid("lookout-search");
  auto args = search_args("sim_search.launch.yaml", "occluded_room.yaml", grid);
  for (const char* set : {"planner.planner:=grid", "planner.views_per_pair:=1",
                          "planner.detection_vote_cells:=1", "planner.cover_free_cells:=false"}) {
    args.insert(args.end(), {"--set", set});
  }
  ChildProcess b(args);
  ASSERT_EQ(b.wait(600s), 0) << b.err();
  const auto g = results(grid);
  EXPECT_EQ(g["state"], "done");
  EXPECT_LT(expect_localized(g).size(), 6u) << g.dump(2);

  // What planning saves: the exhaustive baseline takes more images and robot time, and its level
  // views miss what stands low near the nodes.
  const auto e = exhaustive_search("occluded_room.yaml");
  print_costs({&j, &g, &e});
  EXPECT_LT(j["images_taken"].get<int>(), e["images_taken"].get<int>());
  EXPECT_LT(j["robot_time_s"].get<double>(), e["robot_time_s"].get<double>());
}

TEST(Search, SplitLaunchFindsWhatTheSingleContainerFinds) {
  const TempDir single("lookout-search");
  const TempDir split("lookout-search");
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

// The search in three processes, vision's respawned (ROS 2 launch's respawn): SIGKILL it after the
// first find, and the search manager waits for the new one, asks it the view again and the
// search ends with every object found.
TEST(Search, KilledVisionProcessIsRespawnedAndTheSearchGoesOn) {
  std::string launch = read_file(kSource + "/launch_scripts/sim_search.launch.yaml");
  auto insert_after = [&](const std::string& line, const std::string& text) {
    const auto at = launch.find(line);
    ASSERT_NE(at, std::string::npos) << line;
    launch.insert(at + line.size(), text);
  };
  insert_after("class: lookout::sim::Simulator", ", process: robot");
  insert_after("class: lookout::search::Planner", ", process: search");
  insert_after("class: lookout::search::Vision",
               ", process: vision, respawn: true, respawn_delay: 0.5");
  insert_after("class: lookout::search::SearchManager", ", process: search");
  const TempDir dir("lookout-respawn");
  // The launch file now lives elsewhere: its $(dirname) paths point at the shipped folder.
  const std::string token = "$(dirname)";
  for (auto at = launch.find(token); at != std::string::npos; at = launch.find(token, at)) {
    launch.replace(at, token.size(), kSource + "/launch_scripts");
  }
  write_file(dir / "respawn.launch.yaml", launch);
  const TempDir run("lookout-search");
  auto args = search_args("sim_search.launch.yaml", "office_room.yaml", run);
  args[1] = (dir / "respawn.launch.yaml").string();
  // A database, so the respawned vision loads its objects instead of training them again.
  args.insert(args.end(), {"--set", "vision.database:=" + (dir / "db").string()});
  ChildProcess p(args);
  // The first find, then the vision process killed outright.
  pid_t vision = -1;
  const auto until = std::chrono::steady_clock::now() + 300s;
  while (vision < 0 && std::chrono::steady_clock::now() < until && !p.wait(100ms)) {
    if (!std::filesystem::exists(run / "results.json")) continue;
    try {
      if (results(run)["found"].empty()) continue;
    } catch (const nlohmann::json::exception&) {
      continue;
    }
    for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
      const std::string cmdline = read_file(entry.path() / "cmdline");
      if (cmdline.find(std::string("--process") + '\0' + "vision") != std::string::npos &&
          cmdline.find((dir / "respawn.launch.yaml").string()) != std::string::npos) {
        vision = std::stoi(entry.path().filename().string());
      }
    }
  }
  ASSERT_GT(vision, 0) << p.err();
  kill(vision, SIGKILL);
  ASSERT_EQ(p.wait(600s), 0) << p.err();
  const std::string log = p.err();
  EXPECT_NE(log.find("process 'vision' (pid " + std::to_string(vision) +
                     ") ended: signal 9 (137); respawning it in 0.5 s"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("asking it view"), std::string::npos) << log;
  const auto j = results(run);
  EXPECT_EQ(j["state"], "done");
  expect_every_object(j);
}

// The whole container killed (SIGKILL) after the first find, then started with --resume: found
// objects stay found, no view is searched twice, and the search ends with every object found.
TEST(Search, KilledContainerResumesWithoutSearchingAViewTwice) {
  const TempDir run("lookout-search");
  const TempDir db("lookout-resume-db");
  auto args = search_args("sim_search.launch.yaml", "office_room.yaml", run);
  args.insert(args.end(), {"--set", "vision.database:=" + (db / "db").string()});
  nlohmann::json before;
  {
    ChildProcess p(args);
    const auto until = std::chrono::steady_clock::now() + 300s;
    while (std::chrono::steady_clock::now() < until && !p.wait(50ms)) {
      try {
        before = results(run);
        if (!before["found"].empty()) break;
      } catch (const nlohmann::json::exception&) {
      }
    }
    ASSERT_FALSE(before.is_null() || before["found"].empty()) << p.err();
    p.signal(SIGKILL);
    p.wait(10s);
  }
  before = results(run);  // what the killed search left, whole
  EXPECT_EQ(before["state"], "running");
  auto resumed = args;
  resumed.insert(resumed.end(), {"--resume", run.path().string()});
  ChildProcess q(resumed);
  ASSERT_EQ(q.wait(600s), 0) << q.err();
  EXPECT_NE(q.err().find("resuming search 1 from " + run.path().string()), std::string::npos)
      << q.err();
  const auto j = results(run);
  EXPECT_EQ(j["state"], "done");
  expect_every_object(j);
  for (const auto& f : before["found"]) {  // found before the kill, and kept as found then
    bool kept = false;
    for (const auto& g : j["found"]) kept |= g == f;
    EXPECT_TRUE(kept) << f.dump();
  }
  std::set<std::tuple<int, double, double>> seen;
  for (const auto& v : j["searched_views"]) {
    const std::tuple<int, double, double> pose{v["node"].get<int>(), v["pan"].get<double>(),
                                               v["tilt"].get<double>()};
    EXPECT_TRUE(seen.insert(pose).second) << "searched twice: " << v.dump();
  }
  EXPECT_GT(j["searched_views"].size(), before["searched_views"].size());
  EXPECT_GE(j["robot_time_s"].get<double>(), before["robot_time_s"].get<double>());
}

TEST(Search, UnknownObjectIsRejectedWithAClearStatus) {
  const TempDir run("lookout-search");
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
  auto rejected = [&](uint32_t id) {
    return [&statuses, id] {
      for (const auto& s : statuses) {
        if (s.request_id == id && s.state == lookout_msgs::msg::SearchStatus::FAILED) return true;
      }
      return false;
    };
  };
  for (int i = 0; i < 30 && !rejected(7)(); ++i) {
    pub->publish(r);
    ex.spin_until(rejected(7), 1s);
  }
  ASSERT_TRUE(rejected(7)()) << p.err();
  // A room the map does not have: the planner refuses it, and the search ends failed.
  r.request_id = 8;
  r.objects = {"book"};
  r.rooms = {9};
  pub->publish(r);
  ASSERT_TRUE(ex.spin_until(rejected(8), 60s)) << p.err();
  for (const auto& s : statuses) {
    if (s.request_id == 7) {
      EXPECT_NE(s.message.find("unknown object 'unicorn'"), std::string::npos);
    }
    if (s.request_id == 8 && s.state == lookout_msgs::msg::SearchStatus::FAILED) {
      EXPECT_NE(s.message.find("room 9 is not in the graph (room 0 only)"), std::string::npos)
          << s.message;
    }
  }
  EXPECT_EQ(p.stop(), 0);
}

// `lookout search` asks a waiting container for a search over DDS and follows it to the end; a
// request the search manager refuses ends it with status 1.
TEST(Search, SearchToolAsksForASearchAndFollowsIt) {
  const TempDir run("lookout-search");
  auto args = search_args("sim_search.launch.yaml", "office_room.yaml", run);
  args.insert(args.end(), {"--set", "search.auto_start:=false", "--set",
                           "search.shutdown_when_done:=false", "--duration", "300"});
  ChildProcess container(args);
  ChildProcess refused({LOOKOUT_SEARCH_TOOL, "--objects", "book,unicorn", "--timeout", "120"});
  ASSERT_EQ(refused.wait(200s), 1) << refused.out() << refused.err() << container.err();
  EXPECT_NE(refused.out().find("rejected: unknown object 'unicorn'"), std::string::npos)
      << refused.out();
  ChildProcess tool({LOOKOUT_SEARCH_TOOL, "--objects", "book,cup", "--rooms", "0", "--planner",
                     "grid", "--timeout", "240"});
  ASSERT_EQ(tool.wait(300s), 0) << tool.out() << tool.err() << container.err();
  const std::string out = tool.out();
  EXPECT_NE(out.find("[done]"), std::string::npos) << out;
  EXPECT_NE(out.find("found book at"), std::string::npos) << out;
  const auto j = results(run);
  EXPECT_EQ(j["planner"], "grid");
  EXPECT_EQ(j["objects_requested"], nlohmann::json::array({"book", "cup"}));
  EXPECT_EQ(j["rooms_requested"], nlohmann::json::array({0}));
  expect_localized(j);
  EXPECT_EQ(container.stop(), 0);
}

TEST(Search, SigintMidSearchKeepsWhatWasFound) {
  const TempDir run("lookout-search");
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
  const TempDir run("lookout-search");
  auto args = search_args("sim_search.launch.yaml", "office_room.yaml", run);
  // The camera's first frame (the planner learns the camera from it), then none: not on motion,
  // not on a timer.
  args.insert(args.end(), {"--set", "sim.camera_frames:=1", "--set", "vision.view_timeout:=0.1",
                           "--set", "search.objects:=[book]"});
  ChildProcess p(args);
  ASSERT_EQ(p.wait(600s), 0) << p.err();
  const auto j = results(run);
  EXPECT_EQ(j["state"], "done");
  EXPECT_TRUE(j["found"].empty());
  EXPECT_FALSE(j["skipped_views"].empty());
  EXPECT_EQ(j["skipped_views"].size(), j["views_processed"].get<std::size_t>());
  EXPECT_NE(p.err().find("asking again"), std::string::npos);  // retried once, then skipped
  // The summary says what was not covered.
  EXPECT_NE(p.err().find("not covered: " + std::to_string(j["skipped_views"].size()) +
                         " view(s) skipped"),
            std::string::npos)
      << p.err();
}

TEST(Search, UnreachableNodeIsSkippedAndThePlanRepaired) {
  // Node 4 cannot be reached (a closed door: the first node the robot drives to from node 1, so
  // it is tried before every object is found); the graph the planner gets still has it.
  const TempDir run("lookout-search");
  auto args = search_args("sim_search.launch.yaml", "office_room.yaml", run);
  args.insert(args.end(), {"--set", "sim.blocked_nodes:=[4]"});
  ChildProcess p(args);
  ASSERT_EQ(p.wait(600s), 0) << p.err();
  const auto j = results(run);
  EXPECT_EQ(j["state"], "done");
  EXPECT_EQ(j["unreachable_nodes"], nlohmann::json::array({4})) << j.dump(2);
  EXPECT_NE(p.err().find("repairing the plan"), std::string::npos);
  EXPECT_GE(j["found"].size(), 1u);
  // What the repaired plan could not cover is reported, in results.json and the summary.
  EXPECT_FALSE(j["pairs_at_unreachable_nodes"].empty()) << j.dump(2);
  EXPECT_FALSE(j["uncovered_pairs_by_object"].empty()) << j.dump(2);
  EXPECT_NE(p.err().find("not covered: node(s) 4 not reached"), std::string::npos) << p.err();
}
