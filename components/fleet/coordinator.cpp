#include "components/fleet/coordinator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <stdexcept>

#include "components/fleet/fleet_messages.hpp"
#include "components/runtime/registry.hpp"
#include "components/search/conversions.hpp"
#include "components/search/object_catalogue.hpp"
#include "idl/names.hpp"
#include "planning/room_allocation.hpp"

namespace lookout::fleet {
namespace {

using lookout_msgs::msg::FleetReport;
using lookout_msgs::msg::FleetShare;
using lookout_msgs::msg::ObjectFound;
using lookout_msgs::msg::SearchRequest;
using lookout_msgs::msg::SearchStatus;

// Times a room whose nodes its robot could not all reach goes back to the fleet before it counts
// as searched: a node held by another robot is refused only while it is held.
constexpr int kRoomGiveBacks = 2;

template <class T>
std::string joined(const std::vector<T>& items) {
  std::string out;
  for (const auto& i : items) {
    if (!out.empty()) out += ", ";
    if constexpr (std::is_same_v<T, std::string>) {
      out += i;
    } else {
      out += std::to_string(i);
    }
  }
  return out;
}

// Finds as they stay on /search/found: each once, the last 1000 for late readers (as the search
// manager's).
runtime::QosProfile finds_qos() {
  runtime::QosProfile q = runtime::QosProfile::latched();
  q.history = runtime::History::kKeepLast;
  q.depth = 1000;
  return q;
}

runtime::QosProfile keep_all_latched() {
  runtime::QosProfile q = runtime::QosProfile::latched();
  q.history = runtime::History::kKeepAll;
  return q;
}

}  // namespace

void CoordinatorOptions::validate() const {
  if (robot.empty()) throw std::invalid_argument("robot: the robot's name is empty");
  if (robot.find('/') != std::string::npos)
    throw std::invalid_argument("robot '" + robot + "': a name without '/'");
  if (!(heartbeat_period > 0.0) || !std::isfinite(heartbeat_period))
    throw std::invalid_argument("heartbeat_period must be positive");
  // A robot would be taken for lost between two of its own reports.
  if (!(fleet.heartbeat_timeout > heartbeat_period)) {
    throw std::invalid_argument("heartbeat_timeout (" + std::to_string(fleet.heartbeat_timeout) +
                                " s) must be longer than heartbeat_period (" +
                                std::to_string(heartbeat_period) + " s)");
  }
  if (objects_file.empty()) throw std::invalid_argument("objects_file is required");
}

struct Coordinator::Search {
  SearchRequest request;
  std::vector<std::string> requested;  // the request's objects, or every known one
  double started = 0.0;                // now() at the request
  double base_time_at_start = 0.0;     // the robot's modeled time then
  std::string failed;                  // why the fleet cannot search (a plan error)

  // The room costs, from its own planner's plan of every requested room.
  uint32_t plan_id = 0;
  double plan_asked = -1e9;
  std::shared_ptr<const planning::GraphIndex> graph;
  std::set<int> rooms;
  std::unique_ptr<planning::FleetLedger> ledger;
  double ready_at = 0.0;

  // Its own robot.
  std::optional<int> searching;
  uint32_t room_request = 0;
  std::set<uint32_t> room_requests;  // every one of this search
  std::vector<std::string> room_objects;
  bool room_heard = false;  // its search manager answered the room's request
  // Nodes of the room in progress its base could not reach (its search manager's plan updates):
  // another robot's reservation can refuse a node for a while (drivers/sim/reservations.hpp), and
  // a room ended so was not searched through.
  std::set<int> room_unreachable;
  std::map<int, int> rooms_given_back;  // room -> times given back to the fleet
  double room_asked = -1e9;
  uint8_t state = SearchStatus::IDLE;
  std::vector<int> rooms_done;
  std::vector<ObjectFound> own_finds;
  bool own_changed = true;
  double last_report = -1e9;
  // Its views searched and planned and its images: the rooms it finished, then the room in
  // progress (as its search manager's status says).
  uint32_t views_done = 0, views_total = 0, images_taken = 0;
  uint32_t room_views_done = 0, room_views_total = 0, room_images = 0;
  // Joined while running without it (it came back): the leader's latest share then, to know
  // which rooms the fleet finished (its own before it went are in no report any more).
  bool joining = false;
  std::optional<FleetShare> joined_share;
  std::map<std::string, int> joined_searching;

