// Search manager: runs a search. It takes a request (objects, or all), has the planner plan it,
// drives the base node by node in the plan's order (rooms next-closest-first, nodes nearest
// first), has vision search each view, removes found unique objects from the plan, and reports
// progress and results as they come.
//
//   subscribes  search/request     lookout_msgs/SearchRequest   default
//               search/plan        lookout_msgs/ViewPlan        latched (the whole plan)
//               search/plan_changes lookout_msgs/ViewPlanChanges latched, last 64 (done, dropped)
//               base/state         lookout_msgs/BaseState       default
//               vision/result      lookout_msgs/LookResult      default
//               search/detections  lookout_msgs/Detections      sensor_data: vision's hypotheses,
//                                  where a later pass looks again (second_look_needs_evidence)
//               search/found_elsewhere lookout_msgs/ObjectFound reliable: objects another robot
//                                  found (the fleet coordinator forwards them); a unique one is
//                                  no longer sought, but is not this robot's find
//               map, nav_graph     for map.png and scan matching (latched)
//               scan               sensor_msgs/LaserScan         sensor_data: the pose at each stop
//                                  refined against the map (scan_localizer.hpp)
//               sim/ground_truth   std_msgs/String (YAML); only for the report's error column
//   publishes   planner/request    lookout_msgs/SearchRequest   default
//               search/plan_update lookout_msgs/PlanUpdate      default
//               search/plan_request lookout_msgs/PlanRequest    default (a change was missed)
//               base/goal          lookout_msgs/NavGoal         default
//               vision/look        lookout_msgs/LookRequest     default
//               search/status      lookout_msgs/SearchStatus    default
//               search/found       lookout_msgs/ObjectFound     reliable, transient local, keep all
//
// With `run_dir` set it writes results.json (rewritten as each object is found, so a stopped
// run loses nothing found, and every `results_period` seconds with the views searched) and, at
// the end, map.png.
#pragma once

#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <unordered_map>

#include "components/runtime/node.hpp"
#include "components/search/scan_localizer.hpp"
#include "components/search/search_report.hpp"
#include "idl/plan_mirror.hpp"
#include "msg/lookout_msgs.hpp"
#include "msg/nav_msgs.hpp"
#include "msg/std_msgs.hpp"
#include "planning/view_planning.hpp"

namespace lookout::search {

class SearchManager : public runtime::Node {
 public:
  explicit SearchManager(const runtime::NodeOptions& options);
  ~SearchManager() override;

  struct Found {
    lookout_msgs::msg::ObjectFound msg;
  };
  enum class State { kIdle, kPlanning, kDriving, kTurning, kLooking, kDone };

 private:
  void on_request(const lookout_msgs::msg::SearchRequest& request);
  void on_plan(const lookout_msgs::msg::ViewPlan& plan);
  void on_plan_changes(const lookout_msgs::msg::ViewPlanChanges& changes);
  // Whether the search would look at `view` now (pending, not searched, wanted, not at a node
  // left behind, or at an unreachable one when the plan returns to nodes). Once false it stays
  // false for the rest of the plan's layout.
  bool eligible(const lookout_msgs::msg::PlannedView& view) const;
  // Whether `view` is to look for its k-th object: still sought, and in a later pass
  // (second_look_needs_evidence) only near a hypothesis of it that a view searched before raised.
  bool wanted(const lookout_msgs::msg::PlannedView& view, std::size_t k) const;
  // Whether a hypothesis of `object` from a view searched so far lies in `view`'s look for it.
  bool evidence_near(const lookout_msgs::msg::PlannedView& view, std::size_t k) const;
  void on_detections(const lookout_msgs::msg::Detections& detections);
  // Where graph node `node` stands (the nav graph's), if known.
  std::optional<std::pair<double, double>> node_position(int node) const;
  void on_base(const lookout_msgs::msg::BaseState& state);
  void on_result(const lookout_msgs::msg::LookResult& result);
  void on_found_elsewhere(const lookout_msgs::msg::ObjectFound& found);
  // A unique object found (here or by another robot) is sought no more: no LookRequest names it
  // again. Returns whether it was still sought.
  bool stop_seeking(const std::string& object);
  // Tells the planner what was found (its views leave the plan) and which views are done.
  void send_plan_update(std::vector<std::string> found_objects, std::vector<uint32_t> done_views);
  void on_tick();
  // Carries on the search of results.json (`resume`): its request, what it found and searched.
  void resume();
  // Marks the plan's views that look where a resumed search already looked as done.
  void skip_searched_views(bool first_plan);
  void start(uint32_t request_id, std::vector<std::string> objects, std::vector<int32_t> rooms,
             std::string planner);
  // Picks what to do next: the next view here, the next node, or the end.
  void advance();
  void drive_to(int node, std::optional<double> heading);
  void look(const lookout_msgs::msg::PlannedView& view);
  void node_unreachable(int node, const std::string& why);
  // Moves a find to where it lies seen from the pose the laser refines; says how, for the log.
  std::string place_from_refined_pose(lookout_msgs::msg::ObjectFound& found);
  void finish(const std::string& why, bool failed = false);
  void publish_status(const std::string& message);
  // A plain record of the search so far, for the report (search_report.hpp).
  SearchRecord record() const;
  // results.json now; write_results_soon() marks it out of date and writes it when the last
  // write is results_period_ old, or ten times as old as it took (on_tick catches up on what is
  // left).
  void write_results();
  void write_results_soon();
  void write_map_png() const;
  void print_summary() const;
  // The next view to search, moving cursors over views passed over for good.
  std::optional<lookout_msgs::msg::PlannedView> next_view();
  double wall_time() const;

