#include "dashboard/dashboard_state.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>

#include "common/camera.hpp"
#include "idl/names.hpp"
#include "idl/validation.hpp"

namespace lookout::dashboard {

namespace {

using nlohmann::json;
using namespace lookout_msgs::msg;

// JSON has no NaN or infinity: null says "not known".
json number(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

bool finite(double a, double b, double c = 0.0) {
  return std::isfinite(a) && std::isfinite(b) && std::isfinite(c);
}

json strings(const std::vector<std::string>& v) {
  json a = json::array();
  for (const auto& s : v) a.push_back(s);
  return a;
}

const char* step_name(uint8_t step) {
  switch (step) {
    case Detections::STEP_INITIAL:
      return "initial";
    case Detections::STEP_MIDDLE:
      return "middle";
    case Detections::STEP_FINAL:
      return "final";
  }
  return "unknown";
}

// The path drawn: a point every 5 cm, the last kMaxPathPoints.
void extend_path(std::deque<std::pair<double, double>>& path, const BaseState& b) {
  if (path.empty() ||
      std::hypot(path.back().first - b.pose.x, path.back().second - b.pose.y) >= 0.05) {
    path.emplace_back(b.pose.x, b.pose.y);
    if (path.size() > DashboardState::kMaxPathPoints) path.pop_front();
  }
}

json path_json(const std::deque<std::pair<double, double>>& path) {
  json a = json::array();
  for (const auto& [x, y] : path) a.push_back({x, y});
  return a;
}

// A robot's name is its namespace: a ROS name segment (a letter, then letters, digits, _).
bool robot_name(const std::string& name) {
  if (name.empty() || !std::isalpha(static_cast<unsigned char>(name[0]))) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
}

double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// One colour per robot, by its place in name order (the page draws it).
constexpr const char* kRobotColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                                         "#ff7f0e", "#17becf", "#e377c2", "#8c564b"};

}  // namespace

std::string stamp_key(const builtin_interfaces::msg::Time& t) {
  return std::to_string(t.sec) + "." + std::to_string(t.nanosec);
}

const char* view_status_name(uint8_t status) {
  switch (status) {
    case PlannedView::PENDING:
      return "pending";
    case PlannedView::DONE:
      return "done";
    case PlannedView::DROPPED:
      return "dropped";
  }
  return "unknown";
}

json to_json(const NavGraph& g) {
  json nodes = json::array();
  for (const auto& n : g.nodes) {
    nodes.push_back({{"id", n.id},
                     {"x", number(n.x)},
                     {"y", number(n.y)},
                     {"door", n.is_door},
                     {"room", n.room_id}});
  }
  json edges = json::array();
  for (const auto& e : g.edges) edges.push_back({e.source, e.target});
  return {{"nodes", nodes}, {"edges", edges}};
}

json to_json(const ObjectFound& f) {
  return {
      {"request_id", f.request_id},
      {"object", f.object},
      {"position", {number(f.position.x), number(f.position.y), number(f.position.z)}},
      {"distance", number(f.distance)},
      {"distance_method", idl::distance_method_name(f.distance_method)},
      {"matched_features", f.matched_features},
      {"training_features", f.training_features},
      {"pan", number(f.pan)},
      {"tilt", number(f.tilt)},
      {"zoom", number(f.zoom)},
      {"node", f.node_id},
      {"view", f.view_id},
      {"robot_pose", {number(f.robot_pose.x), number(f.robot_pose.y), number(f.robot_pose.theta)}},
      {"robot_time", number(f.robot_time)}};
}

json to_json(const Detections& d) {
  json hyps = json::array();
  for (const auto& h : d.hypotheses) {
    hyps.push_back({{"object", h.object},
                    {"x", h.x},
                    {"y", h.y},
                    {"width", h.width},
                    {"height", h.height},
                    {"score", number(h.score)},
                    {"distance", number(h.distance)},
                    {"distance_method", idl::distance_method_name(h.distance_method)}});
  }
  json windows = json::array();
  for (const auto& w : d.zoom_windows) {
    windows.push_back({{"objects", strings(w.objects)},
                       {"x", w.x},
                       {"y", w.y},
                       {"width", w.width},
                       {"height", w.height},
                       {"magnification", number(w.magnification)},
                       {"hypotheses", w.hypotheses}});
  }
  return {{"stamp", stamp_key(d.header.stamp)},
          {"request_id", d.request_id},
          {"view", d.view_id},
          {"step", step_name(d.step)},
          {"pan", number(d.pan)},
          {"tilt", number(d.tilt)},
          {"zoom", number(d.zoom)},
          {"hypotheses", hyps},
          {"zoom_windows", windows}};
}

json to_json(const SearchStatus& s) {
  return {{"request_id", s.request_id},
          {"state", idl::search_state_name(s.state)},
          {"room", s.room_id},
          {"node", s.node_id},
          {"view", s.view_id},
          {"views_done", s.views_done},
          {"views_total", s.views_total},
          {"objects_left", strings(s.objects_left)},
          {"objects_found", strings(s.objects_found)},
          {"images", s.images_taken},
          {"zooms", s.zooms},
          {"robot_time", number(s.robot_time)},
          {"wall_time", number(s.wall_time)},
          {"message", s.message}};
}

json to_json(const PtzState& p) {
  return {{"pan", number(p.pan)},
          {"tilt", number(p.tilt)},
          {"zoom", number(p.zoom)},
          {"settled", p.settled},
          {"horizontal_fov", number(p.horizontal_fov)},
          {"vertical_fov", number(p.vertical_fov)},
          // The planner's views are at the widest zoom: the field of view scaled back to it.
          {"widest_horizontal_fov",
           p.zoom > 0 && p.zoom_min > 0
               ? number(pinhole::fov_at_zoom(p.horizontal_fov, p.zoom_min / p.zoom))
               : json(nullptr)},
          {"error", p.error}};
}

json to_json(const BaseState& b) {
  static constexpr const char* kNames[] = {"idle", "moving", "arrived", "failed"};
  return {{"x", number(b.pose.x)},
          {"y", number(b.pose.y)},
          {"theta", number(b.pose.theta)},
          {"node", b.node_id},
          {"status", b.status < 4 ? kNames[b.status] : "unknown"},
          {"distance_travelled", number(b.distance_travelled)},
          {"robot_time", number(b.robot_time)},
          {"error", b.error}};
}

std::string DashboardState::on_map(const nav_msgs::msg::OccupancyGrid& m,
                                   std::shared_ptr<const std::string> png) {
  std::string why = idl::validate(m);
  if (why.empty() && !(m.info.resolution > 0 && std::isfinite(m.info.resolution))) {
    why = "the map's resolution is not a positive number";
  }
  if (why.empty() && !finite(m.info.origin.position.x, m.info.origin.position.y)) {
    why = "the map's origin is not finite";
  }
  std::lock_guard lock(mutex_);
  if (!why.empty()) {
    ++rejected_["map"];
    return why;
  }
  ++received_["map"];
  map_info_ = m.info;
  map_frame_ = m.header.frame_id;
  map_png_ = std::move(png);
  ++map_seq_;
  changed_locked();
  return {};
}

std::string DashboardState::on_graph(const NavGraph& g) {
  std::string why = idl::validate(g);
  for (const auto& n : g.nodes) {
    if (why.empty() && !finite(n.x, n.y)) why = "node " + std::to_string(n.id) + " is not finite";
  }
  std::lock_guard lock(mutex_);
  if (!why.empty()) {
    ++rejected_["nav_graph"];
    return why;
  }
  ++received_["nav_graph"];
  graph_ = g;
  changed_locked();
  return {};
}

std::string DashboardState::on_plan(const ViewPlan& p) {
  std::lock_guard lock(mutex_);
  for (const auto& v : p.views) {
    if (!finite(v.pan, v.tilt)) {
      ++rejected_["plan"];
      return "view " + std::to_string(v.view_id) + " has a pan or tilt that is not finite";
    }
  }
  ++received_["plan"];
  // One planner sends its revisions in order (reliable DDS), so an older revision of the same
  // request comes from another planner: the search was restarted.
  const bool restarted =
      plan_.has_plan() && plan_.request_id() == p.request_id && p.revision < plan_.revision();
  const bool other_request = request_id_ && *request_id_ != p.request_id &&
                             (!status_ || status_->request_id != p.request_id);
  if (restarted || other_request) new_search_locked(p.request_id);
  if (!request_id_) request_id_ = p.request_id;
  if (plan_.on_plan(p) == idl::PlanMirror::Result::kApplied) changed_locked();
  return {};
}

std::string DashboardState::on_plan_changes(const ViewPlanChanges& c) {
  std::lock_guard lock(mutex_);
  for (const auto& v : c.changed_views) {
    if (!finite(v.pan, v.tilt)) {
      ++rejected_["plan_changes"];
      return "view " + std::to_string(v.view_id) + " has a pan or tilt that is not finite";
    }
  }
  ++received_["plan_changes"];
  if (plan_.on_changes(c) == idl::PlanMirror::Result::kApplied) changed_locked();
  return {};
}

std::optional<PlanRequest> DashboardState::plan_request() const {
  std::lock_guard lock(mutex_);
  if (!plan_.missing_revision()) return std::nullopt;
  PlanRequest r;
  r.request_id = plan_.has_plan() ? plan_.request_id() : request_id_.value_or(0);
  r.revision = plan_.has_plan() ? plan_.revision() : 0;
  return r;
}

std::string DashboardState::on_base(const BaseState& b) {
  std::lock_guard lock(mutex_);
  if (!finite(b.pose.x, b.pose.y, b.pose.theta)) {
    ++rejected_["base_state"];
    return "the robot pose is not finite";
  }
  ++received_["base_state"];
  // Robot time is modeled from the simulator's start: going back means a new robot.
  if (base_ && b.robot_time + 1.0 < base_->robot_time) path_.clear();
  extend_path(path_, b);
  base_ = b;
  changed_locked();
  return {};
}

std::string DashboardState::on_ptz(const PtzState& p) {
  std::lock_guard lock(mutex_);
  if (!finite(p.pan, p.tilt, p.zoom)) {
    ++rejected_["ptz_state"];
    return "the PTZ state is not finite";
  }
  ++received_["ptz_state"];
  ptz_ = p;
  changed_locked();
  return {};
}

std::string DashboardState::on_status(const SearchStatus& s) {
  std::lock_guard lock(mutex_);
  if (s.state > SearchStatus::CANCELLED) {
    ++rejected_["status"];
    return "unknown search state " + std::to_string(s.state);
  }
  ++received_["status"];
  // A request that was rejected (unknown object, a search already running) leaves the running
  // search as it is: show its message, change nothing else.
  const bool rejected_request =
      s.state == SearchStatus::FAILED && status_ && s.request_id != status_->request_id;
  if (!rejected_request) {
    if (status_) {
      const bool other_request = s.request_id != status_->request_id;
      const bool restarted_after_end =
          s.state == SearchStatus::PLANNING &&
          (status_->state == SearchStatus::DONE || status_->state == SearchStatus::FAILED ||
           status_->state == SearchStatus::CANCELLED);
      const bool time_went_back = s.robot_time + 1.0 < status_->robot_time;
      if (other_request || restarted_after_end || time_went_back) new_search_locked(s.request_id);
    } else if (request_id_ && *request_id_ != s.request_id) {
      new_search_locked(s.request_id);
    }
    request_id_ = s.request_id;
    // A view is done once the search moves on from looking at it.
    if (looking_at_ && (s.state != SearchStatus::LOOKING || s.view_id != *looking_at_)) {
      done_views_.insert(*looking_at_);
      looking_at_.reset();
    }
    if (s.state == SearchStatus::LOOKING) looking_at_ = s.view_id;
    status_ = s;
  } else {
    status_->message = s.message;
  }
  changed_locked();
  return {};
}

std::string DashboardState::on_found(const ObjectFound& f) {
  std::lock_guard lock(mutex_);
  if (f.object.empty()) {
    ++rejected_["found"];
    return "a found object without a name";
  }
  if (!finite(f.position.x, f.position.y, f.position.z)) {
    ++rejected_["found"];
    return "'" + f.object + "' has a position that is not finite";
  }
  ++received_["found"];
  if (!request_id_) request_id_ = f.request_id;
  auto same = std::find_if(found_.begin(), found_.end(), [&](const ObjectFound& o) {
    return o.request_id == f.request_id && o.object == f.object;
  });
  if (same != found_.end()) {
    *same = f;
  } else {
    found_.push_back(f);
  }
  changed_locked();
  return {};
}

std::string DashboardState::on_detections(const Detections& d) {
  std::lock_guard lock(mutex_);
  ++received_["detections"];
  detections_.push_back(d);
  if (detections_.size() > kDetectionsKept) detections_.pop_front();
  changed_locked();
  return {};
}

void DashboardState::on_frame(EncodedFrame frame) {
  std::lock_guard lock(mutex_);
  ++received_["frame"];
  frame_ = std::move(frame);
  changed_locked();
}

std::string DashboardState::on_fleet_report(const FleetReport& r) {
  std::string why;
  if (!robot_name(r.robot)) {
    why = "robot name '" + r.robot + "' is not a namespace (a letter, then letters, digits, _)";
  } else if (!std::isfinite(r.robot_time)) {
    why = "robot '" + r.robot + "': its robot time is not finite";
  }
  for (const auto& f : r.found) {
    if (why.empty() && (f.object.empty() || !finite(f.position.x, f.position.y, f.position.z)))
      why = "robot '" + r.robot + "': a found object without a name or a finite position";
  }
  std::lock_guard lock(mutex_);
  if (!why.empty()) {
    ++rejected_["fleet_report"];
    return why;
  }
  ++received_["fleet_report"];
  FleetRobot& robot = fleet_[r.robot];
  robot.report = r;
  robot.heard = clock_ ? clock_() : steady_seconds();
  changed_locked();
  return {};
}

std::string DashboardState::on_fleet_share(const FleetShare& s) {
  std::lock_guard lock(mutex_);
  for (const auto& a : s.assignments) {
    if (!robot_name(a.robot)) {
      ++rejected_["fleet_share"];
      return "robot name '" + a.robot + "' is not a namespace";
    }
  }
  ++received_["fleet_share"];
  // A share of an older revision of the same search is old news.
  if (share_ && share_->request_id == s.request_id && s.revision < share_->revision) return {};
  share_ = s;
  changed_locked();
  return {};
}

std::string DashboardState::on_robot_base(const std::string& name, const BaseState& b) {
  std::lock_guard lock(mutex_);
  const auto robot = fleet_.find(name);
  if (robot == fleet_.end()) {
    ++rejected_["robot_base_state"];
    return "robot '" + name + "' has not reported on /fleet/report";
  }
  if (!finite(b.pose.x, b.pose.y, b.pose.theta)) {
    ++rejected_["robot_base_state"];
    return "robot '" + name + "': the pose is not finite";
  }
  ++received_["robot_base_state"];
  FleetRobot& r = robot->second;
  // Robot time going back: the robot was restarted, its path begins again.
  if (r.base && b.robot_time + 1.0 < r.base->robot_time) r.path.clear();
  extend_path(r.path, b);
  r.base = b;
  changed_locked();
  return {};
}

std::vector<std::string> DashboardState::fleet_robots() const {
  std::lock_guard lock(mutex_);
  std::vector<std::string> names;
  for (const auto& [name, robot] : fleet_) names.push_back(name);
  return names;
}

void DashboardState::set_clock(std::function<double()> clock) {
  std::lock_guard lock(mutex_);
  clock_ = std::move(clock);
}

void DashboardState::new_search_locked(uint32_t request_id) {
  ++search_epoch_;
  request_id_ = request_id;
  done_views_.clear();
  looking_at_.reset();
  found_.clear();
  path_.clear();
  if (base_) path_.emplace_back(base_->pose.x, base_->pose.y);
  detections_.clear();
  plan_.reset();
  // What the old search said is no yardstick for the new one.
  status_.reset();
}

nlohmann::json DashboardState::to_json() const {
  std::lock_guard lock(mutex_);
  json j;
  j["version"] = version_;
  j["search_epoch"] = search_epoch_;
  j["request_id"] = request_id_ ? json(*request_id_) : json(nullptr);
  if (map_info_) {
    j["map"] = {{"seq", map_seq_},
                {"frame_id", map_frame_},
                {"resolution", map_info_->resolution},
                {"width", map_info_->width},
                {"height", map_info_->height},
                {"origin", {map_info_->origin.position.x, map_info_->origin.position.y}},
                {"image", map_png_ ? "api/map.png" : ""}};
  } else {
    j["map"] = nullptr;
  }
  j["graph"] = graph_ ? dashboard::to_json(*graph_) : json(nullptr);
  if (plan_.has_plan()) {
    json views = json::array();
    std::size_t pending = 0, done = 0, dropped = 0;
    for (const auto& v : plan_.plan().views) {
      std::string state = view_status_name(v.status);
      if (looking_at_ && *looking_at_ == v.view_id) {
        state = "current";
      } else if (done_views_.count(v.view_id)) {
        state = "done";
      }
      pending += state == "pending" || state == "current";
      done += state == "done";
      dropped += state == "dropped";
      views.push_back({{"id", v.view_id},
                       {"node", v.node_id},
                       {"room", v.room_id},
                       {"pan", v.pan},
                       {"tilt", v.tilt},
                       {"objects", strings(v.objects)},
                       {"covered_pairs", v.covered_pairs},
                       {"state", state}});
    }
    const ViewPlan& plan = plan_.plan();
    j["plan"] = {{"request_id", plan.request_id},
                 {"revision", plan.revision},
                 {"planner", plan.planner},
                 {"total_pairs", plan.total_pairs},
                 {"uncovered_pairs", plan.uncovered_pairs},
                 {"views_pending", pending},
                 {"views_done", done},
                 {"views_dropped", dropped},
                 {"views", views}};
  } else {
    j["plan"] = nullptr;
  }
  j["robot"] = base_ ? dashboard::to_json(*base_) : json(nullptr);
  j["path"] = path_json(path_);
  j["ptz"] = ptz_ ? dashboard::to_json(*ptz_) : json(nullptr);
  j["status"] = status_ ? dashboard::to_json(*status_) : json(nullptr);
  json found = json::array();
  for (const auto& f : found_) {
    if (!request_id_ || f.request_id == *request_id_) found.push_back(dashboard::to_json(f));
  }
  j["found"] = found;
  if (frame_.jpeg) {
    j["frame"] = {{"seq", frame_.seq},
                  {"stamp", frame_.stamp},
                  {"width", frame_.width},
                  {"height", frame_.height},
                  {"image", "api/frame.jpg"}};
  } else {
    j["frame"] = nullptr;
  }
  // The newest detections, and those of the image on show (they are drawn over it).
  j["detections"] = detections_.empty() ? json(nullptr) : dashboard::to_json(detections_.back());
  j["frame_detections"] = nullptr;
  for (auto it = detections_.rbegin(); it != detections_.rend(); ++it) {
    if (frame_.jpeg && stamp_key(it->header.stamp) == frame_.stamp) {
      j["frame_detections"] = dashboard::to_json(*it);
      break;
    }
  }
  // The fleet, when robots report (null for a single robot).
  if (fleet_.empty()) {
    j["fleet"] = nullptr;
  } else {
    const double now = clock_ ? clock_() : steady_seconds();
    json robots = json::array();
    std::size_t index = 0;
    for (const auto& [name, r] : fleet_) {
      json rooms = json::array();
      if (share_) {
        for (const auto& a : share_->assignments) {
          if (a.robot == name) rooms = a.rooms;
        }
      }
      json found = json::array();
      for (const auto& f : r.report.found) found.push_back(dashboard::to_json(f));
      robots.push_back({{"name", name},
                        {"color", kRobotColours[index++ % std::size(kRobotColours)]},
                        {"state", now - r.heard <= kRobotLostAfter ? "live" : "lost"},
                        {"search_state", idl::search_state_name(r.report.state)},
                        {"request_id", r.report.request_id},
                        {"node", r.report.node_id},
                        {"robot_time", number(r.report.robot_time)},
                        {"searching", r.report.searching},
                        {"rooms", rooms},
                        {"rooms_done", r.report.rooms_done},
                        {"found", found},
                        {"base", r.base ? dashboard::to_json(*r.base) : json(nullptr)},
                        {"path", path_json(r.path)}});
    }
    j["fleet"] = {{"robots", robots},
                  {"leader", share_ ? json(share_->leader) : json(nullptr)},
                  {"revision", share_ ? json(share_->revision) : json(nullptr)},
                  {"unreachable_rooms", share_ ? json(share_->unreachable_rooms) : json::array()},
                  {"makespan", share_ ? number(share_->makespan) : json(nullptr)}};
  }
  j["received"] = received_;
  j["rejected"] = rejected_;
  return j;
}

uint64_t DashboardState::version() const {
  std::lock_guard lock(mutex_);
  return version_;
}

std::shared_ptr<const std::string> DashboardState::map_png() const {
  std::lock_guard lock(mutex_);
  return map_png_;
}

EncodedFrame DashboardState::frame() const {
  std::lock_guard lock(mutex_);
  return frame_;
}

}  // namespace lookout::dashboard
