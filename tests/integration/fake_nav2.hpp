// A Nav2 that always arrives, for tests of a whole search on the Nav2 bridge: each goal on
// /goal_pose puts the robot there at once (/amcl_pose, reliable, transient local, as AMCL
// publishes it) and succeeds (a new goal in /navigate_to_pose/_action/status, as Nav2's action
// server lists its recent goals). The bridge's own test drives its statuses by hand instead
// (tests/nav2_bridge), to check aborts and timeouts too.
#pragma once

#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <vector>

#include "components/runtime/node.hpp"
#include "msg/action_msgs.hpp"
#include "msg/geometry_msgs.hpp"

namespace lookout::testing {

class ArrivingNav2 {
 public:
  // Starts with the robot at (x, y), heading yaw (radians), in frame map.
  ArrivingNav2(const std::shared_ptr<runtime::Context>& context, double x, double y, double yaw) {
    runtime::NodeOptions o;
    o.context = context;
    o.name = "fake_nav2";
    node_ = std::make_shared<runtime::Node>(o);
    amcl_ = node_->create_publisher<geometry_msgs::msg::PoseWithCovarianceStamped>("/amcl_pose",
                                                                                   "latched");
    status_ = node_->create_publisher<action_msgs::msg::GoalStatusArray>(
        "/navigate_to_pose/_action/status", "latched");
    goals_ = node_->create_subscription<geometry_msgs::msg::PoseStamped>(
        "/goal_pose", "default", [this](const geometry_msgs::msg::PoseStamped& p) { on_goal(p); });
    geometry_msgs::msg::Pose start;
    start.position.x = x;
    start.position.y = y;
    start.orientation.z = std::sin(yaw / 2);
    start.orientation.w = std::cos(yaw / 2);
    std::lock_guard l(mutex_);
    publish_pose_locked(start);
  }

  std::shared_ptr<runtime::Node> node() const { return node_; }
  // The goal poses taken so far.
  std::vector<geometry_msgs::msg::PoseStamped> goals() {
    std::lock_guard l(mutex_);
    return received_;
  }

 private:
  void on_goal(const geometry_msgs::msg::PoseStamped& p) {
    std::lock_guard l(mutex_);
    received_.push_back(p);
    publish_pose_locked(p.pose);
    action_msgs::msg::GoalStatus s;
    const auto n = received_.size();
    for (std::size_t i = 0; i < s.goal_info.goal_id.uuid.size(); ++i) {
      s.goal_info.goal_id.uuid[i] = static_cast<uint8_t>((n >> (8 * (i % 4))) + i);
    }
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                        std::chrono::system_clock::now().time_since_epoch())
                        .count();
    s.goal_info.stamp.sec = static_cast<int32_t>(ns / 1000000000);
    s.goal_info.stamp.nanosec = static_cast<uint32_t>(ns % 1000000000);
    s.status = action_msgs::msg::GoalStatus::STATUS_SUCCEEDED;
    statuses_.push_back(s);
    // Nav2 keeps its recent goals in the array, not every goal since it started.
    if (statuses_.size() > 8) statuses_.erase(statuses_.begin());
    action_msgs::msg::GoalStatusArray a;
    a.status_list = statuses_;
    status_->publish(a);
  }
  void publish_pose_locked(const geometry_msgs::msg::Pose& pose) {
    geometry_msgs::msg::PoseWithCovarianceStamped p;
    p.header.frame_id = "map";
    p.pose.pose = pose;
    p.pose.covariance[0] = p.pose.covariance[7] = 0.0025;  // AMCL's 5 cm
    amcl_->publish(p);
  }

  std::shared_ptr<runtime::Node> node_;
  std::shared_ptr<runtime::Publisher<geometry_msgs::msg::PoseWithCovarianceStamped>> amcl_;
  std::shared_ptr<runtime::Publisher<action_msgs::msg::GoalStatusArray>> status_;
  std::shared_ptr<runtime::Subscription<geometry_msgs::msg::PoseStamped>> goals_;
  std::mutex mutex_;
  std::vector<geometry_msgs::msg::PoseStamped> received_;
  std::vector<action_msgs::msg::GoalStatus> statuses_;
};

}  // namespace lookout::testing
