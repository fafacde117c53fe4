#include "planning/fleet.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lookout::planning {

FleetLedger::FleetLedger(std::string self, const GraphIndex& graph, std::vector<RoomJob> jobs,
                         FleetOptions options)
    : self_(std::move(self)), graph_(graph), jobs_(std::move(jobs)), options_(options) {
  if (self_.empty()) throw std::invalid_argument("fleet: the robot's own name is empty");
  if (!(options_.heartbeat_timeout > 0.0) || !std::isfinite(options_.heartbeat_timeout)) {
    throw std::invalid_argument("fleet: heartbeat_timeout must be positive");
  }
  for (const RoomJob& j : jobs_) {
    if (j.entry >= graph_.size() || j.exit >= graph_.size()) {
      throw std::invalid_argument("fleet: room " + std::to_string(j.room) +
                                  " has a node outside the graph");
    }
  }
}

const RoomJob& FleetLedger::job(int room) const {
  const auto it =
      std::find_if(jobs_.begin(), jobs_.end(), [room](const RoomJob& j) { return j.room == room; });
  if (it == jobs_.end()) throw std::out_of_range("fleet: room " + std::to_string(room));
  return *it;
}

void FleetLedger::heard(const RobotReport& report, double now) {
  const std::string what = "fleet: report of robot '" + report.robot + "'";
  if (report.robot.empty()) throw std::invalid_argument("fleet: a report without a robot name");
  if (report.node >= graph_.size()) {
    throw std::invalid_argument(what + ": node position " + std::to_string(report.node) +
                                " outside the graph (" + std::to_string(graph_.size()) + " nodes)");
  }
  if (!(report.robot_time >= 0.0) || !std::isfinite(report.robot_time) || !std::isfinite(now)) {
    throw std::invalid_argument(what + ": time must be finite and >= 0");
  }
  auto known_room = [&](int room) {
    try {
      job(room);
    } catch (const std::out_of_range&) {
      throw std::invalid_argument(what + ": room " + std::to_string(room) + " is not a job");
    }
  };
  if (report.searching) known_room(*report.searching);
  for (int room : report.rooms_done) known_room(room);
  done_.insert(report.rooms_done.begin(), report.rooms_done.end());
  found_.insert(report.found.begin(), report.found.end());
  robots_[report.robot] = Known{report, now};
}

void FleetLedger::add_done(const std::vector<int>& rooms) {
  for (int room : rooms) {
    try {
      job(room);
    } catch (const std::out_of_range&) {
      throw std::invalid_argument("fleet: room " + std::to_string(room) +
                                  " finished elsewhere is not a job");
    }
  }
  done_.insert(rooms.begin(), rooms.end());
}

std::vector<std::string> FleetLedger::live(double now) const {
  std::vector<std::string> out;
  for (const auto& [name, known] : robots_) {
    if (name == self_ || now - known.heard_at <= options_.heartbeat_timeout) out.push_back(name);
  }
  return out;
}

std::vector<std::string> FleetLedger::lost(double now) const {
  std::vector<std::string> out;
  for (const auto& [name, known] : robots_) {
    if (name != self_ && now - known.heard_at > options_.heartbeat_timeout) out.push_back(name);
  }
  return out;
}

bool FleetLedger::leads(double now) const {
  const std::vector<std::string> names = live(now);
  // Before its own first report a robot does not lead: it could not share itself rooms.
  return robots_.count(self_) != 0 && !names.empty() && names.front() == self_;
}

std::vector<int> FleetLedger::rooms_open(double now) const {
  std::set<int> searched;
  for (const std::string& name : live(now)) {
    const auto& r = robots_.at(name).report;
    if (r.searching && done_.count(*r.searching) == 0) searched.insert(*r.searching);
  }
  std::vector<int> out;
  for (const RoomJob& j : jobs_) {
    if (done_.count(j.room) == 0 && searched.count(j.room) == 0) out.push_back(j.room);
  }
  return out;
}

FleetShare FleetLedger::share(double now) const {
  FleetShare out;
  std::vector<RobotStart> robots;
  for (const std::string& name : live(now)) {
    const RobotReport& r = robots_.at(name).report;
    RobotStart start{name, r.node, r.robot_time};
    // A robot searching a room is ready when it ends there; what is left of it is not known, so
    // the whole room is counted.
    if (r.searching && done_.count(*r.searching) == 0) {
      const RoomJob& j = job(*r.searching);
      start.at = j.exit;
      start.ready_seconds += j.search_seconds;
    }
    robots.push_back(start);
    out.rooms[name];
  }
  if (robots.empty()) return out;
  std::vector<RoomJob> open;
  for (int room : rooms_open(now)) open.push_back(job(room));
  const RoomAllocation a = allocate_rooms(graph_, open, robots, options_.allocation);
  for (std::size_t k = 0; k < robots.size(); ++k) out.rooms[robots[k].name] = a.routes[k].rooms;
  out.makespan = a.makespan;
  return out;
}

bool FleetLedger::finished(double now) const {
  for (const std::string& name : live(now)) {
    const auto& r = robots_.at(name).report;
    if (r.searching && done_.count(*r.searching) == 0) return false;
  }
  const FleetShare s = share(now);
  return std::all_of(s.rooms.begin(), s.rooms.end(),
                     [](const auto& robot) { return robot.second.empty(); });
}

}  // namespace lookout::planning
