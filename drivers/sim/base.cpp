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
  for (std::size_t i = 0; i < graph_.nodes.size(); ++i) index_.emplace(graph_.nodes[i].id, i);
  adjacent_.resize(graph_.nodes.size());
  for (const auto& e : graph_.edges) {
    const auto a = index_.find(e.a), b = index_.find(e.b);
    if (a == index_.end() || b == index_.end()) continue;
    const double length =
        (graph_.nodes[a->second].position - graph_.nodes[b->second].position).norm();
    adjacent_[a->second].emplace_back(b->second, length);
    if (a->second != b->second) adjacent_[b->second].emplace_back(a->second, length);
  }
  const NavNode* start = find_node(world.start_node);
  if (!start) throw std::invalid_argument("SimBase: the world's start node does not exist");
  pose_ = {start->position.x(), start->position.y(), world.start_yaw};
}

const NavNode* SimBase::find_node(int id) const {
  const auto it = index_.find(id);
  return it == index_.end() ? nullptr : &graph_.nodes[it->second];
}

std::optional<std::vector<int>> SimBase::shortest_path(int from, int to,
                                                       const std::set<int>& avoid) const {
  const auto f = index_.find(from), t = index_.find(to);
  if (f == index_.end() || t == index_.end()) return std::nullopt;
  constexpr double kUnreached = std::numeric_limits<double>::infinity();
  std::vector<double> dist(graph_.nodes.size(), kUnreached);
  std::vector<std::size_t> prev(graph_.nodes.size());
  using Item = std::pair<double, int>;  // ordered by distance, then node id
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  dist[f->second] = 0;
  open.push({0, from});
  while (!open.empty()) {
    const auto [d, id] = open.top();
    open.pop();
    const std::size_t i = index_.at(id);
    if (d > dist[i]) continue;
    if (id == to) break;
    for (const auto& [j, length] : adjacent_[i]) {
      if (graph_.nodes[j].id != to && avoid.count(graph_.nodes[j].id)) continue;
      const double nd = d + length;
      if (nd < dist[j]) {
        dist[j] = nd;
        prev[j] = i;
        open.push({nd, graph_.nodes[j].id});
      }
    }
  }
  if (dist[t->second] == kUnreached) return std::nullopt;
  std::vector<int> path{to};
  for (std::size_t i = t->second; i != f->second; i = prev[i])
    path.push_back(graph_.nodes[prev[i]].id);
  return std::vector<int>(path.rbegin(), path.rend());
}

GoalResult SimBase::set_goal(int node, const std::set<int>& avoid) {
  GoalResult result;
  if (!find_node(node)) {
    result.error = "node " + std::to_string(node) + " is not in the navigation graph";
  } else {
    // While driving, the robot is on the edge towards route_.front(): plan from there.
    const int from = moving() ? route_.front() : current_node_;
    const auto path = shortest_path(from, node, avoid);
    if (!path) {
      result.error =
          "node " + std::to_string(node) + " is not reachable from node " + std::to_string(from);
      if (!avoid.empty()) result.error += " but through a node another robot holds";
    } else {
      result.accepted = true;
      result.path = *path;
      Eigen::Vector2d p(pose_.x, pose_.y);
      for (int id : *path) {
        const Eigen::Vector2d q = find_node(id)->position;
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
  if ((find_node(route_.front())->position - here).norm() < 1e-9) {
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
    const Eigen::Vector2d target = find_node(route_.front())->position;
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

std::optional<int> SimBase::next_node() const {
  if (route_.empty()) return std::nullopt;
  return route_.front();
}

double SimBase::time_to_next_node() const {
  if (route_.empty()) return 0.0;
  return (find_node(route_.front())->position - Eigen::Vector2d(pose_.x, pose_.y)).norm() /
         options_.speed;
}

std::optional<int> SimBase::goal() const {
  if (route_.empty()) return std::nullopt;
  return route_.back();
}

double SimBase::time_to_arrival() const {
  double length = 0;
  Eigen::Vector2d p(pose_.x, pose_.y);
  for (int id : route_) {
    const Eigen::Vector2d q = find_node(id)->position;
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
