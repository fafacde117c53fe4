// Nav2Bridge: a robot driven by ROS 2 Nav2 as the search sees the simulator's base. A base/goal
// (a navigation graph node, or a pose to turn to) becomes a geometry_msgs/PoseStamped on
// /goal_pose (frame map), which Nav2's bt_navigator sends to its navigate_to_pose action; the
// action's status array (/navigate_to_pose/_action/status) says when that goal succeeded, was
// aborted or canceled, and /amcl_pose where the robot is. base/state reports the pose, the node
// the robot is at (the nearest within arrival_tolerance) and the goal's status: ARRIVED on
// success, FAILED with the reason on an abort, a cancel or no result within goal_timeout, as the
// simulator reports a goal it cannot reach, so the search's unreachable-node handling is the same.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>

#include "components/runtime/node.hpp"
#include "msg/action_msgs.hpp"
#include "msg/geometry_msgs.hpp"
#include "msg/lookout_msgs.hpp"

namespace lookout::drivers::nav2 {

// Every parameter of the bridge, with its default; Nav2Bridge loads and checks them in one place.
struct Nav2BridgeOptions {
  std::string goal_pose_topic = "/goal_pose";
  std::string amcl_pose_topic = "/amcl_pose";
  std::string status_topic = "/navigate_to_pose/_action/status";
  std::string map_frame = "map";
  // Seconds from sending a goal to its result before it is reported failed.
  double goal_timeout = 120.0;
  // Seconds without Nav2 taking a goal (no new goal in the status array) before it is sent again:
  // a /goal_pose written before Nav2's reader matched is lost.
  double resend_period = 2.0;
  // The robot is at a node when its pose is this close to it, metres.
  double arrival_tolerance = 0.3;
  // A node goal's heading: "travel" (from where the robot is towards the node) or "keep" (the
  // robot's heading now). Graph nodes have no heading of their own.
  std::string goal_orientation = "travel";
  double state_rate = 5.0;  // base/state republished per second; 0: only on change
};

class Nav2Bridge : public runtime::Node {
 public:
  explicit Nav2Bridge(const runtime::NodeOptions& options);

  const Nav2BridgeOptions& options() const { return options_; }

 private:
  using Uuid = std::array<uint8_t, 16>;
  struct Goal {
    uint32_t goal_id = 0;
    int node_id = -1;  // -1: a pose goal
    geometry_msgs::msg::PoseStamped pose;
    runtime::Clock::time_point sent;       // first sent
    runtime::Clock::time_point last_sent;  // last (re)sent
    bool written = false;                  // reached a /goal_pose reader at least once
    // Nav2's goals known before this one was sent: Nav2's goal for it is a newer one.
    std::set<Uuid> known_before;
    std::optional<Uuid> uuid;  // Nav2's goal, once seen in the status array
    int8_t nav2_status = 0;
  };

  Nav2BridgeOptions load_options();
  void on_goal(const lookout_msgs::msg::NavGoal& g);
  void on_graph(const lookout_msgs::msg::NavGraph& g);
  void on_amcl_pose(const geometry_msgs::msg::PoseWithCovarianceStamped& p);
  void on_status(const action_msgs::msg::GoalStatusArray& a);
  void on_timer();
  void send_locked(Goal& g);
  void fail_locked(const std::string& why);
  void publish_state_locked();
  // The node within arrival_tolerance of the robot's pose, nearest first; -1 when none.
  int node_at_locked() const;

  Nav2BridgeOptions options_;
  std::shared_ptr<runtime::Publisher<geometry_msgs::msg::PoseStamped>> goal_pose_pub_;
  std::shared_ptr<runtime::Publisher<lookout_msgs::msg::BaseState>> state_pub_;
  std::shared_ptr<runtime::Subscription<lookout_msgs::msg::NavGoal>> goal_sub_;
  std::shared_ptr<runtime::Subscription<lookout_msgs::msg::NavGraph>> graph_sub_;
  std::shared_ptr<runtime::Subscription<geometry_msgs::msg::PoseWithCovarianceStamped>> amcl_sub_;
  std::shared_ptr<runtime::Subscription<action_msgs::msg::GoalStatusArray>> status_sub_;
  std::shared_ptr<runtime::Timer> timer_;

  std::mutex mutex_;
  std::map<int32_t, lookout_msgs::msg::NavNode> nodes_;
  std::optional<geometry_msgs::msg::Pose2D> pose_;
  double distance_travelled_ = 0;
  int last_node_ = -1;
  // Every Nav2 goal seen in a status array: a goal of ours is a new one.
  std::set<Uuid> known_goals_;
  std::optional<Goal> goal_;  // the goal being driven to
  uint32_t goal_id_ = 0;      // the last goal asked for, reported in base/state
  uint8_t status_ = lookout_msgs::msg::BaseState::IDLE;
  std::string error_;
  runtime::Clock::time_point start_ = runtime::Clock::now();
  runtime::Clock::time_point last_published_{};
};

}  // namespace lookout::drivers::nav2
