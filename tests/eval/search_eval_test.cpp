// `lookout eval search` on hand-made results.json files: each outcome counted where it belongs,
// absent objects told from missed ones, the baseline compared, bad files named.
#include "tools/eval/search_eval.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <fstream>
#include <sstream>

namespace lookout::tools {
namespace {

namespace fs = std::filesystem;

struct RunDir {
  fs::path path;
  explicit RunDir(const std::string& name)
      : path(fs::temp_directory_path() / ("lookout-eval-" + std::to_string(getpid())) / name) {
    fs::create_directories(path);
  }
  void write(const std::string& relative, const nlohmann::json& j) const {
    fs::create_directories((path / relative).parent_path());
    std::ofstream(path / relative) << j.dump();
  }
};

nlohmann::json find(const std::string& object, double error) {
  return {{"object", object}, {"error_m", error}, {"distance_method", "SIFT"}};
}

nlohmann::json truth(const std::string& object) {
  return {{"object", object}, {"true_position", {1.0, 2.0, 0.5}}};
}

nlohmann::json results(double robot_time, const nlohmann::json& found) {
  return {{"state", "done"},
          {"views_processed", 40},
          {"images_taken", 90},
          {"robot_time_s", robot_time},
          {"objects_requested", {"book", "cup", "mug", "box", "ghost"}},
          {"found", found},
          {"ground_truth", {truth("book"), truth("cup"), truth("mug"), truth("box")}}};
}

TEST(SearchEval, EachOutcomeIsCountedAndAbsentObjectsAreToldFromMissedOnes) {
  const RunDir run("world_1000");
  // ghost is asked for but not placed: reporting it is the worst outcome there is.
  run.write("results.json", results(300.0, {find("book", 0.02), find("cup", 0.2), find("mug", 1.4),
                                            find("ghost", -1)}));
  run.write("exhaustive/results.json", results(1000.0, {find("book", 0.01), find("cup", 0.05)}));
  const RunEvaluation r = evaluate_run(run.path);
  EXPECT_EQ(r.run, "world_1000");
  const SearchCounts c = r.counts();
  EXPECT_EQ(c.placed, 4);
  EXPECT_EQ(c.found, 1);      // book
  EXPECT_EQ(c.imprecise, 1);  // cup, 0.2 m
  EXPECT_EQ(c.wrong, 1);      // mug, 1.4 m
  EXPECT_EQ(c.missed, 1);     // box
  EXPECT_EQ(r.absent, std::vector<std::string>{"ghost"});
  EXPECT_EQ(r.absent_reported, std::vector<std::string>{"ghost"});
  ASSERT_TRUE(r.baseline_robot_time_s);
  EXPECT_EQ(*r.baseline_robot_time_s, 1000.0);
  EXPECT_EQ(*r.baseline_found, 2);

  std::ostringstream report;
  write_search_report({r}, {}, report);
  const std::string text = report.str();
  EXPECT_NE(text.find("| world_1000 | done | 4 | 1 | 1 | 1 | 1 | 1 of 1 | 40 | 90 | 300 | 1000 |"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("mug wrong, 1.40 m off (SIFT)"), std::string::npos) << text;
  EXPECT_NE(text.find("box missed"), std::string::npos) << text;
  EXPECT_NE(text.find("ghost ABSENT, reported"), std::string::npos) << text;
  EXPECT_NE(text.find("1 of 1 absent objects reported"), std::string::npos) << text;
  EXPECT_NE(text.find("0.30 on average over 1 run(s)"), std::string::npos) << text;
  const auto j = search_report_json({r});
  EXPECT_EQ(j[0]["objects"][2]["outcome"], "wrong");

  // Other thresholds move the lines.
  const RunEvaluation loose = evaluate_run(run.path, {0.25, 2.0});
  EXPECT_EQ(loose.counts().found, 2);
  EXPECT_EQ(loose.counts().wrong, 0);
  fs::remove_all(run.path.parent_path());
}

TEST(SearchEval, BadRunFoldersAreErrorsNamingTheFile) {
  const RunDir run("bad");
  EXPECT_THROW(
      {
        try {
          evaluate_run(run.path);
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("results.json: cannot open it"), std::string::npos)
              << e.what();
          throw;
        }
      },
      std::invalid_argument);
  std::ofstream(run.path / "results.json") << "{\"state\": ";
  EXPECT_THROW(evaluate_run(run.path), std::invalid_argument);
  // A real robot's run has no ground truth to evaluate against.
  nlohmann::json no_truth = results(1.0, nlohmann::json::array());
  no_truth.erase("ground_truth");
  run.write("results.json", no_truth);
  try {
    evaluate_run(run.path);
    ADD_FAILURE() << "no ground truth accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no ground_truth"), std::string::npos) << e.what();
  }
  fs::remove_all(run.path.parent_path());
}

}  // namespace
}  // namespace lookout::tools
