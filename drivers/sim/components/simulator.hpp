// Simulator: the simulated robot's drivers as one component, so camera, PTZ head, laser and base
// share one world and one modeled clock (docs/simulator.md).
//
//   publishes   camera/image_raw    sensor_msgs/Image (bgr8)          sensor_data
//               camera/frame_info   lookout_msgs/CameraFrameInfo      default (reliable)
//               camera/camera_info  sensor_msgs/CameraInfo            sensor_data
//               ptz/state           lookout_msgs/PtzState             default
//               ptz/error           std_msgs/String                   default
//               scan                sensor_msgs/LaserScan             sensor_data
//               base/state          lookout_msgs/BaseState            default
//               map                 nav_msgs/OccupancyGrid            latched
//               nav_graph           lookout_msgs/NavGraph             latched
//               octomap_binary      octomap_msgs/Octomap              latched (the room without
//                                   its objects, from depth sweeps at the nodes)
//               sim/ground_truth    std_msgs/String (YAML)            latched; evaluation only
//   subscribes  ptz/command         lookout_msgs/PtzCommand           default
//               base/goal           lookout_msgs/NavGoal              default
//               sim/wait            builtin_interfaces/Duration       default: lets modeled
//                                   time pass (processing a caller wants counted)
//   and, with `reservation` on (several robots in one world, issue 27):
//   publishes   /fleet/reservations lookout_msgs/NodeReservation      default: the node it
//                                   stands at, then the next node of its path; on change and
//                                   every reservation_period
//   subscribes  /fleet/reservations the other robots' (reservations.hpp): the base drives node
//                                   by node and waits at its node while the next one is held
//
// A frame and its CameraFrameInfo share the header stamp (modeled time); the info's
// ptz.command_id and settled say which command the frame was taken after.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>

#include "components/runtime/node.hpp"
#include "drivers/sim/components/simulated_robot.hpp"
#include "drivers/sim/reservations.hpp"
#include "msg/builtin_interfaces.hpp"
#include "msg/lookout_msgs.hpp"
#include "msg/nav_msgs.hpp"
#include "msg/octomap_msgs.hpp"
#include "msg/sensor_msgs.hpp"
#include "msg/std_msgs.hpp"

namespace lookout::sim {

class Simulator : public runtime::Node {
 public:
  // Throws WorldError (file:line:key) for a malformed world file, ParameterError for a bad
  // parameter.
  explicit Simulator(const runtime::NodeOptions& options);

  // Modeled time now, seconds since the start.
  double robot_time() const;
  RobotSnapshot snapshot() const;
  uint64_t frames_published() const;
  const World& world() const { return robot_->world(); }

  // Takes and publishes one frame (image, frame info, camera info) of the current state.
  void capture();
  // Takes and publishes one laser scan of the current state.
  void scan();
  // Why the base waits at its node (another robot holds the next one); empty while it drives.
  std::string waiting() const;

 private:
  void on_ptz_command(const lookout_msgs::msg::PtzCommand& command);
  void on_goal(const lookout_msgs::msg::NavGoal& goal);
  void on_wait(const builtin_interfaces::msg::Duration& d);
  void publish_states();
  // Callers hold mutex_.
  void capture_locked();
  void scan_locked();
  lookout_msgs::msg::PtzState ptz_state_locked(const RobotSnapshot& s) const;
  void publish_ptz_state_locked(const RobotSnapshot& s);
  void publish_base_state_locked(const RobotSnapshot& s);
  // The localization's error: drawn at start and on each arrival after a drive.
  void draw_pose_error_locked();
  // The base pose as the robot reports it (true pose plus the localization's error).
  Pose2D reported_pose_locked(const RobotSnapshot& s) const;
  void report_ptz_error_locked(uint32_t command_id, const std::string& what);
  std::optional<int> goal_node_locked(const lookout_msgs::msg::NavGoal& goal, std::string& error);
  void fail_goal_locked(uint32_t goal_id, const std::string& error);
  void arrive_locked(uint32_t goal_id, int node, double length, double duration);
  // Node reservation: the drive in progress, one edge per step while other robots are about.
  void on_reservation(const lookout_msgs::msg::NodeReservation& r);
  void step_drive_locked();
  // A neighbour of `stands` other than `wanted` that this robot may enter now, for stepping aside
  // out of a ring of waiting robots; the one nearest `goal`.
  std::optional<int> free_neighbour_locked(int stands, int wanted, int goal, double now) const;
  // Steps aside per goal before it is given up: a ring that forms again and again is not waited
  // out.
  static constexpr int kMaxStepsAside = 3;
  // Publishes where the base stands and its next node, when that changed or `period` passed.
  void publish_reservation_locked(bool periodic);

