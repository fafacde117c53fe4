// What the dashboard knows about the search, built from the messages it receives, and the JSON
// the page reads (GET /api/state, and each server-sent event). Pure logic: messages in, JSON
// out, no DDS, no HTTP; one mutex, so DDS callbacks, the frame encoder and HTTP threads may
// call it at once.
//
// Several robots (issue 27): the robots seen on /fleet/report, each with its base (from
// /<robot>/base/state) and path, its rooms (from /fleet/share) and what it found, live while its
// reports keep coming. With no fleet report the state is a single robot's, as before.
//
// A new search resets what belongs to the old one (found objects, views done, path): a new
// request id, a search that goes back to planning after it ended, or robot time that runs
// backwards (the search was restarted).
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "idl/plan_mirror.hpp"
#include "msg/all_types.hpp"

namespace lookout::dashboard {

// A camera frame as the page shows it: JPEG, re-encoded by the FrameEncoder.
struct EncodedFrame {
  uint64_t seq = 0;
  std::string stamp;  // "sec.nanosec" of the image header: pairs it with its detections
  uint32_t width = 0;
  uint32_t height = 0;
  std::shared_ptr<const std::string> jpeg;
};

// "sec.nanosec" (exact; JSON numbers would lose nanoseconds of a wall-clock stamp in JS).
std::string stamp_key(const builtin_interfaces::msg::Time& t);
const char* view_status_name(uint8_t status);

// The pieces of the page's JSON, one per message, for tests and for to_json().
nlohmann::json to_json(const lookout_msgs::msg::NavGraph& g);
nlohmann::json to_json(const lookout_msgs::msg::ObjectFound& f);
nlohmann::json to_json(const lookout_msgs::msg::Detections& d);
nlohmann::json to_json(const lookout_msgs::msg::SearchStatus& s);
nlohmann::json to_json(const lookout_msgs::msg::PtzState& p);
nlohmann::json to_json(const lookout_msgs::msg::BaseState& b);

class DashboardState {
 public:
  // Each on_* returns an empty string when the message was taken, otherwise why it was dropped.
  std::string on_map(const nav_msgs::msg::OccupancyGrid& m, std::shared_ptr<const std::string> png);
  std::string on_graph(const lookout_msgs::msg::NavGraph& g);
  std::string on_plan(const lookout_msgs::msg::ViewPlan& p);
  // The changes between whole plans (idl/plan_mirror.hpp); one missed shows in plan_request().
  std::string on_plan_changes(const lookout_msgs::msg::ViewPlanChanges& c);
  // When a plan revision was missed: the request for the whole plan to send the planner.
  std::optional<lookout_msgs::msg::PlanRequest> plan_request() const;
  std::string on_base(const lookout_msgs::msg::BaseState& b);
  std::string on_ptz(const lookout_msgs::msg::PtzState& p);
  std::string on_status(const lookout_msgs::msg::SearchStatus& s);
  std::string on_found(const lookout_msgs::msg::ObjectFound& f);
  std::string on_detections(const lookout_msgs::msg::Detections& d);
  void on_frame(EncodedFrame frame);
  // A robot of a fleet: its report (/fleet/report), the leader's share of rooms (/fleet/share)
  // and its base (/<robot>/base/state, for a robot already reported).
  std::string on_fleet_report(const lookout_msgs::msg::FleetReport& r);
  std::string on_fleet_share(const lookout_msgs::msg::FleetShare& s);
  std::string on_robot_base(const std::string& robot, const lookout_msgs::msg::BaseState& b);
  // The robots reported so far, in name order.
  std::vector<std::string> fleet_robots() const;
  // Seconds on a steady clock (robots are lost by it); tests set their own.
  void set_clock(std::function<double()> clock);

  nlohmann::json to_json() const;
  // Grows with every change the page could show.
  uint64_t version() const;
  std::shared_ptr<const std::string> map_png() const;
  EncodedFrame frame() const;

  static constexpr std::size_t kMaxPathPoints = 5000;
  static constexpr std::size_t kDetectionsKept = 16;
  // A robot not reported for this long is lost: the fleet ledger's heartbeat_timeout default
  // (planning/fleet.hpp).
  static constexpr double kRobotLostAfter = 5.0;

 private:
  void new_search_locked(uint32_t request_id);
  void changed_locked() { ++version_; }

  mutable std::mutex mutex_;
  uint64_t version_ = 0;
  uint64_t search_epoch_ = 0;

  std::optional<nav_msgs::msg::MapMetaData> map_info_;
  std::string map_frame_;
  uint64_t map_seq_ = 0;
  std::shared_ptr<const std::string> map_png_;
  std::optional<lookout_msgs::msg::NavGraph> graph_;
  // The plan with every view, done and dropped ones too, kept current from its changes.
  idl::PlanMirror plan_;
  std::optional<lookout_msgs::msg::BaseState> base_;
  std::optional<lookout_msgs::msg::PtzState> ptz_;
  std::optional<lookout_msgs::msg::SearchStatus> status_;
  std::optional<uint32_t> request_id_;
  std::set<uint32_t> done_views_;
  std::optional<uint32_t> looking_at_;
  std::vector<lookout_msgs::msg::ObjectFound> found_;
  std::deque<std::pair<double, double>> path_;
  std::deque<lookout_msgs::msg::Detections> detections_;  // newest last
  EncodedFrame frame_;
  struct FleetRobot {
    lookout_msgs::msg::FleetReport report;
    double heard = 0.0;  // clock_ seconds
    std::optional<lookout_msgs::msg::BaseState> base;
    std::deque<std::pair<double, double>> path;
  };
  std::map<std::string, FleetRobot> fleet_;
  std::optional<lookout_msgs::msg::FleetShare> share_;
  std::function<double()> clock_;
  std::map<std::string, uint64_t> received_;
  std::map<std::string, uint64_t> rejected_;
};

}  // namespace lookout::dashboard
