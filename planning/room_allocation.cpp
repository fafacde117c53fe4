#include "planning/room_allocation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <stdexcept>

namespace lookout::planning {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Makespans closer than this are equal: a move must gain more to be taken, so the improvement
// loop ends.
constexpr double kGain = 1e-9;

// Path distances from every robot start and every room's exit, computed once.
class Travel {
 public:
  Travel(const GraphIndex& graph, const std::vector<RoomJob>& jobs,
         const std::vector<RobotStart>& robots, double speed)
      : jobs_(jobs), speed_(speed) {
    for (const RobotStart& r : robots) from_start_.push_back(graph.path_distances(r.at));
    for (const RoomJob& j : jobs) from_exit_.push_back(graph.path_distances(j.exit));
  }
  // Seconds from robot r's start to job j's entry.
  double from_start(std::size_t r, std::size_t j) const {
    return from_start_[r][jobs_[j].entry] / speed_;
  }
  // Seconds from job i's exit to job j's entry.
  double between(std::size_t i, std::size_t j) const {
    return from_exit_[i][jobs_[j].entry] / speed_;
  }

 private:
  const std::vector<RoomJob>& jobs_;
  double speed_;
  std::vector<std::vector<double>> from_start_, from_exit_;
};

struct Route {
  std::vector<std::size_t> jobs;  // indices into the job list
  double finish = 0.0;
};

double finish_of(const Travel& travel, const std::vector<RoomJob>& jobs, std::size_t robot,
                 double ready, const std::vector<std::size_t>& route) {
  double t = ready;
  for (std::size_t k = 0; k < route.size(); ++k) {
    t += (k == 0 ? travel.from_start(robot, route[k]) : travel.between(route[k - 1], route[k]));
    t += jobs[route[k]].search_seconds;
  }
  return t;
}

// The finish time with job j inserted at the best place of the route, and that place.
std::pair<double, std::size_t> best_insertion(const Travel& travel,
                                              const std::vector<RoomJob>& jobs, std::size_t robot,
                                              const Route& route, std::size_t j) {
  double best = kInfinity;
  std::size_t where = 0;
  const std::vector<std::size_t>& r = route.jobs;
  for (std::size_t p = 0; p <= r.size(); ++p) {
    const double in = p == 0 ? travel.from_start(robot, j) : travel.between(r[p - 1], j);
    double delta = in + jobs[j].search_seconds;
    if (p < r.size()) {
      const double old_leg =
          p == 0 ? travel.from_start(robot, r[p]) : travel.between(r[p - 1], r[p]);
      delta += travel.between(j, r[p]) - old_leg;
    }
    if (route.finish + delta < best - kGain) {
      best = route.finish + delta;
      where = p;
    }
  }
  return {best, where};
}

double makespan_of(const std::vector<Route>& routes) {
  double m = 0.0;
  for (const Route& r : routes) m = std::max(m, r.finish);
  return m;
}

void greedy(const Travel& travel, const std::vector<RoomJob>& jobs,
            const std::vector<RobotStart>& robots, std::vector<bool>& assigned,
            std::vector<Route>& routes) {
  std::vector<bool> idle(robots.size(), false);  // nothing left that the robot can reach
  for (;;) {
    // The robot free first takes the room nearest to where it stands.
    std::size_t robot = robots.size();
    for (std::size_t r = 0; r < robots.size(); ++r) {
      if (!idle[r] && (robot == robots.size() || routes[r].finish < routes[robot].finish))
        robot = r;
    }
    if (robot == robots.size()) return;
    const Route& route = routes[robot];
    std::size_t nearest = jobs.size();
    double nearest_s = kInfinity;
    for (std::size_t j = 0; j < jobs.size(); ++j) {
      if (assigned[j]) continue;
      const double s =
          route.jobs.empty() ? travel.from_start(robot, j) : travel.between(route.jobs.back(), j);
      if (s < nearest_s) {
        nearest_s = s;
        nearest = j;
      }
    }
    if (nearest == jobs.size()) {
      idle[robot] = true;
      continue;
    }
    assigned[nearest] = true;
    routes[robot].jobs.push_back(nearest);
    routes[robot].finish += nearest_s + jobs[nearest].search_seconds;
  }
}

void auction(const Travel& travel, const std::vector<RoomJob>& jobs,
             const std::vector<RobotStart>& robots, std::vector<bool>& assigned,
             std::vector<Route>& routes) {
  for (;;) {
    double best = kInfinity;
    std::size_t winner = 0, room = jobs.size(), where = 0;
    for (std::size_t j = 0; j < jobs.size(); ++j) {
      if (assigned[j]) continue;
      for (std::size_t r = 0; r < robots.size(); ++r) {
        const auto [bid, p] = best_insertion(travel, jobs, r, routes[r], j);
        if (bid < best - kGain) {
          best = bid;
          winner = r;
          room = j;
          where = p;
        }
      }
    }
    if (room == jobs.size()) return;  // every room left is unreachable
    assigned[room] = true;
    Route& route = routes[winner];
    route.jobs.insert(route.jobs.begin() + static_cast<std::ptrdiff_t>(where), room);
    route.finish = best;
  }
}

Route without(const Travel& travel, const std::vector<RoomJob>& jobs,
              const std::vector<RobotStart>& robots, std::size_t robot, const Route& route,
              std::size_t k) {
  Route out{route.jobs, 0.0};
  out.jobs.erase(out.jobs.begin() + static_cast<std::ptrdiff_t>(k));
  out.finish = finish_of(travel, jobs, robot, robots[robot].ready_seconds, out.jobs);
  return out;
}

Route with(const Travel& travel, const std::vector<RoomJob>& jobs, std::size_t robot,
           const Route& route, std::size_t job) {
  const auto [finish, where] = best_insertion(travel, jobs, robot, route, job);
  Route out{route.jobs, finish};
  out.jobs.insert(out.jobs.begin() + static_cast<std::ptrdiff_t>(where), job);
  return out;
}

// Takes rooms off the robot that finishes last, moving one to another robot or swapping one
// with another robot's, wherever that lowers the makespan most, until nothing lowers it.
void improve(const Travel& travel, const std::vector<RoomJob>& jobs,
             const std::vector<RobotStart>& robots, std::vector<Route>& routes) {
  const std::size_t limit = jobs.size() * robots.size() + 1;
  for (std::size_t iteration = 0; iteration < limit; ++iteration) {
    std::size_t last = 0;
    for (std::size_t r = 1; r < routes.size(); ++r) {
      if (routes[r].finish > routes[last].finish) last = r;
    }
    const double makespan = routes[last].finish;
    double best = makespan;
    std::size_t other = 0;
    Route best_last, best_other;
    const auto consider = [&](std::size_t r, Route a, Route b) {
      // The new makespan: the two changed routes against every other one.
      double m = std::max(a.finish, b.finish);
      for (std::size_t o = 0; o < routes.size(); ++o) {
        if (o != last && o != r) m = std::max(m, routes[o].finish);
      }
      if (m < best - kGain) {
        best = m;
        other = r;
        best_last = std::move(a);
        best_other = std::move(b);
      }
    };
    for (std::size_t k = 0; k < routes[last].jobs.size(); ++k) {
      const Route rest = without(travel, jobs, robots, last, routes[last], k);
      const std::size_t job = routes[last].jobs[k];
      for (std::size_t r = 0; r < routes.size(); ++r) {
        if (r == last) continue;
        consider(r, rest, with(travel, jobs, r, routes[r], job));
        for (std::size_t m = 0; m < routes[r].jobs.size(); ++m) {
          const Route their_rest = without(travel, jobs, robots, r, routes[r], m);
          consider(r, with(travel, jobs, last, rest, routes[r].jobs[m]),
                   with(travel, jobs, r, their_rest, job));
        }
      }
    }
    if (best >= makespan - kGain) return;
    routes[last] = std::move(best_last);
    routes[other] = std::move(best_other);
  }
}

void validate(const GraphIndex& graph, const std::vector<RoomJob>& jobs,
              const std::vector<RobotStart>& robots, double speed) {
  if (robots.empty()) throw std::invalid_argument("room allocation: no robots");
  if (!(speed > 0.0) || !std::isfinite(speed)) {
    throw std::invalid_argument("room allocation: speed must be positive, got " +
                                std::to_string(speed));
  }
  std::set<int> rooms;
  for (const RoomJob& j : jobs) {
    const std::string what = "room allocation: room " + std::to_string(j.room);
    if (!rooms.insert(j.room).second) throw std::invalid_argument(what + " is listed twice");
    if (j.entry >= graph.size() || j.exit >= graph.size()) {
      throw std::invalid_argument(what + ": entry or exit node outside the graph (" +
                                  std::to_string(graph.size()) + " nodes)");
    }
    if (!(j.search_seconds >= 0.0) || !std::isfinite(j.search_seconds)) {
      throw std::invalid_argument(what + ": search time must be finite and >= 0");
    }
  }
  for (const RobotStart& r : robots) {
    const std::string what = "room allocation: robot '" + r.name + "'";
    if (r.at >= graph.size()) {
      throw std::invalid_argument(what + ": start node outside the graph (" +
                                  std::to_string(graph.size()) + " nodes)");
    }
    if (!(r.ready_seconds >= 0.0) || !std::isfinite(r.ready_seconds)) {
      throw std::invalid_argument(what + ": ready time must be finite and >= 0");
    }
  }
}

}  // namespace

