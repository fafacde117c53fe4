// The simulated pan/tilt/zoom head: validates commands against its limits (an out-of-range
// command is rejected and leaves an error state), and models motion time: pan and tilt move at
// constant angular speeds, zoom crosses its full range in a fixed time, all axes at once. Time
// advances only through advance(); settled() tells when the head has reached its target.
#pragma once

#include "drivers/sim/options.hpp"
#include "drivers/sim/pose.hpp"

#include <string>

namespace lookout::sim {

class PtzModel {
 public:
  // Starts at pan 0, tilt 0, the widest zoom. Throws std::invalid_argument on invalid options.
  explicit PtzModel(PtzOptions options);

  const PtzOptions& options() const { return options_; }

  // Sets a new target. Returns false and sets error() (the target unchanged) when a value is out
  // of range or not finite.
  bool command(const PtzPose& target);
  void advance(double dt);

  PtzPose current() const { return current_; }
  PtzPose target() const { return target_; }
  bool settled() const;
  double time_to_settle() const;
  const std::string& error() const { return error_; }  // empty after an accepted command
  double modeled_time() const { return modeled_time_; }

 private:
  PtzOptions options_;
  PtzPose current_;
  PtzPose target_;
  std::string error_;
  double modeled_time_ = 0.0;
};

}  // namespace lookout::sim
