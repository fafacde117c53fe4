// The simulated SICK laser: a horizontal fan of beams at the laser's mount height, ray cast in 2D
// against walls and against every box (furniture, object) whose vertical extent crosses that
// height. Ranges follow sensor_msgs/LaserScan: beam i at angle_min + i * angle_increment
// (radians, counter-clockwise from the robot's heading), +inf for no return within range_max.
#pragma once

#include "drivers/sim/options.hpp"
#include "drivers/sim/pose.hpp"
#include "drivers/sim/ray_grid.hpp"
#include "drivers/sim/world.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <vector>

namespace lookout::sim {

class LaserScanner {
 public:
  // Throws std::invalid_argument if `options` do not validate.
  LaserScanner(const World& world, LaserOptions options);

  const LaserOptions& options() const { return options_; }
  double angle_min() const;
  double angle_increment() const;

  // One scan from the robot pose; `seed` drives the range noise.
  std::vector<float> scan(const Pose2D& robot, std::uint64_t seed = 0) const;

 private:
  struct Segment {
    Eigen::Vector2d a, b;
  };
  LaserOptions options_;
  std::vector<Segment> segments_;
  std::optional<RayGrid> grid_;  // the segments by floor cell: a beam tests those near its path
};

}  // namespace lookout::sim