RoomAllocation allocate_rooms(const GraphIndex& graph, const std::vector<RoomJob>& jobs,
                              const std::vector<RobotStart>& robots,
                              const AllocationOptions& options) {
  validate(graph, jobs, robots, options.speed);
  const Travel travel(graph, jobs, robots, options.speed);
  std::vector<Route> routes(robots.size());
  for (std::size_t r = 0; r < robots.size(); ++r) routes[r].finish = robots[r].ready_seconds;
  std::vector<bool> assigned(jobs.size(), false);

  if (options.rule == AllocationRule::Greedy) {
    greedy(travel, jobs, robots, assigned, routes);
  } else {
    auction(travel, jobs, robots, assigned, routes);
    if (options.improve) improve(travel, jobs, robots, routes);
  }

  RoomAllocation out;
  for (std::size_t r = 0; r < robots.size(); ++r) {
    RobotRoute route;
    for (std::size_t j : routes[r].jobs) route.rooms.push_back(jobs[j].room);
    route.finish_seconds = routes[r].finish;
    out.routes.push_back(std::move(route));
  }
  out.makespan = makespan_of(routes);
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    if (!assigned[j]) out.unreachable.push_back(jobs[j].room);
  }
  return out;
}

double route_finish_seconds(const GraphIndex& graph, const std::vector<RoomJob>& jobs,
                            const RobotStart& robot, const std::vector<int>& rooms, double speed) {
  validate(graph, jobs, {robot}, speed);
  const Travel travel(graph, jobs, {robot}, speed);
  std::vector<std::size_t> route;
  for (int room : rooms) {
    const auto it =
        std::find_if(jobs.begin(), jobs.end(), [room](const RoomJob& j) { return j.room == room; });
    if (it == jobs.end()) {
      throw std::invalid_argument("room allocation: route names room " + std::to_string(room) +
                                  ", which is not a job");
    }
    route.push_back(static_cast<std::size_t>(it - jobs.begin()));
  }
  return finish_of(travel, jobs, 0, robot.ready_seconds, route);
}

