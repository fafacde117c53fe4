// The search's report from a plain record: results.json written whole or not at all, and the
// summary table.
#include "components/search/search_report.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

namespace lookout::search {
namespace {

namespace fs = std::filesystem;

SearchRecord a_record() {
  SearchRecord r;
  r.request_id = 3;
  r.state = "running";
  r.requested = {"book", "cup"};
  r.left = {"cup"};
  lookout_msgs::msg::ObjectFound f;
  f.object = "book";
  f.position.x = 1.0;
  f.position.y = 2.0;
  f.position.z = 0.5;
  r.found.push_back(f);
  return r;
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(SearchReport, ResultsJsonIsReplacedWholeAndAFailedWriteKeepsThePreviousFile) {
  const fs::path dir = fs::temp_directory_path() / ("lookout-report-" + std::to_string(getpid()));
  fs::remove_all(dir);
  SearchRecord r = a_record();
  ASSERT_EQ(write_results_file(r, dir), "");
  const auto first = nlohmann::json::parse(read(dir / "results.json"));
  EXPECT_EQ(first["state"], "running");
  EXPECT_EQ(first["found"][0]["object"], "book");
  EXPECT_FALSE(fs::exists(dir / "results.json.tmp"));

  // The folder made read-only: the write fails, says why, and the previous file stays.
  if (geteuid() != 0) {  // root writes anyway
    fs::permissions(dir, fs::perms::owner_read | fs::perms::owner_exec);
    r.state = "done";
    const std::string error = write_results_file(r, dir);
    fs::permissions(dir, fs::perms::owner_all);
    EXPECT_NE(error.find("cannot create"), std::string::npos) << error;
    EXPECT_EQ(nlohmann::json::parse(read(dir / "results.json"))["state"], "running");
  }
  // A temporary file name that is a folder: the write fails the same way.
  fs::create_directories(dir / "results.json.tmp");
  r.state = "done";
  const std::string error = write_results_file(r, dir);
  EXPECT_NE(error.find("results.json.tmp"), std::string::npos) << error;
  EXPECT_EQ(nlohmann::json::parse(read(dir / "results.json"))["state"], "running");
  fs::remove_all(dir);
}

// The keys the README promises for results.json, each present.
TEST(SearchReport, ResultsJsonHasTheDocumentedKeys) {
  const auto j = results_json(a_record());
  for (const char* key :
       {"state", "end_reason", "planner", "objects_requested", "rooms_requested", "objects_left",
        "views_processed", "images_taken", "zooms", "robot_time_s", "wall_time_s", "skipped_views",
        "unreachable_nodes", "pairs_at_unreachable_nodes", "found"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  for (const char* key : {"object", "position", "distance_m", "distance_method", "matched_features",
                          "training_features", "node", "view", "robot_time_s"}) {
    EXPECT_TRUE(j["found"][0].contains(key)) << key;
  }
}

// With the simulator's ground truth: the error of each find, and where every placed object is,
// found or not (what `lookout eval search` tells missed from absent objects by).
TEST(SearchReport, ResultsJsonCarriesTheGroundTruthWhenThereIsOne) {
  SearchRecord r = a_record();
  EXPECT_FALSE(results_json(r).contains("ground_truth"));
  const std::string truth =
      "objects:\n"
      "  - {name: book, centre: [1, 2, 0.4], front_centre: [1, 2.1, 0.5]}\n"
      "  - {name: cup, centre: [3, 1, 0.8], front_centre: [3, 1.05, 0.8]}\n";
  r.ground_truth = &truth;
  const auto j = results_json(r);
  EXPECT_NEAR(j["found"][0]["error_m"].get<double>(), 0.1, 1e-9);
  ASSERT_EQ(j["ground_truth"].size(), 2u);
  EXPECT_EQ(j["ground_truth"][0]["object"], "book");
  EXPECT_EQ(j["ground_truth"][1]["object"], "cup");
  EXPECT_EQ(j["ground_truth"][1]["true_position"][1].get<double>(), 1.05);
}

// What --resume reads back is what was written: request, finds, views searched, counts.
TEST(SearchReport, ResultsFileReadsBackForResume) {
  const fs::path dir = fs::temp_directory_path() / ("lookout-resume-" + std::to_string(getpid()));
  fs::remove_all(dir);
  SearchRecord r = a_record();
  r.rooms = {0, 2};
  r.planner = "grid";
  r.views_done = 7;
  r.robot_time_s = 123.5;
  r.found[0].distance_method = 3;
  r.searched_views = {{4, 0.5, -0.25}, {4, 1.0, 0.0}};
  ASSERT_EQ(write_results_file(r, dir), "");
  const SearchRecord back = read_results_file(dir / "results.json");
  EXPECT_EQ(back.request_id, 3u);
  EXPECT_EQ(back.requested, r.requested);
  EXPECT_EQ(back.left, r.left);
  EXPECT_EQ(back.rooms, r.rooms);
  EXPECT_EQ(back.planner, "grid");
  EXPECT_EQ(back.views_done, 7u);
  EXPECT_DOUBLE_EQ(back.robot_time_s, 123.5);
  ASSERT_EQ(back.found.size(), 1u);
  EXPECT_EQ(back.found[0].object, "book");
  EXPECT_EQ(back.found[0].distance_method, 3);
  ASSERT_EQ(back.searched_views.size(), 2u);
  EXPECT_EQ(back.searched_views[1].node, 4);
  EXPECT_DOUBLE_EQ(back.searched_views[0].tilt, -0.25);
  std::ofstream(dir / "broken.json") << "{\"state\": \"running\"}";
  try {
    read_results_file(dir / "broken.json");
    ADD_FAILURE() << "a results file without a request was read";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("broken.json: not a results file to resume from"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(read_results_file(dir / "none.json"), std::invalid_argument);
  fs::remove_all(dir);
}

TEST(SearchReport, SummaryListsEveryObjectAskedFor) {
  const std::string s = summary(a_record());
  EXPECT_NE(s.find("book        yes    (1.00, 2.00, 0.50)"), std::string::npos) << s;
  EXPECT_NE(s.find("cup         no"), std::string::npos) << s;
  EXPECT_NE(s.find("1 of 2 found"), std::string::npos) << s;
}

}  // namespace
}  // namespace lookout::search
