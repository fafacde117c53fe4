#include "drivers/sim/components/simulated_robot.hpp"

#include <cmath>
#include <stdexcept>

namespace lookout::sim {

SimulatedRobot::SimulatedRobot(const std::filesystem::path& world_file)
    : SimulatedRobot(load_world(world_file)) {}

SimulatedRobot::SimulatedRobot(World world)
    : world_(std::move(world)),
      camera_(world_, world_.camera),
      laser_(world_, world_.laser),
      ptz_(world_.ptz),
      base_(world_, world_.base) {}

void SimulatedRobot::advance(double dt) {
  if (!(dt >= 0) || !std::isfinite(dt)) {
    throw std::invalid_argument("SimulatedRobot: modeled time must advance by a finite dt >= 0");
  }
  ptz_.advance(dt);
  base_.advance(dt);
  time_ += dt;
}

PtzOutcome SimulatedRobot::command_ptz(const PtzPose& target, uint32_t command_id) {
  PtzOutcome out;
  out.start_time = time_;
  if (!ptz_.command(target)) {
    out.error = ptz_.error();
    return out;
  }
  out.accepted = true;
  out.duration = ptz_.time_to_settle();
  advance(out.duration);
  // Rounding in speed * time may leave a sliver of motion; a nanosecond more covers it.
  if (!ptz_.settled()) advance(1e-9);
  ptz_command_id_ = command_id;
  return out;
}

GoalOutcome SimulatedRobot::drive_to(int node) {
  GoalOutcome out;
  out.start_time = time_;
  const GoalResult r = base_.set_goal(node);
  if (!r.accepted) {
    out.error = r.error;
    return out;
  }
  out.accepted = true;
  out.path = r.path;
  out.length = r.length;
  out.duration = base_.time_to_arrival();
  advance(out.duration);
  return out;
}

GoalOutcome SimulatedRobot::set_goal(int node, const std::set<int>& avoid) {
  GoalOutcome out;
  out.start_time = time_;
  const GoalResult r = base_.set_goal(node, avoid);
  out.accepted = r.accepted;
  out.error = r.error;
  out.path = r.path;
  out.length = r.length;
  out.duration = base_.time_to_arrival();
  return out;
}

double SimulatedRobot::drive_to_next_node() {
  const double dt = base_.time_to_next_node();
  advance(dt);
  return dt;
}

void SimulatedRobot::wait(double seconds) {
  advance(seconds);
}

void SimulatedRobot::hold(double seconds) {
  if (!(seconds >= 0) || !std::isfinite(seconds)) {
    throw std::invalid_argument("SimulatedRobot: modeled time must advance by a finite dt >= 0");
  }
  ptz_.advance(seconds);
  time_ += seconds;
}

RobotSnapshot SimulatedRobot::snapshot() const {
  RobotSnapshot s;
  s.time = time_;
  s.base = base_.pose();
  s.node = base_.current_node();
  s.distance_travelled = base_.distance_travelled();
  s.ptz = ptz_.current();
  s.ptz_settled = ptz_.settled();
  s.ptz_command_id = ptz_command_id_;
  s.horizontal_fov = camera_.horizontal_fov(s.ptz.zoom);
  s.vertical_fov = camera_.vertical_fov(s.ptz.zoom);
  return s;
}

cv::Mat SimulatedRobot::render(const RobotSnapshot& s, uint64_t seed) const {
  return camera_.render(s.base, s.ptz, seed);
}

std::vector<float> SimulatedRobot::scan(const RobotSnapshot& s, uint64_t seed) const {
  return laser_.scan(s.base, seed);
}

}  // namespace lookout::sim
