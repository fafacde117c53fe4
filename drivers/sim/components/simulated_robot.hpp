// SimulatedRobot: the one simulated robot behind the driver components, on one modeled clock.
// It owns the world, the base, the PTZ head, the camera renderer and the laser. Nothing sleeps:
// a goal or a PTZ command is carried out at once, and the clock jumps by the time the motion
// would have taken (path length / speed, PTZ time to settle), so a search runs as fast as the
// machine allows and the clock reads the robot time it would have taken (docs/simulator.md).
// No DDS here; the Simulator component publishes what this reports.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "drivers/sim/base.hpp"
#include "drivers/sim/camera.hpp"
#include "drivers/sim/laser.hpp"
#include "drivers/sim/ptz.hpp"
#include "drivers/sim/world.hpp"

namespace lookout::sim {

// The robot's state at one instant of modeled time: what a frame, a scan or a state message
// taken now is stamped with.
struct RobotSnapshot {
  double time = 0.0;  // modeled seconds since the simulation started
  Pose2D base;
  int node = 0;  // last node reached
  double distance_travelled = 0.0;
  PtzPose ptz;
  bool ptz_settled = true;
  uint32_t ptz_command_id = 0;  // last PTZ command applied; 0 before any
  double horizontal_fov = 0.0;  // radians, at the current zoom
  double vertical_fov = 0.0;
};

// A PTZ command carried out: accepted (then the clock advanced by `duration` and the head is
// settled at the target) or rejected with the reason (nothing moved).
struct PtzOutcome {
  bool accepted = false;
  std::string error;
  double start_time = 0.0;  // modeled time the command was received
  double duration = 0.0;    // modeled seconds the head took to settle
};

// A base goal carried out: accepted (the robot is at the goal, the clock advanced by
// `duration`) or rejected with the reason (nothing moved).
struct GoalOutcome {
  bool accepted = false;
  std::string error;
  std::vector<int> path;  // node ids driven through
  double length = 0.0;    // metres
  double start_time = 0.0;
  double duration = 0.0;  // modeled seconds: length / speed
};

class SimulatedRobot {
 public:
  // Loads the world (throws WorldError with file:line:key) and builds its parts.
  explicit SimulatedRobot(const std::filesystem::path& world_file);
  explicit SimulatedRobot(World world);

  const World& world() const { return world_; }
  const CameraRenderer& camera() const { return camera_; }
  const LaserScanner& laser() const { return laser_; }
  const PtzModel& ptz() const { return ptz_; }
  const SimBase& base() const { return base_; }

  // Points the head (radians, magnification) and waits, in modeled time, until it settles.
  PtzOutcome command_ptz(const PtzPose& target, uint32_t command_id);
  // Drives to a graph node along the shortest path and waits, in modeled time, until arrival.
  GoalOutcome drive_to(int node);
  // Driving node by node (several robots, issue 27): the route to `node` (through none of
  // `avoid`), then one edge at a time; nothing moves before drive_to_next_node.
  GoalOutcome set_goal(int node, const std::set<int>& avoid = {});
  // Drives to the route's next node, waiting in modeled time until arrival; returns the seconds.
  double drive_to_next_node();
  void stop() { base_.stop(); }
  // Turns the base in place (a pose goal's heading).
  void face(double heading) { base_.face(heading); }
  // Lets modeled time pass without motion (a pause, or processing a caller wants counted).
  void wait(double seconds);
  // Modeled time passes with the base held at its node, its route kept (waiting for a node
  // another robot holds); the head settles meanwhile.
  void hold(double seconds);

  double time() const { return time_; }
  RobotSnapshot snapshot() const;

  // What the sensors see in a snapshot's state; `seed` drives the noise.
  cv::Mat render(const RobotSnapshot& s, uint64_t seed) const;
  std::vector<float> scan(const RobotSnapshot& s, uint64_t seed) const;

 private:
  void advance(double dt);

  World world_;
  CameraRenderer camera_;
  LaserScanner laser_;
  PtzModel ptz_;
  SimBase base_;
  double time_ = 0.0;
  uint32_t ptz_command_id_ = 0;
};

}  // namespace lookout::sim
