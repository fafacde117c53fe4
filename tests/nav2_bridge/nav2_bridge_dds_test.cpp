// The Nav2Bridge in another process (lookout_container --run), against a fake Nav2 in this one
// over loopback DDS: it takes /goal_pose, publishes /amcl_pose and the navigate_to_pose status
// array as Nav2 does (reliable, transient local), and succeeds, aborts or never answers. A
// base/goal becomes the node's PoseStamped in map heading along the way; success is ARRIVED at
// the node; an abort, a goal Nav2 never answers (goal_timeout) and a node not in the graph are
// FAILED with the reason, as the simulator reports a node it cannot reach.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "components/runtime/executor.hpp"
#include "components/runtime/node.hpp"
#include "msg/action_msgs.hpp"
#include "msg/geometry_msgs.hpp"
#include "msg/lookout_msgs.hpp"
#include "tests/integration/child_process.hpp"

using namespace lookout::runtime;
using namespace std::chrono_literals;
using action_msgs::msg::GoalStatus;
using action_msgs::msg::GoalStatusArray;
using geometry_msgs::msg::PoseStamped;
using geometry_msgs::msg::PoseWithCovarianceStamped;
using lookout_msgs::msg::BaseState;
using lookout_msgs::msg::NavGoal;
using lookout_msgs::msg::NavGraph;

