// Soak: 20 searches back to back in one container, each asked for with `lookout search` as a user
// asks, each ending with its objects found; the container's resident memory (VmRSS) may grow at
// most 10% from the end of the 2nd search to the end of the 20th (issue 21). The 1st search warms
// up what is made once (the planner's maps, vision's caches, allocator pools), so it is the
// baseline's predecessor, not the baseline. Prints each search's time and the RSS after each.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "tests/integration/child_process.hpp"

using namespace lookout::testing;
using namespace std::chrono_literals;

namespace {

const std::string kSource = LOOKOUT_SOURCE_DIR_PATH;
constexpr int kSearches = 20;
// Office room as demo.sh searches it (the OctoMap planner): each search looks for every object
// the system knows (`lookout search` without --objects) and must find all six.
const std::vector<std::string> kObjects{"book", "rice", "mousepad", "cup", "robot", "trackball"};

// The VmRSS line of /proc/PID/status, kB; -1 when it cannot be read.
long rss_kb(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

}  // namespace

TEST(Soak, TwentySearchesInOneContainerEndAndItsMemoryStaysFlat) {
  const TempDir run("lookout-soak");
  const std::string world = kSource + "/launch_scripts/worlds/office_room.yaml";
  const std::string objects = (run / "objects.yaml").string();
  {
    ChildProcess tool({LOOKOUT_OBJECTS_TOOL, "--world", world, "--out", objects});
    ASSERT_EQ(tool.wait(60s), 0) << tool.err();
  }
  ChildProcess container(
      {LOOKOUT_CONTAINER, kSource + "/launch_scripts/sim_search.launch.yaml", "--set",
       "sim.world:=" + world, "--set", "planner.objects_file:=" + objects, "--set",
       "vision.objects_file:=" + objects, "--set", "search.objects_file:=" + objects, "--set",
       "search.run_dir:=" + run.path().string(), "--set", "search.auto_start:=false", "--set",
       "search.shutdown_when_done:=false"});
  // Every component made (vision has trained): the search manager listens.
  bool running = false;
  for (int i = 0; i < 3000 && !running && !container.wait(100ms); ++i) {
    running = container.err().find("running 4 component(s)") != std::string::npos;
  }
  ASSERT_TRUE(running) << container.err();
  std::printf("container pid %d, RSS at start %ld kB\n", container.pid(), rss_kb(container.pid()));

  long rss_after_2nd = -1, rss_after_last = -1;
  std::vector<double> times;
  for (int i = 1; i <= kSearches; ++i) {
    const auto start = std::chrono::steady_clock::now();
    ChildProcess tool({LOOKOUT_SEARCH_TOOL, "--id", std::to_string(1000 + i), "--timeout", "600"});
    const auto code = tool.wait(700s);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    times.push_back(seconds);
    const std::string out = tool.out();
    ASSERT_EQ(code, 0) << "search " << i << ":\n"
                       << out << tool.err() << "\ncontainer:\n"
                       << container.err();
    EXPECT_NE(out.find("[done]"), std::string::npos) << "search " << i << ":\n" << out;
    for (const auto& o : kObjects) {
      EXPECT_NE(out.find("found " + o + " at"), std::string::npos)
          << "search " << i << " did not find " << o << ":\n"
          << out;
    }
    const long rss = rss_kb(container.pid());
    std::printf("search %2d: %6.1f s, container RSS %ld kB\n", i, seconds, rss);
    std::fflush(stdout);
    if (i == 2) rss_after_2nd = rss;
    if (i == kSearches) rss_after_last = rss;
  }
  ASSERT_GT(rss_after_2nd, 0);
  ASSERT_GT(rss_after_last, 0);
  double total = 0, slowest = 0;
  for (double t : times) {
    total += t;
    slowest = std::max(slowest, t);
  }
  const double growth = 100.0 * (rss_after_last - rss_after_2nd) / rss_after_2nd;
  std::printf(
      "RSS after search 2: %ld kB, after search %d: %ld kB (%+.1f%%); searches: mean %.1f s, "
      "slowest %.1f s\n",
      rss_after_2nd, kSearches, rss_after_last, growth, total / kSearches, slowest);
  EXPECT_LE(rss_after_last, rss_after_2nd * 1.10)
      << "the container grew " << growth << "% from search 2 to search " << kSearches;
  EXPECT_EQ(container.stop(), 0) << container.err();
}
