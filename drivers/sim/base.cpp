#include "drivers/sim/base.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <queue>
#include <stdexcept>

namespace lookout::sim {

SimBase::SimBase(const World& world, BaseOptions options)
    : graph_(world.graph), options_(std::move(options)), current_node_(world.start_node) {
  if (auto err = options_.validate()) {
    throw std::invalid_argument("base option " + err->key + ": " + err->message);
  }
  const NavNode* start = graph_.find(world.start_node);
  if (!start) throw std::invalid_argument("SimBase: the world's start node does not exist");
  pose_ = {start->position.x(), start->position.y(), world.start_yaw};
}

std::optional<std::vector<int>> SimBase::shortest_path(int from, int to) const {
  if (!graph_.find(from) || !graph_.find(to)) return std::nullopt;
  std::map<int, double> dist;
  std::map<int, int> prev;
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  dist[from] = 0;
  open.push({0, from});
  while (!open.empty()) {
    const auto [d, id] = open.top();
    open.pop();
    if (d > dist[id]) continue;
    if (id == to) break;
    const Eigen::Vector2d p = graph_.find(id)->position;
    for (const auto& e : graph_.edges) {
      if (e.a != id && e.b != id) continue;
      const int other = e.a == id ? e.b : e.a;
      const double nd = d + (graph_.find(other)->position - p).norm();
      auto it = dist.find(other);
      if (it == dist.end() || nd < it->second) {
        dist[other] = nd;
        prev[other] = id;
        open.push({nd, other});
      }
    }
  }
  if (!dist.count(to)) return std::nullopt;
  std::vector<int> path{to};
  while (path.back() != from) path.push_back(prev[path.back()]);
  return std::vector<int>(path.rbegin(), path.rend());
}

GoalResult SimBase::set_goal(int node) {
  GoalResult result;
  if (!graph_.find(node)) {
    result.error = "node " + std::to_string(node) + " is not in the navigation graph";
  } else {
    // While driving, the robot is on the edge towards route_.front(): plan from there.
    const int from = moving() ? route_.front() : current_node_;
    const auto path = shortest_path(from, node);
    if (!path) {
      result.error =
          "node " + std::to_string(node) + " is not reachable from node " + std::to_string(from);
    } else {
      result.accepted = true;
      result.path = *path;
      Eigen::Vector2d p(pose_.x, pose_.y);
      for (int id : *path) {
        const Eigen::Vector2d q = graph_.find(id)->position;
        result.length += (q - p).norm();
        p = q;
      }
      result.duration = result.length / options_.speed;
    }
  }
  if (!result.accepted) {
    error_ = result.error;
    return result;
  }
  error_.clear();
  route_ = result.path;
  // The first path node is where we stand when idle: nothing to drive there.
  const Eigen::Vector2d here(pose_.x, pose_.y);
  if ((graph_.find(route_.front())->position - here).norm() < 1e-9) {
    current_node_ = route_.front();
    route_.erase(route_.begin());
  }
  return result;
}

void SimBase::advance(double dt) {
  if (!(dt >= 0)) throw std::invalid_argument("SimBase::advance: dt must be non-negative");
  modeled_time_ += dt;
  double step = dt * options_.speed;
  while (step > 0 && !route_.empty()) {
    const Eigen::Vector2d here(pose_.x, pose_.y);
    const Eigen::Vector2d target = graph_.find(route_.front())->position;
    const Eigen::Vector2d delta = target - here;
    const double remaining = delta.norm();
    if (remaining > 1e-12) pose_.theta = std::atan2(delta.y(), delta.x());
    if (remaining <= step + 1e-9) {
      pose_.x = target.x();
      pose_.y = target.y();
      distance_ += remaining;
      step -= remaining;
      current_node_ = route_.front();
      route_.erase(route_.begin());
    } else {
      const Eigen::Vector2d p = here + delta / remaining * step;
      pose_.x = p.x();
      pose_.y = p.y();
      distance_ += step;
      step = 0;
    }
  }
}

GoalResult SimBase::drive_to(int node) {
  GoalResult r = set_goal(node);
  if (r.accepted) advance(time_to_arrival());
  return r;
}

std::optional<int> SimBase::goal() const {
  if (route_.empty()) return std::nullopt;
  return route_.back();
}

double SimBase::time_to_arrival() const {
  double length = 0;
  Eigen::Vector2d p(pose_.x, pose_.y);
  for (int id : route_) {
    const Eigen::Vector2d q = graph_.find(id)->position;
    length += (q - p).norm();
    p = q;
  }
  return length / options_.speed;
}

void SimBase::face(double heading) {
  if (route_.empty() && std::isfinite(heading))
    pose_.theta = std::remainder(heading, 2 * std::numbers::pi);
}

}  // namespace lookout::sim
