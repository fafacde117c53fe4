// What a search reports, from a plain record of it: results.json (written whole or not at all),
// map.png and the summary table. The search manager fills the record; nothing here knows its
// state machine.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "msg/lookout_msgs.hpp"
#include "msg/nav_msgs.hpp"

namespace lookout::search {

struct SearchRecord {
  uint32_t request_id = 0;
  std::string state;  // running, done or failed
  std::string end_reason;
  std::vector<std::string> requested;  // the objects asked for
  std::vector<std::string> left;       // not found yet
  std::vector<int32_t> rooms;          // empty: every room
  std::string planner;                 // the planner asked for (empty: the launch file's)
  uint32_t views_done = 0, images = 0, zooms = 0;
  double robot_time_s = 0.0, wall_time_s = 0.0;
  std::set<uint32_t> skipped_views, done_views;
  std::vector<int> unreachable_nodes;
  std::vector<int> path_nodes;  // where the base stopped, in order
  // Every view searched (or skipped) by where it looked: a resumed search does not look again.
  struct ViewPose {
    int node = -1;
    double pan = 0.0, tilt = 0.0;
  };
  std::vector<ViewPose> searched_views;
  std::vector<lookout_msgs::msg::ObjectFound> found;
  // Borrowed from the manager for the call (absent: nullptr).
  const lookout_msgs::msg::ViewPlan* plan = nullptr;
  const nav_msgs::msg::OccupancyGrid* map = nullptr;
  const lookout_msgs::msg::NavGraph* graph = nullptr;
  const std::string* ground_truth = nullptr;  // the simulator's YAML, for the error column
};

// "a, b, c": the text of each item, comma separated.
template <class Items, class Text>
std::string joined(const Items& items, Text text) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : ", ") + text(item);
  return out;
}

nlohmann::json results_json(const SearchRecord& record);

// The record results.json holds (what --resume carries on from): request, found objects, views
// searched, counts and robot time. Throws std::invalid_argument naming the file and what is
// missing or malformed.
SearchRecord read_results_file(const std::filesystem::path& file);

// `run_dir`/results.json, atomically: written to a temporary file, flushed to disk, renamed over
// the old one and the folder flushed, so a crash at any instant leaves the previous or the new
// file whole. Returns what went wrong ("" on success); the previous file is then kept.
std::string write_results_file(const SearchRecord& record, const std::filesystem::path& run_dir);

// `run_dir`/map.png: the map, graph, planned views, path driven, true and estimated positions.
// Nothing without a map.
void write_map_png(const SearchRecord& record, const std::filesystem::path& run_dir);

// The table of every object asked for (found or not, estimate, truth, error, distance method),
// the totals and what the search did not cover.
std::string summary(const SearchRecord& record);

}  // namespace lookout::search
