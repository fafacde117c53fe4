// A whole search on a small generated world (issue 23, docs/world_format.md "Generated worlds"):
// the world nobody tuned for and its own objects file, with its absent object, given to the
// shipped launch file. The search must end, and never report an object the world does not hold.
// It need not find every object (that is what the held-out evaluation measures).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <set>
#include <sstream>
#include <string>

#include "tests/integration/child_process.hpp"

using namespace lookout::testing;
using namespace std::chrono_literals;

namespace {

const std::string kSource = LOOKOUT_SOURCE_DIR_PATH;

// The names after `key:` on the tool's line of that name ("absent: a b").
std::vector<std::string> listed(const std::string& out, const std::string& key) {
  std::vector<std::string> names;
  const auto at = out.find("\n" + key + ":");
  if (at == std::string::npos) return names;
  const auto end = out.find('\n', at + 1);
  std::istringstream line(out.substr(at + key.size() + 2, end - at - key.size() - 2));
  for (std::string n; line >> n;) names.push_back(n);
  return names;
}

}  // namespace

TEST(GeneratedWorld, SearchEndsAndNeverReportsAnAbsentObject) {
  const TempDir dir("lookout-generated");
  const std::string world = (dir / "world.yaml").string();
  ChildProcess gen({LOOKOUT_WORLD_TOOL, "generate", "--seed", "1000", "--rooms", "1", "--objects",
                    "3", "--out", world});
  ASSERT_EQ(gen.wait(60s), 0) << gen.err();
  const std::string out = gen.out();
  const auto absent = listed(out, "absent");
  const auto placed = listed(out, "placed");
  ASSERT_FALSE(absent.empty()) << out;
  ASSERT_EQ(placed.size(), 3u) << out;
  const std::string objects = (dir / "world.objects.yaml").string();
  ASSERT_TRUE(std::filesystem::exists(objects)) << out;

  const TempDir run("lookout-search");
  ChildProcess p({LOOKOUT_CONTAINER, kSource + "/launch_scripts/sim_search.launch.yaml", "--set",
                  "sim.world:=" + world, "--set", "planner.objects_file:=" + objects, "--set",
                  "vision.objects_file:=" + objects, "--set", "search.objects_file:=" + objects,
                  "--set", "search.run_dir:=" + run.path().string()});
  ASSERT_EQ(p.wait(600s), 0) << p.err();
  const auto j = nlohmann::json::parse(read_file(run / "results.json"));
  EXPECT_EQ(j["state"], "done") << j.dump(2);
  // Every object of the objects file was asked for, the absent ones too.
  const auto requested = j["objects_requested"].get<std::vector<std::string>>();
  for (const auto& a : absent) {
    EXPECT_TRUE(std::count(requested.begin(), requested.end(), a)) << a << ": " << j.dump(2);
  }
  std::set<std::string> found;
  for (const auto& f : j["found"]) found.insert(f["object"].get<std::string>());
  for (const auto& a : absent) EXPECT_FALSE(found.count(a)) << a << " reported: " << j.dump(2);
  // What it found is in the world (the report has its true position).
  for (const auto& f : j["found"]) EXPECT_TRUE(f.contains("true_position")) << f.dump();
  std::printf(
      "generated world 1000 (1 room, 3 objects): found %zu of 3, %d views, %.0f s robot "
      "time\n",
      found.size(), j["views_processed"].get<int>(), j["robot_time_s"].get<double>());
}
