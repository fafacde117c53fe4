// Recording a whole search costs the search nothing (issue 26): a short search on a small
// generated world gives the same found objects, views, images, zooms and robot time without a
// recorder, with the Recorder component in its container and with `lookout record --all` beside
// it. Robot time is modeled time: who listens must not change it. Before, it did: the simulator
// drew each frame's noise from the count of frames its wall-clock timer had let in (a recorder
// slowing the process changed every frame vision processed, so the course of the search), and a
// recorder's reader on vision/look made the manager ask the view again, which vision looked at
// a second time. Then the recording of the search by `lookout record`, played by `lookout play`,
// drives the dashboard, which shows its found objects where the search's results put them.
#include <gtest/gtest.h>
#include <signal.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <thread>

#include "tests/dashboard/http_get.hpp"
#include "tests/integration/child_process.hpp"
#include "tests/integration/dashboard_port.hpp"

using namespace lookout::testing;
using namespace std::chrono_literals;

namespace {

const std::string kSource = LOOKOUT_SOURCE_DIR_PATH;

struct Outcome {
  nlohmann::json results;
  std::map<std::string, std::vector<double>> found;  // object: position
};

// The shipped launch file with its parameter files by absolute path, and `extra` components.
std::string launch_file(const TempDir& dir, const std::string& name, const std::string& extra) {
  std::string text = read_file(kSource + "/launch_scripts/sim_search.launch.yaml");
  for (std::size_t at; (at = text.find("$(dirname)")) != std::string::npos;) {
    text.replace(at, 10, kSource + "/launch_scripts");
  }
  const std::string path = (dir / name).string();
  std::ofstream(path) << text << extra;
  return path;
}

Outcome search(const std::string& launch, const std::filesystem::path& run,
               const std::string& world, const std::string& objects,
               const std::vector<std::string>& more = {}) {
  std::filesystem::create_directories(run);
  std::vector<std::string> args{
      LOOKOUT_CONTAINER, launch,
      "--set",           "sim.world:=" + world,
      "--set",           "planner.objects_file:=" + objects,
      "--set",           "vision.objects_file:=" + objects,
      "--set",           "search.objects_file:=" + objects,
      "--set",           "search.run_dir:=" + run.string(),
      "--set",           "vision.database:=" + (run.parent_path() / "db").string()};
  args.insert(args.end(), more.begin(), more.end());
  ChildProcess p(args);
  Outcome o;
  const auto code = p.wait(300s);
  EXPECT_EQ(code, 0) << p.err();
  if (code != 0) return o;
  o.results = nlohmann::json::parse(read_file(run / "results.json"));
  for (const auto& f : o.results["found"]) {
    o.found[f["object"].get<std::string>()] = f["position"].get<std::vector<double>>();
  }
  return o;
}

void expect_same_search(const Outcome& a, const Outcome& b, const std::string& what) {
  SCOPED_TRACE(what);
  ASSERT_FALSE(a.results.is_null());
  ASSERT_FALSE(b.results.is_null());
  EXPECT_EQ(b.results["state"], "done");
  ASSERT_EQ(a.found.size(), b.found.size()) << b.results.dump(2);
  for (const auto& [object, p] : a.found) {
    ASSERT_TRUE(b.found.count(object)) << object << ": " << b.results.dump(2);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(b.found.at(object)[k], p[k], 1e-6) << object;
  }
  for (const char* key : {"views_processed", "images_taken", "zooms", "searched_views"}) {
    EXPECT_EQ(a.results[key], b.results[key]) << key;
  }
  // The same motions and the same processing, summed in another order: equal but for rounding.
  EXPECT_NEAR(a.results["robot_time_s"].get<double>(), b.results["robot_time_s"].get<double>(),
              1e-6);
}

}  // namespace

