#include "drivers/nav2_bridge/components/nav2_bridge.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "components/runtime/names.hpp"
#include "components/runtime/registry.hpp"

namespace lookout::drivers::nav2 {
namespace {

using action_msgs::msg::GoalStatus;
using lookout_msgs::msg::BaseState;

double yaw_of(const geometry_msgs::msg::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

geometry_msgs::msg::Quaternion quaternion_of(double yaw) {
  geometry_msgs::msg::Quaternion q;
  q.z = std::sin(yaw / 2.0);
  q.w = std::cos(yaw / 2.0);
  return q;
}

builtin_interfaces::msg::Time wall_stamp() {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                      std::chrono::system_clock::now().time_since_epoch())
                      .count();
  builtin_interfaces::msg::Time t;
  t.sec = static_cast<int32_t>(ns / 1000000000);
  t.nanosec = static_cast<uint32_t>(ns % 1000000000);
  return t;
}

bool later(const builtin_interfaces::msg::Time& a, const builtin_interfaces::msg::Time& b) {
  return a.sec != b.sec ? a.sec > b.sec : a.nanosec > b.nanosec;
}

const char* status_name(int8_t s) {
  switch (s) {
    case GoalStatus::STATUS_ACCEPTED:
      return "accepted";
    case GoalStatus::STATUS_EXECUTING:
      return "executing";
    case GoalStatus::STATUS_CANCELING:
      return "canceling";
    case GoalStatus::STATUS_SUCCEEDED:
      return "succeeded";
    case GoalStatus::STATUS_CANCELED:
      return "canceled";
    case GoalStatus::STATUS_ABORTED:
      return "aborted";
  }
  return "unknown";
}

std::chrono::duration<double> seconds(double s) {
  return std::chrono::duration<double>(s);
}

}  // namespace

Nav2BridgeOptions Nav2Bridge::load_options() {
  Nav2BridgeOptions o;
  o.goal_pose_topic = declare_parameter<std::string>(
      "goal_pose_topic", o.goal_pose_topic, {"where Nav2's bt_navigator takes a goal pose"});
  o.amcl_pose_topic = declare_parameter<std::string>(
      "amcl_pose_topic", o.amcl_pose_topic, {"the robot's pose (AMCL's, in the map frame)"});
  o.status_topic = declare_parameter<std::string>(
      "status_topic", o.status_topic, {"the navigate_to_pose action's goal status array"});
  o.map_frame = declare_parameter<std::string>("map_frame", o.map_frame, {"map frame id"});
  o.goal_timeout = declare_parameter<double>(
      "goal_timeout", o.goal_timeout,
      {"seconds from a goal to its result before it is reported failed", 0.1, 86400.0});
  o.resend_period = declare_parameter<double>(
      "resend_period", o.resend_period,
      {"seconds without Nav2 taking a goal before it is sent again", 0.1, 3600.0});
  o.arrival_tolerance = declare_parameter<double>(
      "arrival_tolerance", o.arrival_tolerance,
      {"the robot is at a graph node when this close to it, metres", 0.0, 100.0});
  o.goal_orientation = declare_parameter<std::string>(
      "goal_orientation", o.goal_orientation,
      {"a node goal's heading: travel (towards the node) or keep (the robot's now)",
       std::vector<std::string>{"travel", "keep"}});
  o.state_rate = declare_parameter<double>(
      "state_rate", o.state_rate,
      {"base/state republished per second; 0: only on change", 0.0, 200.0});
  if (o.map_frame.empty()) reject_parameter("map_frame", "must not be empty");
  for (const auto& [key, topic] : {std::pair{"goal_pose_topic", &o.goal_pose_topic},
                                   std::pair{"amcl_pose_topic", &o.amcl_pose_topic},
                                   std::pair{"status_topic", &o.status_topic}}) {
    try {
      (void)resolve_topic_name(*topic);
    } catch (const std::invalid_argument& e) {
      reject_parameter(key, e.what());
    }
  }
  return o;
}

Nav2Bridge::Nav2Bridge(const runtime::NodeOptions& node_options) : Node(node_options) {
  options_ = load_options();
  const Nav2BridgeOptions& o = options_;
  goal_pose_pub_ = create_publisher<geometry_msgs::msg::PoseStamped>(o.goal_pose_topic, "default");
  state_pub_ = create_publisher<BaseState>("base/state", "default");
  goal_sub_ = create_subscription<lookout_msgs::msg::NavGoal>(
      "base/goal", "default", [this](const lookout_msgs::msg::NavGoal& g) { on_goal(g); });
  graph_sub_ = create_subscription<lookout_msgs::msg::NavGraph>(
      "nav_graph", "latched", [this](const lookout_msgs::msg::NavGraph& g) { on_graph(g); });
  // AMCL and an action server's status publish reliable and transient local, depth 1.
  amcl_sub_ = create_subscription<geometry_msgs::msg::PoseWithCovarianceStamped>(
      o.amcl_pose_topic, "latched",
      [this](const geometry_msgs::msg::PoseWithCovarianceStamped& p) { on_amcl_pose(p); });
  status_sub_ = create_subscription<action_msgs::msg::GoalStatusArray>(
      o.status_topic, "latched",
      [this](const action_msgs::msg::GoalStatusArray& a) { on_status(a); });
  // Timeouts and resends are checked a few times a second even when no state is republished.
  const double tick = o.state_rate > 0 ? std::min(1.0 / o.state_rate, 0.1) : 0.1;
  timer_ = create_timer(seconds(tick), [this] { on_timer(); });
  logger().info("Nav2 bridge: goals on '{}', pose from '{}', results from '{}'",
                goal_pose_pub_->topic_name(), amcl_sub_->topic_name(), status_sub_->topic_name());
}

void Nav2Bridge::on_graph(const lookout_msgs::msg::NavGraph& g) {
  std::lock_guard lock(mutex_);
  nodes_.clear();
  for (const auto& n : g.nodes) nodes_[n.id] = n;
  logger().info("navigation graph: {} nodes", nodes_.size());
}

void Nav2Bridge::on_amcl_pose(const geometry_msgs::msg::PoseWithCovarianceStamped& p) {
  const auto& pose = p.pose.pose;
  const double yaw = yaw_of(pose.orientation);
  if (!std::isfinite(pose.position.x) || !std::isfinite(pose.position.y) || !std::isfinite(yaw)) {
    logger().warn("ignored a pose on '{}' that is not finite", amcl_sub_->topic_name());
    return;
  }
  std::lock_guard lock(mutex_);
  if (!p.header.frame_id.empty() && p.header.frame_id != options_.map_frame) {
    logger().warn("a pose on '{}' is in frame '{}', not '{}': ignored", amcl_sub_->topic_name(),
                  p.header.frame_id, options_.map_frame);
    return;
  }
  geometry_msgs::msg::Pose2D now;
  now.x = pose.position.x;
  now.y = pose.position.y;
  now.theta = yaw;
  if (pose_) distance_travelled_ += std::hypot(now.x - pose_->x, now.y - pose_->y);
  pose_ = now;
  if (const int n = node_at_locked(); n >= 0) last_node_ = n;
  if (options_.state_rate == 0) publish_state_locked();
}

void Nav2Bridge::on_goal(const lookout_msgs::msg::NavGoal& g) {
  std::lock_guard lock(mutex_);
  goal_id_ = g.goal_id;
  goal_.reset();
  Goal goal;
  goal.goal_id = g.goal_id;
  goal.node_id = g.node_id;
  goal.pose.header.frame_id = options_.map_frame;
  double yaw = 0;
  if (g.node_id >= 0) {
    if (nodes_.empty()) {
      return fail_locked("goal " + std::to_string(g.goal_id) + " to node " +
                         std::to_string(g.node_id) + ": no navigation graph on '" +
                         graph_sub_->topic_name() + "' yet");
    }
    const auto n = nodes_.find(g.node_id);
    if (n == nodes_.end()) {
      return fail_locked("goal " + std::to_string(g.goal_id) + ": node " +
                         std::to_string(g.node_id) + " is not in the navigation graph");
    }
    goal.pose.pose.position.x = n->second.x;
    goal.pose.pose.position.y = n->second.y;
    yaw = pose_ ? pose_->theta : 0.0;
    if (options_.goal_orientation == "travel" && pose_) {
      const double dx = n->second.x - pose_->x;
      const double dy = n->second.y - pose_->y;
      // Already there: keep the heading rather than one from a few centimetres of error.
      if (std::hypot(dx, dy) > options_.arrival_tolerance) yaw = std::atan2(dy, dx);
    }
  } else {
    if (!std::isfinite(g.pose.x) || !std::isfinite(g.pose.y) || !std::isfinite(g.pose.theta)) {
      return fail_locked("goal " + std::to_string(g.goal_id) + ": the goal pose is not finite");
    }
    goal.pose.pose.position.x = g.pose.x;
    goal.pose.pose.position.y = g.pose.y;
    yaw = g.pose.theta;
  }
  goal.pose.pose.orientation = quaternion_of(yaw);
  goal.known_before = known_goals_;
  goal.sent = runtime::Clock::now();
  status_ = BaseState::MOVING;
  error_.clear();
  goal_ = std::move(goal);
  send_locked(*goal_);
  logger().info("goal {}: {} ({:.2f}, {:.2f}) heading {:.0f} deg sent to Nav2", goal_->goal_id,
                goal_->node_id >= 0 ? "node " + std::to_string(goal_->node_id) : "pose",
                goal_->pose.pose.position.x, goal_->pose.pose.position.y,
                yaw * 180 / std::numbers::pi);
  publish_state_locked();
}

void Nav2Bridge::send_locked(Goal& g) {
  g.last_sent = runtime::Clock::now();
  g.pose.header.stamp = wall_stamp();
  if (goal_pose_pub_->subscription_count() == 0) {
    // Nobody listens (yet): a write now is lost; the timer sends it when Nav2 is there.
    if (!g.written) {
      logger().warn("goal {}: nobody subscribes to '{}' yet (is Nav2 running?); waiting", g.goal_id,
                    goal_pose_pub_->topic_name());
    }
    return;
  }
  g.written = true;
  goal_pose_pub_->publish(g.pose);
}

void Nav2Bridge::on_status(const action_msgs::msg::GoalStatusArray& a) {
  std::lock_guard lock(mutex_);
  if (goal_) {
    // Nav2's goal for ours: the newest one it did not have before ours was sent. A resent goal
    // gives a newer one, which preempts the older.
    const GoalStatus* newest = nullptr;
    for (const auto& s : a.status_list) {
      if (goal_->known_before.count(s.goal_info.goal_id.uuid)) continue;
      if (!newest || later(s.goal_info.stamp, newest->goal_info.stamp)) newest = &s;
    }
    if (newest && goal_->uuid != newest->goal_info.goal_id.uuid) {
      goal_->uuid = newest->goal_info.goal_id.uuid;
      logger().debug("goal {} is Nav2's goal of {}.{:09}", goal_->goal_id,
                     newest->goal_info.stamp.sec, newest->goal_info.stamp.nanosec);
    }
  }
  for (const auto& s : a.status_list) known_goals_.insert(s.goal_info.goal_id.uuid);
  if (!goal_ || !goal_->uuid) return;
  for (const auto& s : a.status_list) {
    if (s.goal_info.goal_id.uuid != *goal_->uuid) continue;
    if (s.status != goal_->nav2_status) {
      logger().debug("goal {}: Nav2 {}", goal_->goal_id, status_name(s.status));
    }
    goal_->nav2_status = s.status;
    const std::string what = "goal " + std::to_string(goal_->goal_id) +
                             (goal_->node_id >= 0 ? " to node " + std::to_string(goal_->node_id)
                                                  : std::string(" to a pose"));
    switch (s.status) {
      case GoalStatus::STATUS_SUCCEEDED: {
        status_ = BaseState::ARRIVED;
        const int at = node_at_locked();
        if (at >= 0) last_node_ = at;
        if (goal_->node_id >= 0 && at != goal_->node_id) {
          logger().warn("{}: Nav2 succeeded, but the robot's pose is not within {} m of it", what,
                        options_.arrival_tolerance);
        }
        logger().info("{}: arrived", what);
        goal_.reset();
        publish_state_locked();
        return;
      }
      case GoalStatus::STATUS_ABORTED:
        return fail_locked(what + ": Nav2 aborted it (no path, or the robot is stuck)");
      case GoalStatus::STATUS_CANCELED:
        return fail_locked(what + ": Nav2 canceled it");
      default:
        return;
    }
  }
}

void Nav2Bridge::on_timer() {
  std::lock_guard lock(mutex_);
  const auto now = runtime::Clock::now();
  if (goal_) {
    if (now - goal_->sent > seconds(options_.goal_timeout)) {
      return fail_locked("goal " + std::to_string(goal_->goal_id) +
                         ": no result from Nav2 within " + std::to_string(options_.goal_timeout) +
                         " s" + (goal_->uuid ? "" : " (it never took the goal)"));
    }
    if (!goal_->uuid &&
        (!goal_->written || now - goal_->last_sent > seconds(options_.resend_period))) {
      if (goal_->written) {
        logger().warn("goal {}: Nav2 has not taken it after {:.1f} s; sending it again",
                      goal_->goal_id, options_.resend_period);
      }
      send_locked(*goal_);
    }
  }
  if (options_.state_rate > 0 && now - last_published_ >= seconds(1.0 / options_.state_rate)) {
    publish_state_locked();
  }
}

void Nav2Bridge::fail_locked(const std::string& why) {
  logger().warn("{}", why);
  goal_.reset();
  status_ = BaseState::FAILED;
  error_ = why;
  publish_state_locked();
}

int Nav2Bridge::node_at_locked() const {
  if (!pose_) return -1;
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (const auto& [id, n] : nodes_) {
    const double d = std::hypot(n.x - pose_->x, n.y - pose_->y);
    if (d <= options_.arrival_tolerance && d < best_d) {
      best = id;
      best_d = d;
    }
  }
  return best;
}

void Nav2Bridge::publish_state_locked() {
  BaseState m;
  m.header.stamp = wall_stamp();
  m.header.frame_id = options_.map_frame;
  m.goal_id = goal_id_;
  m.status = status_;
  if (pose_) m.pose = *pose_;
  const int at = node_at_locked();
  m.node_id = at >= 0 ? at : last_node_;
  m.distance_travelled = distance_travelled_;
  m.robot_time = std::chrono::duration<double>(runtime::Clock::now() - start_).count();
  if (status_ == BaseState::FAILED) m.error = error_;
  last_published_ = runtime::Clock::now();
  state_pub_->publish(std::move(m));
}

}  // namespace lookout::drivers::nav2

LOOKOUT_REGISTER_COMPONENT(lookout::drivers::nav2::Nav2Bridge, "lookout::drivers::nav2::Nav2Bridge",
                           "a Nav2 robot's base: base/goal to /goal_pose, /amcl_pose and the "
                           "navigate_to_pose status to base/state")