namespace {

double yaw_of(const geometry_msgs::msg::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

// Nav2 as the bridge sees it, and the search's side of the bridge.
class FakeNav2 {
 public:
  explicit FakeNav2(const std::shared_ptr<Context>& c) : ex_(c) {
    NodeOptions o;
    o.context = c;
    o.name = "fake_nav2";
    node_ = std::make_shared<Node>(o);
    goal_poses_ = node_->create_subscription<PoseStamped>("/goal_pose", "default",
                                                          [this](const PoseStamped& p) {
                                                            std::lock_guard l(mutex_);
                                                            poses_.push_back(p);
                                                          });
    states_ =
        node_->create_subscription<BaseState>("/base/state", "default", [this](const BaseState& s) {
          std::lock_guard l(mutex_);
          base_.push_back(s);
        });
    amcl_ = node_->create_publisher<PoseWithCovarianceStamped>("/amcl_pose", "latched");
    status_ =
        node_->create_publisher<GoalStatusArray>("/navigate_to_pose/_action/status", "latched");
    graph_ = node_->create_publisher<NavGraph>("/nav_graph", "latched");
    goal_ = node_->create_publisher<NavGoal>("/base/goal");
    ex_.add_node(node_);
  }

  bool discovered() {
    return spin_until(
        [&] {
          return goal_poses_->remote_publisher_count() > 0 &&
                 states_->remote_publisher_count() > 0 && amcl_->remote_subscription_count() > 0 &&
                 status_->remote_subscription_count() > 0 &&
                 graph_->remote_subscription_count() > 0 && goal_->remote_subscription_count() > 0;
        },
        60s);
  }
  bool spin_until(const std::function<bool()>& done, std::chrono::seconds timeout) {
    return ex_.spin_until(done, timeout);
  }

  void publish_graph() {
    NavGraph g;
    g.header.frame_id = "map";
    for (auto [id, x, y] : {std::tuple{0, 0.0, 0.0}, {1, 2.0, 0.0}, {2, 2.0, 3.0}}) {
      lookout_msgs::msg::NavNode n;
      n.id = id;
      n.x = x;
      n.y = y;
      g.nodes.push_back(n);
    }
    g.edges = {{0, 1}, {1, 2}};
    graph_->publish(g);
  }
  void publish_pose(double x, double y, double yaw) {
    PoseWithCovarianceStamped p;
    p.header.frame_id = "map";
    p.pose.pose.position.x = x;
    p.pose.pose.position.y = y;
    p.pose.pose.orientation.z = std::sin(yaw / 2);
    p.pose.pose.orientation.w = std::cos(yaw / 2);
    p.pose.covariance[0] = p.pose.covariance[7] = 0.01;
    amcl_->publish(p);
  }
  // Nav2's goals so far with their statuses, as its action server publishes them: all of them.
  void set_status(std::size_t goal, int8_t status) {
    if (goal >= goals_.size()) {
      GoalStatus s;
      for (std::size_t i = 0; i < 16; ++i)
        s.goal_info.goal_id.uuid[i] = static_cast<uint8_t>(goal * 31 + i);
      s.goal_info.stamp.sec = 1000 + static_cast<int32_t>(goal);
      goals_.push_back(s);
    }
    goals_[goal].status = status;
    GoalStatusArray a;
    a.status_list = goals_;
    status_->publish(a);
  }

  // Sends a base/goal until the bridge has passed one on to /goal_pose (the graph and the goal
  // topic may match after the first is written); returns the goal_pose, the goal's id in *id.
  std::optional<PoseStamped> send(int node_id, uint32_t* id, double x = 0, double y = 0,
                                  double theta = 0) {
    std::size_t seen;
    {
      std::lock_guard l(mutex_);
      seen = poses_.size();
    }
    for (int attempt = 0; attempt < 60; ++attempt) {
      NavGoal g;
      g.header.frame_id = "map";
      g.goal_id = *id = next_id_++;
      g.node_id = node_id;
      g.pose.x = x;
      g.pose.y = y;
      g.pose.theta = theta;
      goal_->publish(g);
      if (spin_until(
              [&] {
                std::lock_guard l(mutex_);
                return poses_.size() > seen;
              },
              1s)) {
        // Ours once its MOVING state is there (an earlier attempt's pose is the same pose).
        const uint32_t want = *id;
        if (!spin_until([&] { return last(want, BaseState::MOVING) != nullptr; }, 30s)) break;
        std::lock_guard l(mutex_);
        return poses_.back();
      }
    }
    return std::nullopt;
  }
  // One base/goal, for a goal the bridge fails at once; returns its id.
  uint32_t send_once(int node_id) {
    NavGoal g;
    g.goal_id = next_id_++;
    g.node_id = node_id;
    goal_->publish(g);
    return g.goal_id;
  }
  // The latest state of goal `id` in `status` (and at node `node`, unless negative).
  std::optional<BaseState> wait_state(uint32_t id, uint8_t status, std::chrono::seconds timeout,
                                      int node = -1) {
    std::optional<BaseState> found;
    spin_until(
        [&] {
          const BaseState* s = last(id, status);
          if (s && (node < 0 || s->node_id == node)) found = *s;
          return found.has_value();
        },
        timeout);
    return found;
  }
  // Until the bridge reports the robot at (x, y): it has the pose (a node goal's heading
  // depends on it).
  bool wait_pose(double x, double y) {
    return spin_until(
        [&] {
          std::lock_guard l(mutex_);
          return !base_.empty() && base_.back().pose.x == x && base_.back().pose.y == y;
        },
        30s);
  }
  std::size_t goal_poses() {
    std::lock_guard l(mutex_);
    return poses_.size();
  }

 private:
  const BaseState* last(uint32_t id, uint8_t status) {
    std::lock_guard l(mutex_);
    for (auto it = base_.rbegin(); it != base_.rend(); ++it) {
      if (it->goal_id == id && it->status == status) return &*it;
    }
    return nullptr;
  }

  Executor ex_;
  std::shared_ptr<Node> node_;
  std::shared_ptr<Subscription<PoseStamped>> goal_poses_;
  std::shared_ptr<Subscription<BaseState>> states_;
  std::shared_ptr<Publisher<PoseWithCovarianceStamped>> amcl_;
  std::shared_ptr<Publisher<GoalStatusArray>> status_;
  std::shared_ptr<Publisher<NavGraph>> graph_;
  std::shared_ptr<Publisher<NavGoal>> goal_;
  std::mutex mutex_;
  std::vector<PoseStamped> poses_;
  std::vector<BaseState> base_;
  std::vector<GoalStatus> goals_;
  uint32_t next_id_ = 1;
};

}  // namespace

TEST(Nav2BridgeDds, GoalsSucceedAbortAndTimeOutAsTheSimulatorsBaseReportsThem) {
  lookout::testing::ChildProcess bridge(
      {LOOKOUT_CONTAINER, "--run", "lookout::drivers::nav2::Nav2Bridge", "--name", "nav2_bridge",
       "-p", "goal_timeout:=4.0", "-p", "arrival_tolerance:=0.3", "-p", "resend_period:=1.0"});
  auto c = Context::create();
  FakeNav2 nav2(c);
  ASSERT_TRUE(nav2.discovered()) << bridge.err();
  nav2.publish_graph();
  nav2.publish_pose(0.05, -0.02, 0.0);               // at node 0
  nav2.set_status(0, GoalStatus::STATUS_SUCCEEDED);  // an old goal, before the bridge's
  ASSERT_TRUE(nav2.wait_pose(0.05, -0.02)) << bridge.err();

  // Success: node 1 is at (2, 0), straight ahead; the pose says where it is, the status when.
  uint32_t id = 0;
  auto pose = nav2.send(1, &id);
  ASSERT_TRUE(pose) << bridge.err();
  EXPECT_EQ(pose->header.frame_id, "map");
  EXPECT_EQ(pose->pose.position.x, 2.0);
  EXPECT_EQ(pose->pose.position.y, 0.0);
  EXPECT_NEAR(yaw_of(pose->pose.orientation), std::atan2(0.02, 1.95), 1e-9);
  nav2.set_status(1, GoalStatus::STATUS_EXECUTING);
  nav2.publish_pose(2.1, 0.05, 0.1);
  nav2.set_status(1, GoalStatus::STATUS_SUCCEEDED);
  // The pose and the status come on two topics: the state says node 1 once both are in.
  auto arrived = nav2.wait_state(id, BaseState::ARRIVED, 30s, 1);
  ASSERT_TRUE(arrived) << bridge.err();
  EXPECT_EQ(arrived->node_id, 1);
  EXPECT_EQ(arrived->pose.x, 2.1);
  EXPECT_NEAR(arrived->pose.theta, 0.1, 1e-12);
  EXPECT_EQ(arrived->header.frame_id, "map");
  EXPECT_TRUE(arrived->error.empty());
  EXPECT_GT(arrived->distance_travelled, 2.0);

  // Abort: node 2 is at (2, 3), to the left; Nav2 gives up on it.
  pose = nav2.send(2, &id);
  ASSERT_TRUE(pose) << bridge.err();
  EXPECT_EQ(pose->pose.position.y, 3.0);
  EXPECT_NEAR(yaw_of(pose->pose.orientation), std::atan2(2.95, -0.1), 1e-9);
  nav2.set_status(2, GoalStatus::STATUS_ABORTED);
  auto failed = nav2.wait_state(id, BaseState::FAILED, 30s);
  ASSERT_TRUE(failed) << bridge.err();
  EXPECT_NE(failed->error.find("aborted"), std::string::npos) << failed->error;
  EXPECT_NE(failed->error.find("node 2"), std::string::npos) << failed->error;
  EXPECT_EQ(failed->node_id, 1);  // still where it was

  // Turning in place (a pose goal, as the search turns the base): the pose's heading.
  pose = nav2.send(-1, &id, 2.1, 0.05, 1.2);
  ASSERT_TRUE(pose) << bridge.err();
  EXPECT_EQ(pose->pose.position.x, 2.1);
  EXPECT_NEAR(yaw_of(pose->pose.orientation), 1.2, 1e-9);
  nav2.set_status(3, GoalStatus::STATUS_SUCCEEDED);
  ASSERT_TRUE(nav2.wait_state(id, BaseState::ARRIVED, 30s)) << bridge.err();

  // No answer at all: goal_timeout (4 s) ends it as a failed goal; Nav2 got it sent again
  // meanwhile, since it never took it.
  const std::size_t before = nav2.goal_poses();
  pose = nav2.send(0, &id);
  ASSERT_TRUE(pose) << bridge.err();
  failed = nav2.wait_state(id, BaseState::FAILED, 60s);
  ASSERT_TRUE(failed) << bridge.err();
  EXPECT_NE(failed->error.find("no result from Nav2 within"), std::string::npos) << failed->error;
  EXPECT_GE(nav2.goal_poses(), before + 2);

  // A node the graph does not have: failed at once, nothing sent.
  const std::size_t sent = nav2.goal_poses();
  id = nav2.send_once(42);
  failed = nav2.wait_state(id, BaseState::FAILED, 30s);
  ASSERT_TRUE(failed) << bridge.err();
  EXPECT_NE(failed->error.find("node 42 is not in the navigation graph"), std::string::npos)
      << failed->error;
  EXPECT_EQ(nav2.goal_poses(), sent);

  EXPECT_FALSE(bridge.wait(0ms).has_value()) << "the bridge ended: " << bridge.err();
  EXPECT_EQ(bridge.stop(), 0) << bridge.err();
}