TEST(RecordWholeSearch, SameSearchWithAndWithoutARecorder) {
  const TempDir dir("lookout-record-search");
  const std::string world = (dir / "world.yaml").string();
  ChildProcess gen({LOOKOUT_WORLD_TOOL, "generate", "--seed", "1000", "--rooms", "1", "--objects",
                    "3", "--out", world});
  ASSERT_EQ(gen.wait(60s), 0) << gen.err();
  const std::string objects = (dir / "world.objects.yaml").string();
  ASSERT_TRUE(std::filesystem::exists(objects)) << gen.out();

  const std::string plain = launch_file(dir, "plain.launch.yaml", "");
  const std::string with_recorder = launch_file(
      dir, "recorder.launch.yaml",
      "  - {name: recorder, class: lookout::record::Recorder, parameters: {out: /dev/null}}\n");

  const Outcome alone = search(plain, dir / "alone", world, objects);
  ASSERT_FALSE(alone.results.is_null());
  EXPECT_EQ(alone.results["state"], "done") << alone.results.dump(2);
  EXPECT_GT(alone.results["views_processed"].get<int>(), 0);

  const auto mcap = dir / "component.mcap";
  const Outcome component = search(with_recorder, dir / "component", world, objects,
                                   {"--set", "recorder.out:=" + mcap.string()});
  expect_same_search(alone, component, "with the Recorder component");
  EXPECT_GT(std::filesystem::file_size(mcap), 100000u);  // the frames were recorded

  // A recorder process beside it, listening before the search starts (as demo.sh --record): its
  // reader on vision/look joins while the manager waits for a view.
  const auto process_mcap = dir / "process.mcap";
  ChildProcess recorder({LOOKOUT_RECORD, "--all", "--out", process_mcap.string()});
  std::this_thread::sleep_for(1s);
  const Outcome process = search(plain, dir / "process", world, objects);
  recorder.signal(SIGTERM);
  EXPECT_EQ(recorder.wait(30s), 0) << recorder.err();
  expect_same_search(alone, process, "with lookout record beside it");
  EXPECT_GT(std::filesystem::file_size(process_mcap), 100000u);

  // The recording of that real search, played by lookout play, drives the dashboard: it shows
  // the search's found objects where results.json has them, its plan, map, frame and robot time.
  ChildProcess dash({LOOKOUT_DASHBOARD, "--listen", "127.0.0.1:0", "--frame-rate", "20"});
  const auto port = wait_for_dashboard_port(dash);
  ASSERT_TRUE(port) << dash.err();
  ChildProcess play({LOOKOUT_PLAY, process_mcap.string(), "--rate", "4", "--wait-for-subscribers",
                     "--topics",
                     "/map,/search/plan,/search/status,/search/found,/camera/image_raw"});
  nlohmann::json state;
  auto shown = [&](const nlohmann::json& s) {
    return !s.is_null() && !s["plan"].is_null() && !s["status"].is_null() && !s["map"].is_null() &&
           !s["frame"].is_null() && s["found"].size() == alone.found.size() &&
           s["status"]["robot_time"] == process.results["robot_time_s"];
  };
  for (const auto deadline = std::chrono::steady_clock::now() + 120s;
       std::chrono::steady_clock::now() < deadline && !shown(state);) {
    const auto r = http_get(*port, "/api/state");
    if (r.code == 200) state = nlohmann::json::parse(r.body);
    std::this_thread::sleep_for(100ms);
  }
  ASSERT_TRUE(shown(state)) << "last state: " << state.dump().substr(0, 2000)
                            << "\nplay: " << play.err();
  EXPECT_EQ(play.wait(120s), 0) << play.err();
  for (const auto& f : state["found"]) {
    const std::string object = f["object"].get<std::string>();
    ASSERT_TRUE(process.found.count(object)) << object;
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(f["position"][k].get<double>(), process.found.at(object)[k], 1e-6) << object;
    }
  }
  EXPECT_FALSE(state["plan"]["views"].empty());
  EXPECT_EQ(dash.stop(), 0) << dash.err();

  std::printf("generated world 1000: %zu found, %d views, %d images, %.3f s robot time\n",
              alone.found.size(), alone.results["views_processed"].get<int>(),
              alone.results["images_taken"].get<int>(),
              alone.results["robot_time_s"].get<double>());
}
