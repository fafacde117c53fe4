// The simulated differential-drive base: it drives along navigation graph edges (shortest path
// by edge length) at a constant modeled speed, turning in place instantly, so the modeled time of
// a drive is its path length / speed. Time advances only when advance() is called: nothing
// sleeps, and a search runs as fast as the machine allows.
#pragma once

#include "drivers/sim/options.hpp"
#include "drivers/sim/pose.hpp"
#include "drivers/sim/world.hpp"

#include <optional>
#include <set>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace lookout::sim {

// Outcome of a goal request: accepted with its path, or rejected with the reason.
struct GoalResult {
  bool accepted = false;
  std::string error;      // why a goal was rejected
  std::vector<int> path;  // node ids from the current node to the goal
  double length = 0.0;    // metres
  double duration = 0.0;  // modeled seconds
};

class SimBase {
 public:
  // Starts at the world's start node and heading. Throws std::invalid_argument if `options`
  // do not validate.
  SimBase(const World& world, BaseOptions options);

  const BaseOptions& options() const { return options_; }

  // Shortest path between two nodes by edge length, through none of `avoid` (but `to` itself), or
  // nothing if unreachable or unknown.
  std::optional<std::vector<int>> shortest_path(int from, int to,
                                                const std::set<int>& avoid = {}) const;

  // Starts driving to `node`; rejects an unknown or unreachable node (the state then reports the
  // error) and a goal while driving is replaced by the new one from the current position. The
  // path goes through none of `avoid` (a node another robot holds).
  GoalResult set_goal(int node, const std::set<int>& avoid = {});
  // Drops the route; only between edges (after advance_to_next_node), where the robot stands at
  // current_node().
  void stop() { route_.clear(); }
  // The next node of the route, if driving.
  std::optional<int> next_node() const;
  // Modeled seconds to the route's next node (advance() by that ends there: within 1e-9 m).
  double time_to_next_node() const;
  // Advances modeled time by `dt` seconds (driving if there is a goal).
  void advance(double dt);
  // Drives to `node` until arrival; returns the result with the modeled time taken.
  GoalResult drive_to(int node);

  // Turns in place to `heading` (radians, map frame); instant, like every turn of this model.
  // Ignored while driving.
  void face(double heading);
  Pose2D pose() const { return pose_; }
  bool moving() const { return !route_.empty(); }
  // The last node reached (the start node at first).
  int current_node() const { return current_node_; }
  // The node being driven to, if any.
  std::optional<int> goal() const;
  // The last rejection message, empty once a goal is accepted.
  const std::string& error() const { return error_; }
  double time_to_arrival() const;
  double modeled_time() const { return modeled_time_; }  // total seconds advanced
  double distance_travelled() const { return distance_; }

 private:
  const NavNode* find_node(int id) const;  // by id through index_, nullptr when absent

  const NavGraph graph_;
  // Node ids to graph_.nodes indices, and each node's neighbours (index, edge length) in edge
  // order: a path search visits each edge once instead of scanning every edge at every node.
  std::unordered_map<int, std::size_t> index_;
  std::vector<std::vector<std::pair<std::size_t, double>>> adjacent_;
  BaseOptions options_;
  Pose2D pose_;
  int current_node_;
  std::vector<int> route_;  // nodes still to reach, next first
  std::string error_;
  double modeled_time_ = 0.0;
  double distance_ = 0.0;
};

}  // namespace lookout::sim