  std::string camera_frame_;
  std::string image_encoding_;
  std::string laser_frame_;
  std::string base_frame_;
  std::string map_frame_;
  uint64_t noise_seed_ = 1;
  bool frame_on_motion_ = true;
  int64_t camera_frames_ = -1;
  double pose_goal_tolerance_ = 0.1;
  double pose_error_xy_ = 0.05;    // metres, standard deviation per axis
  double pose_error_theta_ = 0.0;  // radians, standard deviation
  Pose2D pose_error_;              // the current error of the reported pose
  uint64_t arrivals_ = 0;          // draws of the error so far (its noise sequence)
  std::set<int> blocked_nodes_;

  mutable std::mutex mutex_;
  std::unique_ptr<SimulatedRobot> robot_;
  uint64_t frame_seq_ = 0;
  // Motions so far (PTZ commands taken, drives) and drives alone: a frame's noise is drawn from
  // the first, a scan's from the second (the head does not move the laser), so what the sensors
  // give for a scripted run does not depend on how many free-running frames and scans the wall
  // clock let in between, nor on how fast the process ran.
  uint64_t motions_ = 0;
  uint64_t drives_ = 0;
  uint32_t goal_id_ = 0;
  uint8_t base_status_ = lookout_msgs::msg::BaseState::IDLE;

  std::shared_ptr<runtime::Publisher<sensor_msgs::msg::Image>> image_pub_;
  std::shared_ptr<runtime::Publisher<lookout_msgs::msg::CameraFrameInfo>> frame_info_pub_;
  std::shared_ptr<runtime::Publisher<sensor_msgs::msg::CameraInfo>> camera_info_pub_;
  std::shared_ptr<runtime::Publisher<lookout_msgs::msg::PtzState>> ptz_state_pub_;
  std::shared_ptr<runtime::Publisher<std_msgs::msg::String>> ptz_error_pub_;
  std::shared_ptr<runtime::Publisher<sensor_msgs::msg::LaserScan>> scan_pub_;
  std::shared_ptr<runtime::Publisher<lookout_msgs::msg::BaseState>> base_state_pub_;
  std::shared_ptr<runtime::Publisher<nav_msgs::msg::OccupancyGrid>> map_pub_;
  std::shared_ptr<runtime::Publisher<lookout_msgs::msg::NavGraph>> graph_pub_;
  std::shared_ptr<runtime::Publisher<octomap_msgs::msg::Octomap>> octomap_pub_;
  std::shared_ptr<runtime::Publisher<std_msgs::msg::String>> ground_truth_pub_;
  std::shared_ptr<runtime::Subscription<lookout_msgs::msg::PtzCommand>> ptz_sub_;
  std::shared_ptr<runtime::Subscription<lookout_msgs::msg::NavGoal>> goal_sub_;
  std::shared_ptr<runtime::Subscription<builtin_interfaces::msg::Duration>> wait_sub_;
  std::shared_ptr<runtime::Timer> camera_timer_;
  std::shared_ptr<runtime::Timer> scan_timer_;
  std::shared_ptr<runtime::Timer> state_timer_;
  std::optional<NodeReservations> reservations_;  // absent: reservation off
  struct Drive {
    uint32_t goal_id = 0;
    int node = -1;
    std::optional<double> heading;  // a pose goal's, turned to on arrival
    RobotSnapshot before;
    double last_step = 0.0;   // wall seconds
    double want_since = 0.0;  // wall seconds the next node was first published as wanted
    std::string waiting;      // why it waits; empty while it drives
    bool aside = false;       // stepping aside out of a ring: the goal is taken up again after
    int steps_aside = 0;
    int left = -1;  // the node it stepped aside from, which the other robot enters
  };
  std::optional<Drive> drive_;
  std::vector<int32_t> reserved_;               // as last published
  double reserved_at_ = -1e300;                 // wall seconds
  std::set<std::string> ignored_reservations_;  // each malformed kind logged once
  std::shared_ptr<runtime::Publisher<lookout_msgs::msg::NodeReservation>> reservation_pub_;
  std::shared_ptr<runtime::Subscription<lookout_msgs::msg::NodeReservation>> reservation_sub_;
  std::shared_ptr<runtime::Timer> drive_timer_;
  std::string ptz_error_;   // why the last PTZ command was rejected; empty once one is taken
  std::string base_error_;  // why the last goal failed
};

}  // namespace lookout::sim
