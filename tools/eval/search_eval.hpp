// `lookout eval search`: the evaluation of whole searches on simulated worlds (issue 23), from the
// results.json of finished runs. The simulator's ground truth in each file (`ground_truth`) says
// where every placed object is; an object asked for but not placed is absent and must never be
// reported. Per placed object: found within `found_m`, found farther but within `wrong_m`
// (imprecise), a wrong report (farther than `wrong_m`) or missed. A run folder may hold the
// exhaustive baseline's run of the same world in `exhaustive/`, whose robot time is compared.
// When the folder holds the world (world.yaml, and the objects file it names), each miss is
// classified: not coverable, not covered by the plan, or covered but not recognized
// (tools/eval/search_misses.hpp).
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "planning/options.hpp"
#include "tools/eval/search_misses.hpp"

namespace lookout::tools {

struct SearchEvalThresholds {
  double found_m = 0.15;  // a find this close to the truth counts as found
  double wrong_m = 0.30;  // a find farther than this is a wrong report
};

enum class SearchOutcome { kFound, kImprecise, kWrong, kMissed };

struct ObjectOutcome {
  std::string object;
  SearchOutcome outcome = SearchOutcome::kMissed;
  double error_m = -1.0;           // -1 when missed
  std::string distance_method;     // of the find
  std::optional<MissReason> miss;  // why it was missed, when the world is known
  std::string miss_text;           // describe(*miss)
};

struct SearchCounts {
  int placed = 0, found = 0, imprecise = 0, wrong = 0, missed = 0;
  // Misses by class; not coverable ones also by reason (Sight's order: range, tilt, angle,
  // frustum, occlusion).
  int not_coverable = 0, not_covered = 0, not_recognized = 0, unclassified = 0;
  int not_coverable_by[6] = {0, 0, 0, 0, 0, 0};
  void add(const SearchCounts& other);
};

struct RunEvaluation {
  std::string run;    // the run folder's name
  std::string state;  // done or failed
  std::vector<ObjectOutcome> placed;
  std::vector<std::string> absent;           // asked for, not in the world
  std::vector<std::string> absent_reported;  // of those, reported found
  int views = 0, images = 0;
  double robot_time_s = 0.0;
  std::optional<double> baseline_robot_time_s;  // the exhaustive planner's, same world
  std::optional<int> baseline_found;            // objects it found within found_m
  SearchCounts counts() const;
};

// The planner options of the shipped search (launch_scripts/sim_search.params.yaml's `planner`:
// detection_vote_cells 2, tilt_at_final_zoom), which the misses are classified with; the world's
// camera and head are laid over them (sim::planner_options).
planning::PlannerOptions shipped_search_planner_options();

// Throws std::invalid_argument naming the file on a missing or malformed results.json, or one
// without the simulator's ground truth, or a world file that does not load.
RunEvaluation evaluate_run(
    const std::filesystem::path& run_dir, const SearchEvalThresholds& thresholds = {},
    const planning::PlannerOptions& planner = shipped_search_planner_options());

// A Markdown table (one row per run), the misses and wrong reports by name, and the totals
// against the goals of issue 23.
void write_search_report(const std::vector<RunEvaluation>& runs,
                         const SearchEvalThresholds& thresholds, std::ostream& out);
nlohmann::json search_report_json(const std::vector<RunEvaluation>& runs);

}  // namespace lookout::tools