  // Parameters.
  std::vector<std::string> known_objects_;
  bool auto_start_ = true;
  std::vector<std::string> auto_objects_;
  std::vector<int32_t> auto_rooms_;
  std::string run_dir_;
  double results_period_ = 2.0;
  bool results_dirty_ = false;
  runtime::Clock::time_point results_written_;
  double results_write_seconds_ = 0.0;  // wall time the last write took
  bool shutdown_when_done_ = false;
  double result_timeout_ = 120.0;
  double goal_timeout_ = 60.0;
  double pan_limit_ = 1.2;
  // A plan's later pass looks for an object only near a hypothesis of it from the views searched
  // (docs/EVALUATION.md, issue 23): its pairs were all covered once already, so an object that
  // gave no hypothesis there is unlikely there.
  bool second_look_needs_evidence_ = false;
  std::optional<ScanLocalizer> localizer_;  // without it (pose_refinement off) the estimate stands

  std::mutex mutex_;
  State state_ = State::kIdle;
  uint32_t request_id_ = 0;
  std::vector<std::string> sought_;
  std::set<std::string> unique_;
  std::vector<std::string> requested_;
  std::vector<int32_t> rooms_;  // empty: every room
  std::string planner_;         // empty: the planner's own choice
  bool failed_ = false;
  idl::PlanMirror plan_;
  bool awaiting_repair_ = false;  // a node was found unreachable: wait for the repaired plan
  struct ViewOrder {
    uint64_t layout = 0;  // of plan_ when made
    std::size_t cursor = 0;
    std::unordered_map<int, std::vector<std::size_t>> at_node;  // positions in plan order
    std::unordered_map<int, std::size_t> node_cursor;
    // The plan visits a node more than once (a later pass, PlannerOptions::second_pass): then its
    // order is the search's, and a node left behind is returned to.
    bool returns = false;
    // Views of a later pass: from the plan's first return to a node left behind on (the pass may
    // begin a little earlier, at the node pass 1 ends at; those views count as pass 1's).
    std::set<uint32_t> later_pass;
  } order_;
  // Per object, where its hypotheses were: per view searched, the widest frame that held one.
  std::map<std::string, std::map<uint32_t, planning::LookWedge>> evidence_;
  // Per view looked at: where the camera stood and the base's heading then.
  std::map<uint32_t, planning::LookWedge> look_origin_;
  std::set<uint32_t> done_views_;
  std::set<uint32_t> skipped_views_;
  std::set<int> completed_nodes_;
  std::vector<int> unreachable_nodes_;
  std::vector<Found> found_;
  // Unique objects of this search another robot found: not sought, not this robot's finds (not on
  // search/found, not in results.json's "found").
  std::vector<std::string> found_elsewhere_;
  std::optional<lookout_msgs::msg::BaseState> base_;
  double rest_since_ = 0.0;       // robot time the base last stopped; +inf while it drives
  uint32_t arrived_goal_id_ = 0;  // the goal that stop ended
  std::vector<int> path_nodes_;   // the nodes the base stopped at, in order, from where it began
  int current_node_ = -1;
  uint32_t goal_id_ = 0;
  int goal_node_ = -1;
  std::optional<lookout_msgs::msg::PlannedView> current_view_;
  bool vision_lost_ = false;  // no subscriber to vision/look while a view waits
  std::size_t look_matches_ = 0;
  std::optional<SearchRecord> resumed_;  // until the search it holds is started again
  bool resuming_ = false;                // views searched before the restart are not searched again
  std::vector<SearchRecord::ViewPose> searched_views_;
  double robot_time_offset_ = 0.0;  // robot time before the restart  // vision/look's remote
                                    // readers ever matched, at the last look
  runtime::Clock::time_point waiting_since_;
  runtime::Clock::time_point started_;
  runtime::Clock::time_point last_request_sent_;
  runtime::Clock::time_point last_plan_request_;
  uint32_t views_done_ = 0;
  uint32_t images_ = 0;
  uint32_t zooms_ = 0;
  double robot_time_ = 0.0;
  std::string end_reason_;
  std::optional<std::string> ground_truth_;
  std::optional<nav_msgs::msg::OccupancyGrid> map_;
  std::optional<lookout_msgs::msg::NavGraph> graph_;

  std::shared_ptr<runtime::Publisher<lookout_msgs::msg::SearchRequest>> planner_pub_;
  std::shared_ptr<runtime::Publisher<lookout_msgs::msg::PlanUpdate>> update_pub_;
  std::shared_ptr<runtime::Publisher<lookout_msgs::msg::PlanRequest>> plan_request_pub_;
  std::shared_ptr<runtime::Publisher<lookout_msgs::msg::NavGoal>> goal_pub_;
  std::shared_ptr<runtime::Publisher<lookout_msgs::msg::LookRequest>> look_pub_;
  std::shared_ptr<runtime::Publisher<lookout_msgs::msg::SearchStatus>> status_pub_;
  std::shared_ptr<runtime::Publisher<lookout_msgs::msg::ObjectFound>> found_pub_;
  std::vector<std::shared_ptr<runtime::Executable>> subscriptions_;
  std::shared_ptr<runtime::Timer> tick_;
};

}  // namespace lookout::search