  // The fleet.
  std::map<std::string, ObjectFound> finds;    // by find_key, every robot's
  std::map<std::string, std::string> finder;   // find_key -> robot
  std::set<std::string> forwarded;             // to its manager, during the room in progress
  std::set<std::string> published;             // on /search/found, by any leader
  std::map<std::string, FleetReport> reports;  // the others', the last of each
  std::map<std::string, FleetShare> shares;    // the latest of each leader
  uint32_t revision = 0;                       // the largest seen
  std::vector<std::string> live;
  bool changed = true;  // since the last share
  bool leading = false;
  bool finished = false;
  std::string end_reason;
  std::string last_status;
  double status_at = -1e9;
  double invited_at = -1e9;  // the request sent again to a robot that came back
};

Coordinator::Coordinator(const runtime::NodeOptions& o) : Node(o) {
  std::string ns = get_namespace();
  while (!ns.empty() && ns.front() == '/') ns.erase(ns.begin());
  options_.robot = declare_parameter<std::string>(
      "robot", ns, {"the robot's name in the fleet (default: its namespace without the slash)"});
  options_.heartbeat_period = declare_parameter<double>(
      "heartbeat_period", options_.heartbeat_period,
      {"seconds between the robot's reports on /fleet/report", 0.01, 60.0});
  options_.fleet.heartbeat_timeout = declare_parameter<double>(
      "heartbeat_timeout", options_.fleet.heartbeat_timeout,
      {"seconds without a report after which a robot is lost and its rooms go to the others", 0.02,
       3600.0});
  options_.fleet.allocation.rule = planning::parse_allocation_rule(declare_parameter<std::string>(
      "allocation", planning::to_string(options_.fleet.allocation.rule),
      {"how the leader shares out the rooms: auction (sequential, minimax) or greedy (nearest "
       "room to the robot free first)",
       {"auction", "greedy"}}));
  options_.objects_file = declare_parameter<std::string>(
      "objects_file", "", {"objects file: the objects the robot knows (docs/objects_format.md)"});
  options_.planner = declare_parameter<std::string>(
      "planner", "",
      {"planner for the room costs and the rooms' searches; empty: the request's, else the "
       "planner's own"});
  try {
    if (get_namespace() == "/") {
      throw std::invalid_argument(
          "runs in its robot's namespace (/robot1): in '/' its search manager's search/status "
          "would be the fleet's /search/status");
    }
    options_.validate();
  } catch (const std::invalid_argument& e) {
    throw runtime::ParameterError(o.where.str() + ": component '" + name() + "': " + e.what());
  }
  catalogue_ = vision::load_objects_file(options_.objects_file);
  for (const auto& k : catalogue_) {
    if (k.unique) unique_.insert(k.name);
  }
  started_ = runtime::Clock::now();
  id_counter_ = static_cast<uint32_t>(std::chrono::system_clock::now().time_since_epoch() /
                                      std::chrono::microseconds(1));

  report_pub_ = create_publisher<FleetReport>("/fleet/report");
  share_pub_ = create_publisher<FleetShare>("/fleet/share", runtime::QosProfile::latched());
  status_pub_ = create_publisher<SearchStatus>("/search/status", runtime::QosProfile::latched());
  found_pub_ = create_publisher<ObjectFound>("/search/found", finds_qos());
  room_pub_ = create_publisher<SearchRequest>("search/request");
  // Reliable and volatile, as its search manager reads it.
  runtime::QosProfile elsewhere = runtime::QosProfile::defaults();
  elsewhere.depth = 64;
  elsewhere_pub_ = create_publisher<ObjectFound>("search/found_elsewhere", elsewhere);
  planner_pub_ = create_publisher<SearchRequest>("planner/request");
  invite_pub_ = create_publisher<SearchRequest>("/search/request");

  subscriptions_.push_back(create_subscription<SearchRequest>(
      "/search/request", "default", [this](const SearchRequest& r) { on_request(r); }));
  subscriptions_.push_back(
      create_subscription<FleetReport>("/fleet/report", runtime::QosProfile::defaults(),
                                       [this](const FleetReport& r) { on_report(r); }));
  subscriptions_.push_back(
      create_subscription<FleetShare>("/fleet/share", runtime::QosProfile::latched(),
                                      [this](const FleetShare& s) { on_share(s); }));
  subscriptions_.push_back(create_subscription<ObjectFound>(
      "/search/found", keep_all_latched(), [this](const ObjectFound& f) { on_fleet_found(f); }));
  subscriptions_.push_back(
      create_subscription<SearchStatus>("search/status", runtime::QosProfile::latched(),
                                        [this](const SearchStatus& s) { on_status(s); }));
  subscriptions_.push_back(create_subscription<ObjectFound>(
      "search/found", keep_all_latched(), [this](const ObjectFound& f) { on_found(f); }));
  subscriptions_.push_back(create_subscription<lookout_msgs::msg::PlanUpdate>(
      "search/plan_update", "default", [this](const lookout_msgs::msg::PlanUpdate& u) {
        std::lock_guard lock(mutex_);
        if (!search_ || !search_->searching || u.request_id != search_->room_request) return;
        search_->room_unreachable.insert(u.unreachable_nodes.begin(), u.unreachable_nodes.end());
      }));
  subscriptions_.push_back(create_subscription<lookout_msgs::msg::ViewPlan>(
      "search/plan", runtime::QosProfile::latched(),
      [this](const lookout_msgs::msg::ViewPlan& p) { on_plan(p); }));
  subscriptions_.push_back(create_subscription<lookout_msgs::msg::NavGraph>(
      "nav_graph", runtime::QosProfile::latched(), [this](const lookout_msgs::msg::NavGraph& g) {
        std::lock_guard lock(mutex_);
        try {
          planning::NavigationGraph graph = search::to_planning_graph(g);
          planning::validate(graph, {});
          graph_ = std::make_shared<const planning::GraphIndex>(graph);
        } catch (const std::invalid_argument& e) {
          logger().error("nav_graph: {}; waiting for another graph", e.what());
        }
      }));
  subscriptions_.push_back(create_subscription<lookout_msgs::msg::BaseState>(
      "base/state", "default", [this](const lookout_msgs::msg::BaseState& s) {
        std::lock_guard lock(mutex_);
        if (s.node_id >= 0) node_id_ = s.node_id;
        base_time_ = std::max(base_time_, s.robot_time);
      }));
  tick_ = create_timer(std::chrono::milliseconds(100), [this] { on_tick(); });
  logger().info("robot '{}' in the fleet: reports every {:.1f} s, lost after {:.1f} s, rooms by {}",
                options_.robot, options_.heartbeat_period, options_.fleet.heartbeat_timeout,
                planning::to_string(options_.fleet.allocation.rule));
}

double Coordinator::now() const {
  return std::chrono::duration<double>(runtime::Clock::now() - started_).count();
}

uint32_t Coordinator::next_id() {
  // Never 0 or 1 (a search manager's own automatic search).
  do ++id_counter_;
  while (id_counter_ < 2);
  return id_counter_;
}

void Coordinator::on_request(const SearchRequest& r) {
  std::lock_guard lock(mutex_);
  // `lookout search` sends its request until it hears of it.
  if (search_ && search_->request.request_id == r.request_id) return;
  auto refuse = [&](const std::string& why) {
    SearchStatus s;
    s.request_id = r.request_id;
    s.state = SearchStatus::FAILED;
    s.message = "request " + std::to_string(r.request_id) + " rejected: " + why;
    logger().warn("{}", s.message);
    status_pub_->publish(std::move(s));
  };
  if (search_ && !search_->finished && search_->failed.empty()) {
    // Only the leader answers, so a refusal is said once.
    if (search_->ledger && search_->ledger->leads(now()))
      refuse("fleet search " + std::to_string(search_->request.request_id) + " is running");
    return;
  }
  std::vector<std::string> requested;
  try {
    for (const auto& k : search::select_objects(catalogue_, r.objects)) requested.push_back(k.name);
  } catch (const std::exception& e) {
    return refuse(e.what());
  }
  search_ = std::make_unique<Search>();
  search_->request = r;
  search_->requested = requested;
  search_->started = now();
  search_->base_time_at_start = base_time_;
  search_->plan_id = next_id();
  const auto running = running_.find(r.request_id);
  if (running != running_.end()) {
    // It came back (a new container) into a search that ran without it: its modeled time goes
    // on from the fleet's, so that neither the share nor the makespan count it as free earlier.
    search_->base_time_at_start = base_time_ - running->second.robot_time;
    search_->joining = true;
    search_->joined_share = running->second.share;
    search_->joined_searching = running->second.searching;
    // What the fleet found, its own finds from before it went included (in no report any more).
    for (const ObjectFound& f : running->second.published) {
      const std::string key = find_key(f);
      search_->finds.emplace(key, f);
      search_->finder.emplace(key, "the fleet");
      search_->published.insert(key);
    }
    logger().info(
        "fleet search {} for {} runs without this robot (the fleet's robot time {:.0f} s): "
        "joining it; asking the planner for the rooms' costs",
        r.request_id, joined(requested), running->second.robot_time);
  } else {
    logger().info("fleet search {} for {}{}: asking the planner for the rooms' costs", r.request_id,
                  joined(requested), r.rooms.empty() ? "" : " in rooms " + joined(r.rooms));
    publish_fleet_status("planning the rooms' costs (robot " + options_.robot + ")");
  }
  running_.clear();
}

void Coordinator::on_plan(const lookout_msgs::msg::ViewPlan& plan) {
  std::lock_guard lock(mutex_);
  if (!search_ || search_->ledger || plan.request_id != search_->plan_id || !graph_) return;
  Search& s = *search_;
  try {
    if (!plan.error.empty()) throw std::invalid_argument(plan.error);
    s.graph = graph_;
    std::vector<planning::RoomJob> jobs = planning::room_jobs(to_view_plan(plan), *s.graph);
    std::string costs;
    for (const auto& j : jobs) {
      s.rooms.insert(j.room);
      costs += (costs.empty() ? "" : ", ") + std::to_string(j.room) + ": " +
               std::to_string(std::lround(j.search_seconds)) + " s";
    }
    s.ledger = std::make_unique<planning::FleetLedger>(options_.robot, *s.graph, std::move(jobs),
                                                       options_.fleet);
    logger().info("fleet search {}: {} rooms to share (modeled search time {})",
                  s.request.request_id, s.rooms.size(), costs);
    if (s.joined_share) {
      // Rooms in none of the leader's share, not unreachable and searched by nobody: finished.
      std::set<int> done = s.rooms;
      for (const auto& a : s.joined_share->assignments)
        for (int room : a.rooms) done.erase(room);
      for (int room : s.joined_share->unreachable_rooms) done.erase(room);
      for (const auto& [robot, room] : s.joined_searching) done.erase(room);
      s.ledger->add_done({done.begin(), done.end()});
      logger().info("fleet search {}: the fleet already finished rooms {}", s.request.request_id,
                    joined(std::vector<int>(done.begin(), done.end())));
    }
  } catch (const std::invalid_argument& e) {
    s.failed = "the rooms cannot be planned: " + std::string(e.what());
    s.ledger.reset();
    logger().error("fleet search {}: {}", s.request.request_id, s.failed);
    publish_fleet_status(s.failed);
    return;
  }
  s.ready_at = now();
  report();
}

void Coordinator::on_report(const FleetReport& r) {
  std::lock_guard lock(mutex_);
  if (r.robot == options_.robot) return;
  if (!search_) {
    if (r.request_id == 0) return;  // another robot with no search
    Running& running = running_[r.request_id];
    if (std::isfinite(r.robot_time))
      running.robot_time = std::max(running.robot_time, r.robot_time);
    if (r.searching >= 0) {
      running.searching[r.robot] = r.searching;
    } else {
      running.searching.erase(r.robot);
    }
    return;
  }
  if (!search_->ledger) return;
  Search& s = *search_;
  if (r.request_id != s.request.request_id) {
    const double t = now();
    const std::vector<std::string> live = s.ledger->live(t);
    if (r.request_id == 0 && !s.finished && s.ledger->leads(t) &&
        std::find(live.begin(), live.end(), r.robot) == live.end() &&
        t - s.invited_at >= options_.heartbeat_period) {
      // A robot with no search reports (it came back in a new container): it joins the running
      // search as if it had heard the request (every coordinator ignores a request it has).
      // Only once it is lost, so that the share it joins with has given its room in progress
      // to the others (the robot that came back cannot know that room).
      logger().info("robot '{}' reports with no search: sending it fleet search {}", r.robot,
                    s.request.request_id);
      invite_pub_->publish(s.request);
      s.invited_at = t;
      return;
    }
    logger().debug("/fleet/report of '{}': request {}, not {}; ignored", r.robot, r.request_id,
                   s.request.request_id);
    return;
  }
  try {
    s.ledger->heard(to_robot_report(r, *s.graph), now());
  } catch (const std::invalid_argument& e) {
    logger().warn("/fleet/report: {}; ignored", e.what());
    return;
  }
  const auto before = s.reports.find(r.robot);
  if (before == s.reports.end() || before->second.searching != r.searching ||
      before->second.rooms_done != r.rooms_done || before->second.found.size() != r.found.size()) {
    s.changed = true;
  }
  s.reports[r.robot] = r;
  for (const auto& f : r.found) record_find(f, r.robot);
}

void Coordinator::record_find(const ObjectFound& f, const std::string& robot) {
  Search& s = *search_;
  const std::string key = find_key(f);
  if (s.finds.count(key)) return;
  ObjectFound fleet = f;
  fleet.request_id = s.request.request_id;
  s.finds.emplace(key, fleet);
  s.finder.emplace(key, robot);
  s.changed = true;
  logger().info("'{}' found by {} at ({:.2f}, {:.2f}) m", f.object,
                robot == options_.robot ? "this robot" : robot, f.position.x, f.position.y);
  if (robot != options_.robot) forward(key);
}

void Coordinator::forward(const std::string& key) {
  Search& s = *search_;
  // Between rooms nothing is forwarded: the next room's request leaves the object out.
  if (!s.searching || !s.room_heard || s.forwarded.count(key)) return;
  ObjectFound f = s.finds.at(key);
  if (std::find(s.room_objects.begin(), s.room_objects.end(), f.object) == s.room_objects.end())
    return;
  s.forwarded.insert(key);
  f.request_id = s.room_request;
  elsewhere_pub_->publish(std::move(f));
}

void Coordinator::on_share(const FleetShare& share) {
  std::lock_guard lock(mutex_);
  if (!search_) {
    auto& held = running_[share.request_id].share;
    if (!held || share.revision > held->revision) held = share;
    return;
  }
  if (share.request_id != search_->request.request_id) return;
  if (!search_->ledger) {
    // Joining: the latest share until its plan, to know where the fleet stands.
    auto& held = search_->joined_share;
    if (search_->joining && (!held || share.revision > held->revision)) held = share;
    return;
  }
  Search& s = *search_;
  try {
    check_share(share, s.rooms);
  } catch (const std::invalid_argument& e) {
    logger().warn("/fleet/share of leader '{}', revision {}: {}; ignored", share.leader,
                  share.revision, e.what());
    return;
  }
  s.revision = std::max(s.revision, share.revision);
  const auto held = s.shares.find(share.leader);
  if (held == s.shares.end() || share.revision > held->second.revision)
    s.shares[share.leader] = share;
}

void Coordinator::on_status(const SearchStatus& status) {
  std::lock_guard lock(mutex_);
  if (!search_ || !search_->searching || status.request_id != search_->room_request) return;
  Search& s = *search_;
  const int room = *s.searching;
  if (status.state == SearchStatus::FAILED &&
      status.message.find("a search is running") != std::string::npos) {
    // Its manager is busy with something else: ask again.
    s.room_heard = false;
    return;
  }
  if (!s.room_heard) {
    s.room_heard = true;
    // What others found since the room's request was made.
    for (const auto& [key, robot] : s.finder) {
      if (robot != options_.robot) forward(key);
    }
  }
  if (status.state != s.state) s.own_changed = true;
  s.state = status.state;
  s.room_views_done = status.views_done;
  s.room_views_total = status.views_total;
  s.room_images = status.images_taken;
  if (status.state < SearchStatus::DONE) return;
  s.views_done += s.room_views_done;
  s.views_total += s.room_views_total;
  s.images_taken += s.room_images;
  s.room_views_done = s.room_views_total = s.room_images = 0;
  const bool blocked = status.state == SearchStatus::DONE && !s.room_unreachable.empty() &&
                       status.message != "every object found";
  if (blocked && s.rooms_given_back[room] < kRoomGiveBacks) {
    // Not searched through: the room goes back to the fleet (in no report's rooms done), and
    // the leader's next share gives it out again, its objects still sought there.
    ++s.rooms_given_back[room];
    logger().warn(
        "room {} ended with {} of its nodes unreachable ({}): given back to the fleet to search "
        "again ({} of {})",
        room, s.room_unreachable.size(), status.message, s.rooms_given_back[room], kRoomGiveBacks);
    s.room_unreachable.clear();
    s.searching.reset();
    s.state = SearchStatus::IDLE;
    s.own_changed = true;
    s.changed = true;
    return;
  }
  if (status.state == SearchStatus::DONE) {
    logger().info("room {} searched: {}", room, status.message);
  } else {
    logger().warn("room {} ended without being searched through ({}): {}", room,
                  idl::search_state_name(status.state), status.message);
  }
  s.rooms_done.push_back(room);
  s.searching.reset();
  s.state = SearchStatus::IDLE;
  s.own_changed = true;
  s.changed = true;
}

void Coordinator::on_found(const ObjectFound& f) {
  std::lock_guard lock(mutex_);
  if (!search_ || !search_->room_requests.count(f.request_id)) return;
  Search& s = *search_;
  const std::string key = find_key(f);
  if (s.finds.count(key)) return;
  record_find(f, options_.robot);
  s.own_finds.push_back(s.finds.at(key));
  s.own_changed = true;
}

void Coordinator::on_fleet_found(const ObjectFound& f) {
  std::lock_guard lock(mutex_);
  if (!search_) {
    auto& published = running_[f.request_id].published;
    const std::string key = find_key(f);
    if (std::none_of(published.begin(), published.end(),
                     [&](const ObjectFound& p) { return find_key(p) == key; }))
      published.push_back(f);
    return;
  }
  if (f.request_id == search_->request.request_id) search_->published.insert(find_key(f));
}

void Coordinator::report() {
  Search& s = *search_;
  if (!s.graph->contains(node_id_)) return;  // until the base says where it stands
  FleetReport m;
  m.robot = options_.robot;
  m.request_id = s.request.request_id;
  m.node_id = node_id_;
  m.robot_time = std::max(0.0, base_time_ - s.base_time_at_start);
  m.searching = s.searching ? *s.searching : -1;
  m.rooms_done = s.rooms_done;
  m.found = s.own_finds;
  m.state = s.state;
  m.views_done = s.views_done + s.room_views_done;
  m.views_total = s.views_total + s.room_views_total;
  m.images_taken = s.images_taken + s.room_images;
  const double t = now();
  try {
    s.ledger->heard(to_robot_report(m, *s.graph), t);
  } catch (const std::invalid_argument& e) {
    logger().error("its own report: {}", e.what());
    return;
  }
  report_pub_->publish(std::move(m));
  s.last_report = t;
  s.own_changed = false;
}

std::set<std::string> Coordinator::found_names() const {
  std::set<std::string> names =
      search_->ledger ? search_->ledger->found() : std::set<std::string>{};
  for (const auto& [key, f] : search_->finds) names.insert(f.object);
  return names;
}

std::vector<std::string> Coordinator::objects_left() const {
  return fleet::objects_left(search_->requested, unique_, found_names());
}

double Coordinator::makespan() const {
  const Search& s = *search_;
  double m = std::max(0.0, base_time_ - s.base_time_at_start);
  for (const auto& [robot, r] : s.reports) m = std::max(m, r.robot_time);
  return m;
}

bool Coordinator::fleet_finished() const {
  const Search& s = *search_;
  const double t = now();
  if (!objects_left().empty()) return s.ledger->finished(t);
  // Every object found: the fleet ends when no live robot is still in a room.
  if (s.searching) return false;
  for (const std::string& robot : s.ledger->live(t)) {
    const auto r = s.reports.find(robot);
    if (r != s.reports.end() && r->second.searching >= 0 &&
        std::find(r->second.rooms_done.begin(), r->second.rooms_done.end(), r->second.searching) ==
            r->second.rooms_done.end())
      return false;
  }
  return true;
}

void Coordinator::take_next_room() {
  Search& s = *search_;
  const double t = now();
  if (!s.graph->contains(node_id_) || s.last_report < 0) return;
  const std::vector<std::string> live = s.ledger->live(t);
  const auto share = s.shares.find(live.front());  // the leader's
  if (share == s.shares.end()) return;
  const std::vector<std::string> left = objects_left();
  if (left.empty()) return;
  const auto room =
      next_room(to_fleet_share(share->second), options_.robot, s.ledger->rooms_open(t));
  if (!room) return;
  s.searching = *room;
  s.room_request = next_id();
  s.room_requests.insert(s.room_request);
  s.room_objects = left;
  s.room_heard = false;
  s.room_unreachable.clear();
  s.forwarded.clear();
  s.state = SearchStatus::PLANNING;
  logger().info("room {} (share {} of {}): searching it for {}", *room, share->second.revision,
                share->second.leader, joined(left));
  send_room_request();
  s.own_changed = true;
  s.changed = true;
}

void Coordinator::send_room_request() {
  Search& s = *search_;
  SearchRequest r;
  r.request_id = s.room_request;
  r.objects = s.room_objects;
  r.rooms = {*s.searching};
  r.planner = s.request.planner.empty() ? options_.planner : s.request.planner;
  room_pub_->publish(std::move(r));
  s.room_asked = now();
}

void Coordinator::on_tick() {
  std::lock_guard lock(mutex_);
  if (!search_ && now() - hello_at_ >= options_.heartbeat_period) {
    // With no search it reports too (request 0): a leader whose search runs without it sends
    // it the request, so that a robot that came back rejoins at once.
    FleetReport m;
    m.robot = options_.robot;
    m.node_id = node_id_;
    m.searching = -1;
    m.state = SearchStatus::IDLE;
    report_pub_->publish(std::move(m));
    hello_at_ = now();
  }
  if (!search_ || !search_->failed.empty()) return;
  Search& s = *search_;
  const double t = now();
  if (!s.ledger) {
    // Asked until the planner answers: over DDS it may not be matched yet.
    if (graph_ && t - s.plan_asked > 1.0) {
      SearchRequest r;
      r.request_id = s.plan_id;
      r.objects = s.requested;
      r.rooms = s.request.rooms;
      r.planner = s.request.planner.empty() ? options_.planner : s.request.planner;
      planner_pub_->publish(std::move(r));
      s.plan_asked = t;
    }
    return;
  }
  const std::vector<std::string> live = s.ledger->live(t);
  if (live != s.live) {
    for (const auto& r : live) {
      if (r != options_.robot && std::find(s.live.begin(), s.live.end(), r) == s.live.end())
        logger().info("robot '{}' is in the fleet", r);
    }
    for (const auto& r : s.live) {
      if (std::find(live.begin(), live.end(), r) == live.end())
        logger().warn("robot '{}' lost (no report for {:.1f} s): its rooms go to the others", r,
                      options_.fleet.heartbeat_timeout);
    }
    s.live = live;
    s.changed = true;
  }
  if (!s.finished && s.last_report >= 0 && fleet_finished()) {
    s.finished = true;
    s.end_reason = objects_left().empty() ? "every object found" : "every room searched";
    logger().info("fleet search {} done: {}; {} found, makespan {:.0f} s", s.request.request_id,
                  s.end_reason, s.finds.size(), makespan());
  }
  if (!s.finished && !s.searching) take_next_room();
  if (s.searching && !s.room_heard && t - s.room_asked > 1.0) send_room_request();
  if (s.own_changed || t - s.last_report >= options_.heartbeat_period) report();

  const bool leads = s.ledger->leads(t);
  if (leads && !s.leading) {
    logger().info("robot '{}' leads the fleet", options_.robot);
    s.changed = true;
  }
  s.leading = leads;
  if (!leads) return;
  // The first share waits for the robots that heard the request with it.
  if (s.changed && !s.finished && t - s.ready_at >= 2.0 * options_.heartbeat_period) {
    publish_share();
    s.changed = false;
  }
  for (const auto& [key, f] : s.finds) {
    if (s.published.insert(key).second) found_pub_->publish(f);
  }
  const std::string message = s.finished ? s.end_reason : describe_fleet();
  if (message != s.last_status || t - s.status_at >= options_.heartbeat_period)
    publish_fleet_status(message);
}

void Coordinator::publish_share() {
  Search& s = *search_;
  const double t = now();
  planning::FleetShare share;
  try {
    share = s.ledger->share(t);
  } catch (const std::invalid_argument& e) {
    logger().error("no share: {}", e.what());
    return;
  }
  FleetShare m;
  m.request_id = s.request.request_id;
  m.leader = options_.robot;
  m.revision = ++s.revision;
  std::set<int> assigned;
  std::string text;
  for (const auto& [robot, rooms] : share.rooms) {
    lookout_msgs::msg::FleetAssignment a;
    a.robot = robot;
    a.rooms.assign(rooms.begin(), rooms.end());
    assigned.insert(rooms.begin(), rooms.end());
    text += (text.empty() ? "" : "; ") + robot + ": [" + joined(rooms) + "]";
    m.assignments.push_back(std::move(a));
  }
  for (int room : s.ledger->rooms_open(t)) {
    if (!assigned.count(room)) m.unreachable_rooms.push_back(room);
  }
  m.makespan = share.makespan;
  logger().info(
      "share {}: {} (modeled makespan {:.0f} s){}", m.revision, text, m.makespan,
      m.unreachable_rooms.empty() ? "" : "; unreachable rooms " + joined(m.unreachable_rooms));
  s.shares[m.leader] = m;
  share_pub_->publish(std::move(m));
}

std::string Coordinator::describe_fleet() const {
  const Search& s = *search_;
  const double t = now();
  const std::vector<std::string> lost = s.ledger->lost(t);
  std::string out;
  auto one = [&](const std::string& robot, int searching, std::size_t done) {
    if (!out.empty()) out += "; ";
    out += robot;
    if (std::find(lost.begin(), lost.end(), robot) != lost.end()) out += " (lost)";
    out += searching >= 0 ? ": room " + std::to_string(searching) : ": between rooms";
    out += ", " + std::to_string(done) + " done";
  };
  one(options_.robot, s.searching ? *s.searching : -1, s.rooms_done.size());
  for (const auto& [robot, r] : s.reports) one(robot, r.searching, r.rooms_done.size());
  return out;
}

void Coordinator::publish_fleet_status(const std::string& message) {
  Search& s = *search_;
  SearchStatus m;
  m.request_id = s.request.request_id;
  bool anyone = s.searching.has_value();
  for (const auto& [robot, r] : s.reports) anyone = anyone || r.searching >= 0;
  m.state = !s.failed.empty()                              ? SearchStatus::FAILED
            : s.finished                                   ? SearchStatus::DONE
            : !s.ledger                                    ? SearchStatus::PLANNING
            : s.searching && s.state != SearchStatus::IDLE ? s.state
            : anyone                                       ? SearchStatus::LOOKING
                                                           : SearchStatus::PLANNING;
  m.room_id = s.searching ? *s.searching : -1;
  m.node_id = node_id_;
  m.objects_left = s.ledger ? objects_left() : s.requested;
  for (const auto& [key, f] : s.finds) m.objects_found.push_back(f.object);
  m.robot_time = makespan();
  // Every robot's views and images, a lost robot's to its last report.
  m.views_done = s.views_done + s.room_views_done;
  m.views_total = s.views_total + s.room_views_total;
  m.images_taken = s.images_taken + s.room_images;
  for (const auto& [robot, r] : s.reports) {
    m.views_done += r.views_done;
    m.views_total += r.views_total;
    m.images_taken += r.images_taken;
  }
  m.wall_time = now() - s.started;
  m.message = message;
  status_pub_->publish(std::move(m));
  s.last_status = message;
  s.status_at = now();
}

}  // namespace lookout::fleet

LOOKOUT_REGISTER_COMPONENT(lookout::fleet::Coordinator, "lookout::fleet::Coordinator",
                           "one robot's part in a search of several robots: shares the rooms, "
                           "drives its own search manager room by room, reports to the fleet")
