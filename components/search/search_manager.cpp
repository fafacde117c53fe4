#include "components/search/search_manager.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>

#include "components/runtime/registry.hpp"
#include "components/runtime/time.hpp"
#include "components/search/conversions.hpp"
#include "components/search/object_catalogue.hpp"
#include "components/search/search_report.hpp"
#include "idl/names.hpp"
#include "idl/plan_mirror.hpp"

namespace lookout::search {
namespace {

using lookout_msgs::msg::SearchStatus;

std::string same(const std::string& s) {
  return s;
}

std::string number(int64_t n) {
  return std::to_string(n);
}

double wrap(double a) {
  return std::remainder(a, 2.0 * std::numbers::pi);
}

}  // namespace

SearchManager::SearchManager(const runtime::NodeOptions& o) : Node(o) {
  const std::string models = declare_parameter<std::string>(
      "objects_file", "", {"objects file: the objects the robot knows (to check requests)"});
  auto_start_ = declare_parameter<bool>("auto_start", true, {"search at start, without a request"});
  auto_objects_ = declare_parameter<std::vector<std::string>>(
      "objects", {}, {"objects the automatic search looks for (empty: all)"});
  for (int64_t r : declare_parameter<std::vector<int64_t>>(
           "rooms", {}, {"rooms the automatic search searches (empty: all)"})) {
    auto_rooms_.push_back(static_cast<int32_t>(r));
  }
  run_dir_ = declare_parameter<std::string>("run_dir", "", {"folder for results.json and map.png"});
  results_period_ = declare_parameter<double>(
      "results_period", 2.0,
      {"seconds between rewrites of results.json while nothing is found (a find is written at "
       "once); 0: after every view",
       0.0, 3600.0});
  if (declare_parameter<bool>(
          "resume", false,
          {"carry on the search of run_dir's results.json (lookout_container --resume RUN_DIR)"})) {
    if (run_dir_.empty()) reject_parameter("resume", "needs run_dir, the folder to resume");
    try {
      resumed_ = read_results_file(std::filesystem::path(run_dir_) / "results.json");
    } catch (const std::invalid_argument& e) {
      reject_parameter("resume", e.what());
    }
  }
  shutdown_when_done_ = declare_parameter<bool>("shutdown_when_done", false,
                                                {"stop the process when the search ends"});
  result_timeout_ = declare_parameter<double>(
      "view_timeout", 120.0, {"seconds to wait for vision's answer on a view", 0.1, 3600.0});
  goal_timeout_ = declare_parameter<double>(
      "goal_timeout", 60.0, {"seconds to wait for the base to arrive", 0.1, 3600.0});
  pan_limit_ =
      declare_parameter<double>("pan_limit_deg", 70.0,
                                {"camera pan beyond which the base turns instead", 0, 180}) *
      std::numbers::pi / 180.0;
  second_look_needs_evidence_ = declare_parameter<bool>(
      "second_look_needs_evidence", false,
      {"in a plan's later pass (planner.second_pass), look for an object only where a view "
       "searched before raised a hypothesis of it (vision's search/detections)"});
  if (declare_parameter<bool>("pose_refinement", true,
                              {"refine the pose estimate at each stop by matching a laser scan "
                               "against /map, and place found objects from it"})) {
    localizer_.emplace(localization::ScanMatchOptions{},
                       declare_parameter<double>("laser_mount_forward", 0.0,
                                                 {"metres the laser sits ahead of the base centre "
                                                  "(its frame faces forward)",
                                                  -2.0, 2.0}));
  }
  if (models.empty()) reject_parameter("objects_file", "is required");
  const auto known = vision::load_objects_file(models);
  for (const auto& k : known) {
    known_objects_.push_back(k.name);
    if (k.unique) unique_.insert(k.name);
  }
  if (auto_start_) select_objects(known, auto_objects_);  // fail early on typos

  planner_pub_ = create_publisher<lookout_msgs::msg::SearchRequest>("planner/request");
  update_pub_ = create_publisher<lookout_msgs::msg::PlanUpdate>("search/plan_update");
  goal_pub_ = create_publisher<lookout_msgs::msg::NavGoal>("base/goal");
  look_pub_ = create_publisher<lookout_msgs::msg::LookRequest>("vision/look");
  // Latched, so a dashboard that joins mid-search sees where it stands at once.
  status_pub_ = create_publisher<lookout_msgs::msg::SearchStatus>("search/status",
                                                                  runtime::QosProfile::latched());
  // Every find stays on the topic for a dashboard that joins late, up to the last 1000 (about
  // 4 MB of history): a container that serves search after search must not grow without bound
  // (the soak test's residual growth was this history, kept whole).
  runtime::QosProfile finds = runtime::QosProfile::latched();
  finds.history = runtime::History::kKeepLast;
  finds.depth = 1000;
  found_pub_ = create_publisher<lookout_msgs::msg::ObjectFound>("search/found", finds);

  subscriptions_.push_back(create_subscription<lookout_msgs::msg::SearchRequest>(
      "search/request", "default",
      [this](const lookout_msgs::msg::SearchRequest& r) { on_request(r); }));
  subscriptions_.push_back(create_subscription<lookout_msgs::msg::ViewPlan>(
      "search/plan", runtime::QosProfile::latched(),
      [this](const lookout_msgs::msg::ViewPlan& p) { on_plan(p); }));
  subscriptions_.push_back(create_subscription<lookout_msgs::msg::ViewPlanChanges>(
      "search/plan_changes", runtime::QosProfile::latched(64),
      [this](const lookout_msgs::msg::ViewPlanChanges& c) { on_plan_changes(c); }));
  plan_request_pub_ = create_publisher<lookout_msgs::msg::PlanRequest>("search/plan_request");
  subscriptions_.push_back(create_subscription<lookout_msgs::msg::BaseState>(
      "base/state", "default", [this](const lookout_msgs::msg::BaseState& s) { on_base(s); }));
  subscriptions_.push_back(create_subscription<lookout_msgs::msg::LookResult>(
      "vision/result", "default",
      [this](const lookout_msgs::msg::LookResult& r) { on_result(r); }));
  if (second_look_needs_evidence_) {
    subscriptions_.push_back(create_subscription<lookout_msgs::msg::Detections>(
        "search/detections", "sensor_data",
        [this](const lookout_msgs::msg::Detections& d) { on_detections(d); }));
  }
  // Reliable and volatile: it matches a coordinator's writer whether or not that one latches.
  runtime::QosProfile elsewhere = runtime::QosProfile::defaults();
  elsewhere.depth = 64;
  subscriptions_.push_back(create_subscription<lookout_msgs::msg::ObjectFound>(
      "search/found_elsewhere", elsewhere,
      [this](const lookout_msgs::msg::ObjectFound& f) { on_found_elsewhere(f); }));
  subscriptions_.push_back(create_subscription<std_msgs::msg::String>(
      "sim/ground_truth", runtime::QosProfile::latched(), [this](const std_msgs::msg::String& s) {
        std::lock_guard lock(mutex_);
        ground_truth_ = s.data;
      }));
  subscriptions_.push_back(create_subscription<nav_msgs::msg::OccupancyGrid>(
      "map", runtime::QosProfile::latched(), [this](const nav_msgs::msg::OccupancyGrid& m) {
        std::lock_guard lock(mutex_);
        map_ = m;
        if (!localizer_) return;
        try {
          localizer_->set_map(m);
        } catch (const std::invalid_argument& e) {
          logger().warn("scan matching keeps its last map: {}", e.what());
        }
      }));
  if (localizer_) {
    subscriptions_.push_back(create_subscription<sensor_msgs::msg::LaserScan>(
        "scan", "sensor_data", [this](const sensor_msgs::msg::LaserScan& s) {
          std::lock_guard lock(mutex_);
          localizer_->add_scan(s);
        }));
  }
  subscriptions_.push_back(create_subscription<lookout_msgs::msg::NavGraph>(
      "nav_graph", runtime::QosProfile::latched(), [this](const lookout_msgs::msg::NavGraph& g) {
        std::lock_guard lock(mutex_);
        graph_ = g;
      }));
  tick_ = create_timer(std::chrono::milliseconds(100), [this] { on_tick(); });
  started_ = runtime::Clock::now();
}

SearchManager::~SearchManager() {
  // Stopped mid-search (SIGINT): what was found is already in results.json, and the views
  // searched since the last write go there now; say so.
  if (results_dirty_) write_results();
  if (state_ != State::kIdle && state_ != State::kDone) {
    logger().warn("stopped during the search: {} object(s) found so far are in {}", found_.size(),
                  run_dir_.empty() ? "the log" : run_dir_ + "/results.json");
  }
}

double SearchManager::wall_time() const {
  return std::chrono::duration<double>(runtime::Clock::now() - started_).count();
}

void SearchManager::on_request(const lookout_msgs::msg::SearchRequest& request) {
  std::lock_guard lock(mutex_);
  // A client sends its request until it hears of it: the same request again changes nothing.
  if (state_ != State::kIdle && request.request_id == request_id_) return;
  // Refused: a FAILED status for that request; a running search goes on and its own status is
  // published again, so that the latched one stays the running search's.
  auto reject = [&](const std::string& why) {
    auto s = std::make_unique<SearchStatus>();
    s->request_id = request.request_id;
    s->state = SearchStatus::FAILED;
    s->message = "request " + std::to_string(request.request_id) + " rejected: " + why;
    logger().warn("{}", s->message);
    status_pub_->publish(std::move(s));
    if (state_ == State::kDone) {
      publish_status(end_reason_);
    } else if (state_ != State::kIdle) {
      publish_status("searching (request " + std::to_string(request_id_) + ")");
    }
  };
  if (state_ != State::kIdle && state_ != State::kDone) {
    return reject("a search is running (request " + std::to_string(request_id_) + ")");
  }
  for (const auto& name : request.objects) {
    if (std::find(known_objects_.begin(), known_objects_.end(), name) == known_objects_.end()) {
      return reject("unknown object '" + name + "'");
    }
  }
  start(request.request_id, request.objects, request.rooms, request.planner);
}

void SearchManager::start(uint32_t request_id, std::vector<std::string> objects,
                          std::vector<int32_t> rooms, std::string planner) {
  request_id_ = request_id;
  requested_ = objects.empty() ? known_objects_ : objects;
  sought_ = requested_;
  rooms_ = std::move(rooms);
  planner_ = std::move(planner);
  failed_ = false;
  plan_.reset(request_id_);
  awaiting_repair_ = false;
  done_views_.clear();
  skipped_views_.clear();
  completed_nodes_.clear();
  unreachable_nodes_.clear();
  path_nodes_.clear();
  if (current_node_ >= 0) {
    path_nodes_.push_back(current_node_);
  } else if (base_ && base_->node_id >= 0) {
    path_nodes_.push_back(base_->node_id);
  }
  found_.clear();
  found_elsewhere_.clear();
  searched_views_.clear();
  evidence_.clear();
  look_origin_.clear();
  resuming_ = false;
  robot_time_offset_ = robot_time_ = 0.0;
  views_done_ = images_ = zooms_ = 0;
  started_ = runtime::Clock::now();
  state_ = State::kPlanning;
  last_request_sent_ = runtime::Clock::time_point{};
  logger().info("search {} for {}{}", request_id_, joined(sought_, same),
                rooms_.empty() ? "" : " in room " + joined(rooms_, number));
  write_results();
  publish_status("planning");
}

void SearchManager::resume() {
  const SearchRecord r = *std::exchange(resumed_, std::nullopt);
  start(r.request_id, r.requested, r.rooms, r.planner);
  for (const auto& f : r.found) {
    found_.push_back(Found{f});
    found_pub_->publish(f);  // latched: what was found before the restart is on /search/found too
    if (unique_.count(f.object)) std::erase(sought_, f.object);
  }
  views_done_ = r.views_done;
  images_ = r.images;
  zooms_ = r.zooms;
  robot_time_offset_ = robot_time_ = r.robot_time_s;
  searched_views_ = r.searched_views;
  resuming_ = true;
  logger().info("resuming search {} from {}: {} found, {} views searched, {:.0f} s of robot time",
                request_id_, run_dir_, found_.size(), searched_views_.size(), robot_time_);
  write_results();
}

void SearchManager::skip_searched_views(bool first_plan) {
  std::vector<uint32_t> already;
  for (const auto& v : plan_.plan().views) {
    if (v.status != lookout_msgs::msg::PlannedView::PENDING || done_views_.count(v.view_id))
      continue;
    const bool searched =
        std::any_of(searched_views_.begin(), searched_views_.end(), [&](const auto& s) {
          return s.node == v.node_id && std::abs(s.pan - v.pan) < 1e-6 &&
                 std::abs(s.tilt - v.tilt) < 1e-6;
        });
    if (searched) {
      done_views_.insert(v.view_id);
      already.push_back(v.view_id);
    }
  }
  std::vector<std::string> found;
  if (first_plan) {
    for (const auto& f : found_) {
      if (unique_.count(f.msg.object)) found.push_back(f.msg.object);
    }
  }
  if (already.empty() && found.empty()) return;
  logger().info("resumed: {} planned view(s) already searched, {} object(s) already found",
                already.size(), found.size());
  auto u = std::make_unique<lookout_msgs::msg::PlanUpdate>();
  u->request_id = request_id_;
  u->found_objects = found;
  u->done_views = already;
  u->robot_node = current_node_;
  update_pub_->publish(std::move(u));
}

void SearchManager::on_plan(const lookout_msgs::msg::ViewPlan& plan) {
  std::lock_guard lock(mutex_);
  if (state_ == State::kIdle || state_ == State::kDone || plan.request_id != request_id_) return;
  if (!plan.error.empty()) return finish("the planner could not plan it: " + plan.error, true);
  const bool first = !plan_.has_plan();
  if (plan_.on_plan(plan) != idl::PlanMirror::Result::kApplied) return;
  awaiting_repair_ = false;  // a repair is a whole plan
  if (first) {
    std::size_t active = 0;
    std::set<int> nodes;
    for (const auto& v : plan.views) {
      if (v.status == lookout_msgs::msg::PlannedView::PENDING) {
        ++active;
        nodes.insert(v.node_id);
      }
    }
    logger().info("plan: {} views at {} nodes ({} of {} object-cell pairs uncovered)", active,
                  nodes.size(), plan.uncovered_pairs, plan.total_pairs);
  }
  if (resuming_) skip_searched_views(first);
  // Found by another robot before the planner knew the request: its views leave this plan too.
  if (first && !found_elsewhere_.empty()) send_plan_update(found_elsewhere_, {});
  if (state_ == State::kPlanning) advance();
}

void SearchManager::on_plan_changes(const lookout_msgs::msg::ViewPlanChanges& changes) {
  std::lock_guard lock(mutex_);
  if (state_ == State::kIdle || state_ == State::kDone || changes.request_id != request_id_) return;
  if (plan_.on_changes(changes) == idl::PlanMirror::Result::kGap) {
    logger().debug("plan revision {} missed (change {} -> {}): asking for the whole plan",
                   plan_.revision(), changes.base_revision, changes.revision);
  }
}

bool SearchManager::eligible(const lookout_msgs::msg::PlannedView& v) const {
  if (v.status != lookout_msgs::msg::PlannedView::PENDING) return false;
  if (done_views_.count(v.view_id) || skipped_views_.count(v.view_id)) return false;
  if (order_.returns ? std::count(unreachable_nodes_.begin(), unreachable_nodes_.end(), v.node_id)
                     : completed_nodes_.count(v.node_id) && v.node_id != current_node_)
    return false;
  for (std::size_t k = 0; k < v.objects.size(); ++k) {
    if (wanted(v, k)) return true;
  }
  return false;
}

bool SearchManager::wanted(const lookout_msgs::msg::PlannedView& v, std::size_t k) const {
  if (std::find(sought_.begin(), sought_.end(), v.objects[k]) == sought_.end()) return false;
  if (!second_look_needs_evidence_ || !order_.later_pass.count(v.view_id)) return true;
  return evidence_near(v, k);
}

std::optional<std::pair<double, double>> SearchManager::node_position(int node) const {
  if (!graph_) return std::nullopt;
  for (const auto& n : graph_->nodes) {
    if (n.id == node) return std::pair{n.x, n.y};
  }
  return std::nullopt;
}

bool SearchManager::evidence_near(const lookout_msgs::msg::PlannedView& v, std::size_t k) const {
  const double fov = plan_.has_plan() ? plan_.plan().horizontal_fov : 0.0;
  const auto at = node_position(v.node_id);
  // Without the camera or the node's place nothing can be ruled out: look.
  if (fov <= 0.0 || !at) return true;
  const auto it = evidence_.find(v.objects[k]);
  if (it == evidence_.end()) return false;
  planning::LookWedge look{at->first, at->second, v.pan, fov / 2.0};
  if (v.reach.size() == v.objects.size() && v.reach[k] > 0.0) look.range = v.reach[k];
  return std::any_of(it->second.begin(), it->second.end(),
                     [&](const auto& e) { return planning::looks_meet(e.second, look); });
}

void SearchManager::on_detections(const lookout_msgs::msg::Detections& d) {
  std::lock_guard lock(mutex_);
  if (state_ == State::kIdle || state_ == State::kDone || d.request_id != request_id_) return;
  const auto origin = look_origin_.find(d.view_id);
  const double fov = plan_.has_plan() ? plan_.plan().horizontal_fov : 0.0;
  if (origin == look_origin_.end() || fov <= 0.0) return;
  // The frame's own field of view: a zoomed frame points at its hypothesis.
  planning::LookWedge w = origin->second;
  w.pan = wrap(origin->second.pan + d.pan);
  w.half_fov = std::atan(std::tan(fov / 2.0) / std::max(1.0, d.zoom));
  for (const auto& h : d.hypotheses) {
    auto [e, added] = evidence_[h.object].try_emplace(d.view_id, w);
    if (!added && w.half_fov > e->second.half_fov) e->second = w;
  }
}

std::optional<lookout_msgs::msg::PlannedView> SearchManager::next_view() {
  if (!plan_.has_plan()) return std::nullopt;
  const auto& views = plan_.plan().views;
  if (order_.layout != plan_.layout()) {
    // A whole plan: its views by node, and cursors from the start.
    order_ = {};
    order_.layout = plan_.layout();
    // The plan returns to a node when its pending views come back to it after another node's
    // (done views of a repaired plan stay where they were).
    std::set<int> left;
    int last = -1;
    for (std::size_t i = 0; i < views.size(); ++i) {
      order_.at_node[views[i].node_id].push_back(i);
      if (views[i].status != lookout_msgs::msg::PlannedView::PENDING || views[i].node_id == last)
        continue;
      if (last >= 0) left.insert(last);
      last = views[i].node_id;
      if (left.count(last)) order_.returns = true;
    }
    // Every view from the first return on belongs to a later pass.
    if (order_.returns) {
      std::set<int> seen;
      bool later = false;
      last = -1;
      for (const auto& v : views) {
        if (v.status != lookout_msgs::msg::PlannedView::PENDING) continue;
        if (!later && v.node_id != last) {
          later = seen.count(v.node_id) > 0;
          seen.insert(v.node_id);
          last = v.node_id;
        }
        if (later) order_.later_pass.insert(v.view_id);
      }
    }
  }
  // A view passed over stays passed over (searched, skipped, at a node left behind, nothing
  // sought, done or dropped), so each cursor only moves on: amortized O(1) per view.
  auto next_at = [&](std::vector<std::size_t> const& at,
                     std::size_t& cursor) -> std::optional<std::size_t> {
    while (cursor < at.size() && !eligible(views[at[cursor]])) ++cursor;
    if (cursor < at.size()) return at[cursor];
    return std::nullopt;
  };
  // A plan that returns to nodes: its order, pass 1 before pass 2.
  if (order_.returns) {
    while (order_.cursor < views.size() && !eligible(views[order_.cursor])) ++order_.cursor;
    if (order_.cursor < views.size()) return views[order_.cursor];
    return std::nullopt;
  }
  // Finish this node before driving on.
  if (const auto here = order_.at_node.find(current_node_); here != order_.at_node.end()) {
    if (const auto i = next_at(here->second, order_.node_cursor[current_node_])) return views[*i];
  }
  while (order_.cursor < views.size() &&
         (!eligible(views[order_.cursor]) || views[order_.cursor].node_id == current_node_))
    ++order_.cursor;
  if (order_.cursor < views.size()) return views[order_.cursor];
  return std::nullopt;
}

void SearchManager::advance() {
  if (sought_.empty()) return finish("every object found");
  const auto v = next_view();
  if (!v) return finish("every planned view searched");
  if (v->node_id != current_node_) {
    if (current_node_ >= 0) completed_nodes_.insert(current_node_);
    drive_to(v->node_id, std::nullopt);
    return;
  }
  const double heading = base_ ? base_->pose.theta : 0.0;
  if (std::fabs(wrap(v->pan - heading)) > pan_limit_) {
    // Out of the head's comfortable range: turn the base on the spot to face the view.
    current_view_ = v;
    drive_to(v->node_id, v->pan);
    state_ = State::kTurning;
    return;
  }
  look(*v);
}

void SearchManager::drive_to(int node, std::optional<double> heading) {
  auto goal = std::make_unique<lookout_msgs::msg::NavGoal>();
  goal->header.frame_id = "map";
  goal->goal_id = ++goal_id_;
  rest_since_ = std::numeric_limits<double>::infinity();
  goal->node_id = node;
  if (heading) {
    // A pose goal at the node's position: the base only turns.
    goal->node_id = -1;
    goal->pose.x = base_ ? base_->pose.x : 0.0;
    goal->pose.y = base_ ? base_->pose.y : 0.0;
    goal->pose.theta = *heading;
  }
  goal_node_ = node;
  state_ = State::kDriving;
  waiting_since_ = runtime::Clock::now();
  if (!heading) {
    int room = -1;
    room = plan_.room_of_node(node);
    logger().info("room {}, driving to node {} ({} object(s) left)", room, node, sought_.size());
    publish_status("driving to node " + std::to_string(node));
  }
  goal_pub_->publish(std::move(goal));
}

void SearchManager::look(const lookout_msgs::msg::PlannedView& view) {
  auto req = std::make_unique<lookout_msgs::msg::LookRequest>();
  req->request_id = request_id_;
  req->view_id = view.view_id;
  const double heading = base_ ? base_->pose.theta : 0.0;
  req->pan = wrap(view.pan - heading);
  req->tilt = view.tilt;
  req->node_id = view.node_id;
  const bool bounded = view.reach.size() == view.objects.size();
  std::vector<std::string> no_evidence;  // sought, left out by the later pass
  for (std::size_t k = 0; k < view.objects.size(); ++k) {
    const auto& o = view.objects[k];
    if (!wanted(view, k)) {
      if (std::find(sought_.begin(), sought_.end(), o) != sought_.end()) no_evidence.push_back(o);
      continue;
    }
    req->objects.push_back(o);
    if (bounded) req->reach.push_back(view.reach[k]);
  }
  // Hypotheses of this view are placed from where the camera stands and the base faces now.
  const auto at = node_position(view.node_id);
  look_origin_[view.view_id] =
      planning::LookWedge{at ? at->first : (base_ ? base_->pose.x : 0.0),
                          at ? at->second : (base_ ? base_->pose.y : 0.0), heading, 0.0};
  current_view_ = view;
  state_ = State::kLooking;
  waiting_since_ = runtime::Clock::now();
  const std::string list = joined(req->objects, same);
  logger().info(
      "node {}, view {}: pan {:.0f} deg, tilt {:.0f} deg, looking for {}{}", view.node_id,
      view.view_id, view.pan * 180 / std::numbers::pi, view.tilt * 180 / std::numbers::pi, list,
      no_evidence.empty()
          ? ""
          : " (not for " + joined(no_evidence, same) + ": no hypothesis of it near this view)");
  publish_status("looking");
  look_matches_ = look_pub_->remote_subscriptions_ever();
  look_pub_->publish(std::move(req));
}

void SearchManager::on_base(const lookout_msgs::msg::BaseState& state) {
  std::lock_guard lock(mutex_);
  base_ = state;
  robot_time_ = std::max(robot_time_, state.robot_time);
  // Where the path driven begins, when the search started before the base's first state came.
  if (path_nodes_.empty() && state_ != State::kIdle && state.node_id >= 0)
    path_nodes_.push_back(state.node_id);
  if ((state_ != State::kDriving && state_ != State::kTurning) || state.goal_id != goal_id_) return;
  using B = lookout_msgs::msg::BaseState;
  if (state.status == B::ARRIVED && state.goal_id != arrived_goal_id_) {
    arrived_goal_id_ = state.goal_id;
    rest_since_ = runtime::to_seconds(state.header.stamp);
  }
  if (state.status == B::ARRIVED) {
    if (state_ == State::kTurning) {
      look(*current_view_);
      return;
    }
    current_node_ = goal_node_;
    path_nodes_.push_back(goal_node_);
    advance();
  } else if (state.status == B::FAILED) {
    if (state_ == State::kTurning) {
      // Cannot turn: look as far as the head allows.
      look(*current_view_);
      return;
    }
    node_unreachable(goal_node_, state.error.empty() ? "the base failed" : state.error);
  }
}

void SearchManager::node_unreachable(int node, const std::string& why) {
  logger().warn("node {} cannot be reached ({}): repairing the plan from other nodes", node, why);
  unreachable_nodes_.push_back(node);
  completed_nodes_.insert(node);
  auto u = std::make_unique<lookout_msgs::msg::PlanUpdate>();
  u->request_id = request_id_;
  u->unreachable_nodes = {node};
  u->robot_node = current_node_;
  awaiting_repair_ = true;
  state_ = State::kPlanning;
  waiting_since_ = runtime::Clock::now();
  update_pub_->publish(std::move(u));
}

void SearchManager::on_result(const lookout_msgs::msg::LookResult& result) {
  std::lock_guard lock(mutex_);
  if (state_ != State::kLooking || !current_view_ || result.view_id != current_view_->view_id ||
      result.request_id != request_id_) {
    return;
  }
  ++views_done_;
  images_ += result.images;
  zooms_ += result.zooms;
  robot_time_ =
      std::max(robot_time_, robot_time_offset_ + runtime::to_seconds(result.header.stamp));
  searched_views_.push_back({current_view_->node_id, current_view_->pan, current_view_->tilt});
  using L = lookout_msgs::msg::LookResult;
  if (result.status == L::COMPLETED) {
    done_views_.insert(result.view_id);
  } else {
    logger().warn("view {} skipped: {}", result.view_id, result.error);
    skipped_views_.insert(result.view_id);
  }
  std::vector<std::string> removed;
  const std::size_t found_before = found_.size();
  for (const auto& f : result.found) {
    auto it = std::find(sought_.begin(), sought_.end(), f.object);
    if (it == sought_.end()) continue;
    Found entry{f};
    std::string placed;
    if (base_) {
      entry.msg.robot_pose = base_->pose;
      if (localizer_) placed = place_from_refined_pose(entry.msg);
    }
    entry.msg.robot_time = robot_time_;
    found_.push_back(entry);
    logger().info("found '{}' at ({:.2f}, {:.2f}, {:.2f}) m, {:.2f} m away by {}{}", f.object,
                  entry.msg.position.x, entry.msg.position.y, entry.msg.position.z, f.distance,
                  idl::distance_method_name(f.distance_method), placed);
    found_pub_->publish(entry.msg);
    if (stop_seeking(f.object)) removed.push_back(f.object);
  }
  // A find is on disk at once; the views searched since the last write go with the next one
  // (write_results_soon): rewriting the whole record after every view made a search of
  // V views write O(V^2) bytes (issue 25: 54 ms per view at 100 rooms).
  if (found_.size() != found_before) {
    write_results();
  } else {
    write_results_soon();
  }
  if (!removed.empty() || result.status == L::COMPLETED) {
    send_plan_update(std::move(removed), result.status == L::COMPLETED
                                             ? std::vector<uint32_t>{result.view_id}
                                             : std::vector<uint32_t>{});
  }
  current_view_.reset();
  advance();
}

bool SearchManager::stop_seeking(const std::string& object) {
  if (!unique_.count(object)) return false;  // every instance is sought: it stays
  const auto it = std::find(sought_.begin(), sought_.end(), object);
  if (it == sought_.end()) return false;
  sought_.erase(it);
  return true;
}

void SearchManager::send_plan_update(std::vector<std::string> found_objects,
                                     std::vector<uint32_t> done_views) {
  auto u = std::make_unique<lookout_msgs::msg::PlanUpdate>();
  u->request_id = request_id_;
  u->found_objects = std::move(found_objects);
  u->done_views = std::move(done_views);
  u->robot_node = current_node_;
  update_pub_->publish(std::move(u));
}

void SearchManager::on_found_elsewhere(const lookout_msgs::msg::ObjectFound& f) {
  std::lock_guard lock(mutex_);
  const auto& p = f.position;
  if (f.object.empty() || !std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
    logger().warn("ignored a find from another robot on search/found_elsewhere: {}",
                  f.object.empty() ? "no object name"
                                   : "'" + f.object + "' at a position that is not finite");
    return;
  }
  if (state_ == State::kIdle || state_ == State::kDone) {
    logger().info("ignored '{}' found by another robot: no search is running", f.object);
    return;
  }
  if (std::find(requested_.begin(), requested_.end(), f.object) == requested_.end()) {
    logger().info("ignored '{}' found by another robot: search {} does not look for it", f.object,
                  request_id_);
    return;
  }
  // A repeat, or an object whose every instance is sought (it stays sought).
  if (!stop_seeking(f.object)) return;
  found_elsewhere_.push_back(f.object);
  logger().info(
      "'{}' found by another robot at ({:.2f}, {:.2f}) m: no longer sought here "
      "({} object(s) left)",
      f.object, p.x, p.y, sought_.size());
  // The same path as this robot's own finds: the planner drops its views.
  send_plan_update({f.object}, {});
  write_results_soon();
  // The last one: the search ends as when this robot finds it (a view in flight is not waited
  // for, nothing it could find is sought).
  if (sought_.empty()) return finish("every object found");
  publish_status("'" + f.object + "' found by another robot");
}

std::string SearchManager::place_from_refined_pose(lookout_msgs::msg::ObjectFound& found) {
  const localization::ScanMatch m = localizer_->refine(base_->pose, rest_since_);
  if (!m.accepted) {
    logger().debug("view {}: {}", found.view_id, m.describe());
    return " (pose estimate kept: " + m.reason + ")";
  }
  const localization::Pose2D estimate{base_->pose.x, base_->pose.y, base_->pose.theta};
  const Eigen::Vector3d p = localization::correct_point(
      {found.position.x, found.position.y, found.position.z}, estimate, m.pose);
  found.position.x = p.x();
  found.position.y = p.y();
  found.robot_pose.x = m.pose.x;
  found.robot_pose.y = m.pose.y;
  found.robot_pose.theta = m.pose.theta;
  logger().debug("view {}: {}", found.view_id, m.describe());
  return fmt::format(
      " (pose refined by the laser: {:.3f} m, {:.2f} deg)",
      std::hypot(m.pose.x - estimate.x, m.pose.y - estimate.y),
      std::remainder(m.pose.theta - estimate.theta, 2 * std::numbers::pi) * 180 / std::numbers::pi);
}

void SearchManager::on_tick() {
  std::lock_guard lock(mutex_);
  const auto now = runtime::Clock::now();
  if (results_dirty_) write_results_soon();
  if (state_ == State::kIdle && request_id_ == 0) {
    if (resumed_) {
      resume();
    } else if (auto_start_) {
      start(1, auto_objects_, auto_rooms_, "");
    }
  }
  const double waited = std::chrono::duration<double>(now - waiting_since_).count();
  // A change missed (a gap in the revisions): ask the planner for the whole plan until it comes.
  if (plan_.missing_revision() && state_ != State::kIdle && state_ != State::kDone &&
      now - last_plan_request_ > std::chrono::seconds(1)) {
    last_plan_request_ = now;
    lookout_msgs::msg::PlanRequest r;
    r.request_id = request_id_;
    r.revision = plan_.has_plan() ? plan_.revision() : 0;
    plan_request_pub_->publish(std::move(r));
  }
  switch (state_) {
    case State::kPlanning:
      // Ask (again) until the planner answers: over DDS it may not have been matched yet.
      if (!plan_.has_plan() || awaiting_repair_) {
        if (now - last_request_sent_ > std::chrono::seconds(1)) {
          last_request_sent_ = now;
          if (!plan_.has_plan()) {
            lookout_msgs::msg::SearchRequest r;
            r.request_id = request_id_;
            r.objects = requested_;
            r.rooms = rooms_;
            r.planner = planner_;
            planner_pub_->publish(std::move(r));
          }
        }
      } else {
        advance();
      }
      break;
    case State::kDriving:
    case State::kTurning:
      if (waited > goal_timeout_) {
        if (state_ == State::kTurning) {
          look(*current_view_);
        } else {
          node_unreachable(goal_node_, "no arrival within " + std::to_string(goal_timeout_) + " s");
        }
      }
      break;
    case State::kLooking:
      // A vision process that went away (killed, respawning) takes the view with it: wait for
      // one to subscribe again, then ask it the view again.
      if (look_pub_->subscription_count() == 0) {
        if (!vision_lost_) {
          logger().warn("vision is gone (nobody subscribes to '{}'): view {} waits for it",
                        look_pub_->topic_name(), current_view_->view_id);
          vision_lost_ = true;
        }
        waiting_since_ = now;
      } else if (vision_lost_ || look_pub_->remote_subscriptions_ever() > look_matches_) {
        // Back, or a new vision process matched before the lost one's lease ran out.
        vision_lost_ = false;
        logger().info("a vision process (re)joined: asking it view {} again",
                      current_view_->view_id);
        look(*current_view_);
      } else if (waited > result_timeout_) {
        logger().warn("view {} skipped: vision did not answer within {:.0f} s",
                      current_view_->view_id, result_timeout_);
        skipped_views_.insert(current_view_->view_id);
        ++views_done_;
        current_view_.reset();
        advance();
      }
      break;
    default:
      break;
  }
}

void SearchManager::finish(const std::string& why, bool failed) {
  state_ = State::kDone;
  failed_ = failed;
  end_reason_ = why;
  if (failed) {
    logger().warn("search {} failed: {}", request_id_, why);
  } else {
    logger().info("search {} done: {}", request_id_, why);
  }
  publish_status(why);
  write_results();
  write_map_png();
  print_summary();
  if (shutdown_when_done_) context()->shutdown();
}

void SearchManager::publish_status(const std::string& message) {
  auto s = std::make_unique<SearchStatus>();
  s->request_id = request_id_;
  switch (state_) {
    case State::kIdle:
      s->state = SearchStatus::IDLE;
      break;
    case State::kPlanning:
      s->state = SearchStatus::PLANNING;
      break;
    case State::kDriving:
    case State::kTurning:
      s->state = SearchStatus::MOVING;
      break;
    case State::kLooking:
      s->state = SearchStatus::LOOKING;
      break;
    case State::kDone:
      s->state = failed_ ? SearchStatus::FAILED : SearchStatus::DONE;
      break;
  }
  s->node_id = current_node_;
  if (current_view_) {
    s->view_id = current_view_->view_id;
    s->room_id = current_view_->room_id;
  } else if (plan_.has_plan()) {
    // Between views: the room of the node driven to, else of the node the robot is at.
    s->room_id = plan_.room_of_node(state_ == State::kDriving ? goal_node_ : current_node_);
  }
  s->views_done = views_done_;
  s->views_total = static_cast<uint32_t>(plan_.views_not_dropped());
  s->objects_left = sought_;
  for (const auto& f : found_) s->objects_found.push_back(f.msg.object);
  s->images_taken = images_;
  s->zooms = zooms_;
  s->robot_time = robot_time_;
  s->wall_time = wall_time();
  s->message = message;
  status_pub_->publish(std::move(s));
}

SearchRecord SearchManager::record() const {
  SearchRecord r;
  r.request_id = request_id_;
  r.state = state_ != State::kDone ? "running" : failed_ ? "failed" : "done";
  r.end_reason = end_reason_;
  r.requested = requested_;
  r.left = sought_;
  r.rooms = rooms_;
  r.views_done = views_done_;
  r.images = images_;
  r.zooms = zooms_;
  r.robot_time_s = robot_time_;
  r.wall_time_s = wall_time();
  r.skipped_views = skipped_views_;
  r.done_views = done_views_;
  r.unreachable_nodes = unreachable_nodes_;
  r.path_nodes = path_nodes_;
  r.searched_views = searched_views_;
  r.planner = planner_;
  for (const auto& f : found_) r.found.push_back(f.msg);
  r.plan = plan_.has_plan() ? &plan_.plan() : nullptr;
  r.map = map_ ? &*map_ : nullptr;
  r.graph = graph_ ? &*graph_ : nullptr;
  r.ground_truth = ground_truth_ ? &*ground_truth_ : nullptr;
  return r;
}

void SearchManager::write_results_soon() {
  results_dirty_ = true;
  // The record grows with the views searched (20 MB at 200,000 views): a period of at least ten
  // times the last write's keeps writing under a tenth of the search's wall time.
  const double period = std::max(results_period_, 10.0 * results_write_seconds_);
  if (std::chrono::duration<double>(runtime::Clock::now() - results_written_).count() >= period) {
    write_results();
  }
}

void SearchManager::write_results() {
  results_dirty_ = false;
  results_written_ = runtime::Clock::now();
  if (run_dir_.empty()) return;
  // A failed write keeps the previous file (and every object it lists); the next write retries.
  if (const std::string error = write_results_file(record(), run_dir_); !error.empty()) {
    logger().error("results.json not updated: {}", error);
  }
  results_write_seconds_ =
      std::chrono::duration<double>(runtime::Clock::now() - results_written_).count();
}

void SearchManager::write_map_png() const {
  if (!run_dir_.empty()) search::write_map_png(record(), run_dir_);
}

void SearchManager::print_summary() const {
  logger().info("summary:{}", summary(record()));
}

}  // namespace lookout::search

LOOKOUT_REGISTER_COMPONENT(lookout::search::SearchManager, "lookout::search::SearchManager",
                           "runs a search: plan, drive, look, report")