std::vector<RoomJob> room_jobs(const ViewPlan& plan, const GraphIndex& graph,
                               const SearchTimeModel& model) {
  std::vector<RoomJob> jobs;
  std::map<int, std::size_t> job_of_room;
  // Where the head and base were after the room's previous view.
  std::map<int, const View*> previous;
  for (std::size_t v : plan.active_views()) {
    const View& view = plan.views()[v];
    if (!graph.contains(view.node_id)) {
      throw std::invalid_argument("room jobs: a view of room " + std::to_string(view.room) +
                                  " is at node " + std::to_string(view.node_id) +
                                  ", which is not in the graph");
    }
    const std::size_t at = graph.index_of(view.node_id);
    auto [it, added] = job_of_room.try_emplace(view.room, jobs.size());
    if (added) jobs.push_back({view.room, at, at, 0.0});
    RoomJob& job = jobs[it->second];
    double seconds = model.processing_per_object_s * static_cast<double>(view.objects.size());
    if (const auto p = previous.find(view.room); p != previous.end()) {
      const View& last = *p->second;
      if (last.node_id != view.node_id) {
        // A node the room's previous one cannot reach is skipped by the robot: no drive.
        const double metres = graph.path_distances(job.exit)[at];
        if (std::isfinite(metres)) seconds += metres / model.base_speed;
      }
      const double turn = std::abs(std::remainder(view.pan - last.pan, 2.0 * std::numbers::pi));
      seconds +=
          std::max(turn / model.pan_speed, std::abs(view.tilt - last.tilt) / model.tilt_speed);
    }
    previous[view.room] = &view;
    job.exit = at;
    job.search_seconds += seconds;
  }
  return jobs;
}

const char* to_string(AllocationRule rule) {
  return rule == AllocationRule::Greedy ? "greedy" : "auction";
}

AllocationRule parse_allocation_rule(const std::string& text) {
  if (text == "greedy") return AllocationRule::Greedy;
  if (text == "auction") return AllocationRule::SequentialAuction;
  throw std::invalid_argument("room allocation rule '" + text +
                              "': expected 'greedy' or 'auction'");
}

}  // namespace lookout::planning
