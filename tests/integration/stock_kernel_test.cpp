// A stock Debian 12 kernel: net.core.rmem_max and wmem_max at their default 212992, where the
// project's Cyclone configuration once refused to create a participant. Lowering them needs root;
// the old values come back however the test ends (a watchdog restores them if it is killed).
// CTest runs this test alone (RUN_SERIAL): the limits are the whole machine's.
#include <gtest/gtest.h>

#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <cstring>
#include <string>
#include <vector>

#include "tests/integration/child_process.hpp"
#include "tests/integration/split_launch.hpp"

using namespace lookout::testing;
using namespace std::chrono_literals;

namespace {

const std::string kContainer = LOOKOUT_CONTAINER;
const std::string kTopicTool = LOOKOUT_TOPIC_TOOL;
constexpr long kStockLimit = 212992;
const std::vector<std::string> kLimits = {"/proc/sys/net/core/rmem_max",
                                          "/proc/sys/net/core/wmem_max"};

long read_limit(const std::string& path) {
  std::ifstream in(path);
  long v = -1;
  in >> v;
  return v;
}

bool write_limit(const std::string& path, long value) {
  {
    std::ofstream out(path);
    out << value << '\n';
    if (!out.flush()) return false;
  }
  return read_limit(path) == value;
}

class StockKernel : public ::testing::Test {
 protected:
  void SetUp() override {
    if (geteuid() != 0) GTEST_SKIP() << "skipped: lowering net.core.rmem_max needs root";
    for (const auto& path : kLimits) saved_.push_back(read_limit(path));
    start_watchdog();
    for (const auto& path : kLimits) {
      if (!write_limit(path, kStockLimit)) {
        GTEST_SKIP() << "skipped: cannot write " << path << " (" << std::strerror(errno) << ")";
      }
    }
  }

  void TearDown() override {
    for (std::size_t i = 0; i < saved_.size(); ++i) {
      if (saved_[i] > 0) {
        EXPECT_TRUE(write_limit(kLimits[i], saved_[i])) << kLimits[i];
      }
    }
    if (watchdog_ > 0) {
      kill(watchdog_, SIGKILL);
      waitpid(watchdog_, nullptr, 0);
    }
  }

 private:
  // A process of its own session (a timeout's kill of this test's group does not reach it) that
  // writes the saved limits back once this process is gone. Only async-signal-safe calls after
  // fork(): the lines to write are formatted before.
  void start_watchdog() {
    std::vector<std::string> lines;
    for (long v : saved_) lines.push_back(std::to_string(v) + "\n");
    const pid_t parent = getpid();
    watchdog_ = fork();
    if (watchdog_ != 0) return;
    setsid();
    while (getppid() == parent) usleep(100000);
    for (std::size_t i = 0; i < lines.size(); ++i) {
      if (saved_[i] <= 0) continue;
      const int fd = open(kLimits[i].c_str(), O_WRONLY);
      if (fd < 0) continue;
      [[maybe_unused]] ssize_t n = write(fd, lines[i].data(), lines[i].size());
      close(fd);
    }
    _exit(0);
  }

  std::vector<long> saved_;
  pid_t watchdog_ = -1;
};

std::filesystem::path camera_launch(const TempDir& dir, int width, int height,
                                    const std::string& profile) {
  write_file(dir / "camera.launch.yaml", R"(components:
  - name: camera
    class: lookout::demo::SyntheticCamera
    parameters: {width: )" + std::to_string(width) +
                                             ", height: " + std::to_string(height) + R"(, rate: 5.0}
    remappings: {image_raw: /camera/image_raw}
    qos: {/camera/image_raw: {profile: )" + profile +
                                             R"(}}
)");
  return dir / "camera.launch.yaml";
}

}  // namespace

TEST_F(StockKernel, TheContainerStartsAndSaysWhatTheSmallBufferCosts) {
  ChildProcess container({kContainer, "--run", "lookout::demo::SyntheticCamera", "--name", "camera",
                          "--duration", "1"});
  EXPECT_EQ(container.wait(30s), 0) << container.err();
  EXPECT_NE(container.err().find("net.core.rmem_max limits it"), std::string::npos)
      << container.err();
}

TEST_F(StockKernel, SplitLaunchProcessesTalk) {
  const TempDir dir("lookout-stock-split");
  ChildProcess container(
      {kContainer, write_split_launch(dir.path(), 20.0).string(), "--duration", "6"});
  EXPECT_EQ(container.wait(40s), 0) << container.err();
  // The monitor's frames came from the camera's process.
  EXPECT_NE(container.err().find("Hz, 320x240 rgb8"), std::string::npos) << container.err();
}

TEST_F(StockKernel, TopicEchoGetsTheSearchsImages) {
  const TempDir dir("lookout-stock-echo");
  ChildProcess container({kContainer, camera_launch(dir, 320, 240, "sensor_data").string()});
  ChildProcess echo({kTopicTool, "echo", "/camera/image_raw", "--count", "1", "--timeout", "30"});
  EXPECT_EQ(echo.wait(40s), 0) << echo.err();
  EXPECT_NE(echo.out().find("(230400 elements)"), std::string::npos) << echo.out();
  EXPECT_EQ(container.stop(), 0) << container.err();
}

// Images too large for the buffer in one burst still arrive when reliable: Cyclone resends the
// fragments the kernel dropped.
TEST_F(StockKernel, ReliableFullHdImagesStillArrive) {
  const TempDir dir("lookout-stock-hd");
  ChildProcess container({kContainer, camera_launch(dir, 1920, 1080, "default").string()});
  ChildProcess hz({kTopicTool, "hz", "/camera/image_raw", "--count", "5", "--timeout", "60"});
  EXPECT_EQ(hz.wait(70s), 0) << hz.err() << container.err();
  EXPECT_NE(hz.out().find("average rate:"), std::string::npos) << hz.out();
  EXPECT_EQ(container.stop(), 0) << container.err();
}
