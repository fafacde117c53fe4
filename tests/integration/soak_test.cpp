// Soak: 20 searches back to back in one container, each asked for with `lookout search` as a user
// asks, each ending with its objects found; the container's resident memory may grow at most 10%
// from the 2nd search to the 20th (issue 21). What is compared is each search's peak resident set
// (VmHWM, reset before the search through clear_refs): the allocator hands freed memory back over
// time (jemalloc's decay), so VmRSS at one instant depends on when that last happened, while the
// peak is what the search needed. Where clear_refs cannot be written (a restricted /proc), VmRSS
// after each search is compared instead. The 1st search warms up what is made once (the planner's
// maps, vision's caches, allocator pools), so it is the baseline's predecessor, not the baseline.
// Prints each search's time, its peak and the RSS after it.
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

// A line of /proc/PID/status ("VmRSS", "VmHWM"), kB; -1 when it cannot be read.
long status_kb(pid_t pid, const std::string& key) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key + ":", 0) == 0) return std::stol(line.substr(key.size() + 1));
  }
  return -1;
}

// Starts a new peak: VmHWM becomes the current RSS (proc(5), clear_refs value 5).
bool reset_peak(pid_t pid) {
  std::ofstream out("/proc/" + std::to_string(pid) + "/clear_refs");
  out << "5\n";
  return static_cast<bool>(out.flush());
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
  std::printf("container pid %d, RSS at start %ld kB\n", container.pid(),
              status_kb(container.pid(), "VmRSS"));

  long peak_2nd = -1, peak_last = -1;
  std::vector<double> times;
  for (int i = 1; i <= kSearches; ++i) {
    const bool peak_reset = reset_peak(container.pid());
    if (!peak_reset && i == 1) std::printf("cannot write /proc/PID/clear_refs: comparing VmRSS\n");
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
    const long peak = status_kb(container.pid(), peak_reset ? "VmHWM" : "VmRSS");
    std::printf("search %2d: %6.1f s, container peak RSS %ld kB, RSS after %ld kB\n", i, seconds,
                peak, status_kb(container.pid(), "VmRSS"));
    std::fflush(stdout);
    if (i == 2) peak_2nd = peak;
    if (i == kSearches) peak_last = peak;
  }
  ASSERT_GT(peak_2nd, 0);
  ASSERT_GT(peak_last, 0);
  double total = 0, slowest = 0;
  for (double t : times) {
    total += t;
    slowest = std::max(slowest, t);
  }
  const double growth = 100.0 * (peak_last - peak_2nd) / peak_2nd;
  std::printf(
      "peak RSS in search 2: %ld kB, in search %d: %ld kB (%+.1f%%); searches: mean %.1f s, "
      "slowest %.1f s\n",
      peak_2nd, kSearches, peak_last, growth, total / kSearches, slowest);
  EXPECT_LE(peak_last, peak_2nd * 1.10)
      << "the container grew " << growth << "% from search 2 to search " << kSearches;
  EXPECT_EQ(container.stop(), 0) << container.err();
}
