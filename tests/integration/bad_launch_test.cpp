// Bad launch files: non-zero exit, one message naming file, line and key, nothing started.
#include <gtest/gtest.h>

#include <filesystem>

#include "tests/integration/child_process.hpp"

using namespace lookout::testing;
using namespace std::chrono_literals;

namespace {

struct Result {
  int code;
  std::string err;
};

Result run_launch(const std::string& text) {
  const TempDir dir("lookout-bad");
  const auto file = dir / "bad.launch.yaml";
  write_file(file, text);
  ChildProcess p({LOOKOUT_CONTAINER, file.string(), "--duration", "5"});
  auto code = p.wait(30s);
  return {code.value_or(-1), p.err()};
}

const char* kCamera = R"(components:
  - name: camera
    class: lookout::demo::SyntheticCamera
    parameters: {rate: 20.0}
)";

}  // namespace

TEST(BadLaunch, YamlErrorNamesTheLine) {
  auto r = run_launch("components:\n  - name: camera\n    class: [oops\n");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("bad.launch.yaml:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("YAML error"), std::string::npos) << r.err;
}

TEST(BadLaunch, UnknownComponentNamesLineAndClass) {
  auto r = run_launch(std::string(kCamera) + "  - name: thing\n    class: lookout::Nope\n");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("bad.launch.yaml:6"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("unknown class 'lookout::Nope'"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("running"), std::string::npos) << r.err;  // nothing started
}

TEST(BadLaunch, WrongParameterTypeNamesFileLineComponentAndKey) {
  auto r = run_launch(std::string(kCamera) +
                      "  - name: monitor\n    class: lookout::demo::FrameRateMonitor\n"
                      "    parameters:\n      report_period: often\n");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("bad.launch.yaml:8"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("component 'monitor'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'report_period'"), std::string::npos) << r.err;
  // The camera was valid, yet nothing ran: all components are created before any runs.
  EXPECT_EQ(r.err.find("running"), std::string::npos) << r.err;
}

TEST(BadLaunch, OutOfRangeAndUnknownParameters) {
  auto r = run_launch(
      "components:\n  - name: camera\n    class: lookout::demo::SyntheticCamera\n"
      "    parameters: {rate: 0}\n");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("bad.launch.yaml:4"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("in [0.1, 1000]"), std::string::npos) << r.err;

  r = run_launch(
      "components:\n  - name: camera\n    class: lookout::demo::SyntheticCamera\n"
      "    parameters:\n      rate: 10\n      fps: 10\n");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("bad.launch.yaml:6"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'fps'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("unknown parameter"), std::string::npos) << r.err;
}

TEST(BadLaunch, BadVisionOptionsFileNamesTheFileAndTheKey) {
  const TempDir dir("lookout-bad-options");
  const auto options = dir / "vision_options.yaml";
  write_file(options, "%YAML:1.0\n---\ndistance_vote_mass_full_cell_vote: 2\n");
  auto r = run_launch(
      "components:\n  - name: vision\n    class: lookout::search::Vision\n"
      "    parameters:\n      options: " +
      options.string() + "\n");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("component 'vision'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(options.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'distance_vote_mass_full_cell_vote'"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("running"), std::string::npos) << r.err;
}

TEST(BadLaunch, MissingFile) {
  ChildProcess p({LOOKOUT_CONTAINER, "/nonexistent/none.launch.yaml"});
  EXPECT_NE(p.wait(20s).value_or(0), 0);
  EXPECT_NE(p.err().find("cannot open"), std::string::npos) << p.err();
}

TEST(BadLaunch, ValidFileChecksClean) {
  const TempDir dir("lookout-good");
  write_file(dir / "good.launch.yaml", kCamera);
  ChildProcess p({LOOKOUT_CONTAINER, (dir / "good.launch.yaml").string(), "--check"});
  EXPECT_EQ(p.wait(20s), 0) << p.err();
  EXPECT_NE(p.out().find("launch file is valid"), std::string::npos);
}
