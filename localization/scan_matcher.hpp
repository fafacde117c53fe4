// Pose refinement by matching one laser scan against the map (a correlative scan matcher over a
// likelihood field). A robot's localization (AMCL) is good to about 5 cm and 2 degrees; seen from
// 3 m, 2 degrees alone moves an object 10 cm. Where the robot stops to look, the laser is matched
// against the map once and the camera's sightings are placed from the refined pose.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "planning/occupancy_grid.hpp"

namespace lookout::localization {

struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;  // radians
};

// One planar scan in the sensor frame (sensor_msgs/LaserScan); the sensor sits `mount_forward`
// ahead of the base centre, facing forward.
struct Scan {
  double angle_min = 0.0;
  double angle_increment = 0.0;
  double range_min = 0.0;
  double range_max = 0.0;
  double mount_forward = 0.0;
  std::vector<float> ranges;  // non-finite or outside [range_min, range_max): no return
};

struct ScanMatchOptions {
  // The window searched around the estimate: four sigmas of AMCL's usual 5 cm and 2 degrees.
  double window_xy_m = 0.20;
  double window_theta_deg = 8.0;
  // The coarse grid over the window; the best cell is then refined by halving steps.
  double coarse_step_xy_m = 0.02;
  double coarse_step_theta_deg = 0.5;
  double refined_step_xy_m = 0.002;
  // Likelihood field: a beam end `d` metres from the nearest occupied cell scores exp(-d^2/2s^2).
  double hit_sigma_m = 0.05;
  // A beam end within this of the map is an inlier; a match needs this share of the returns.
  double inlier_distance_m = 0.08;
  double min_inlier_fraction = 0.6;
  int min_returns = 30;
  // The match is refused where the scan does not pin the pose down (a corridor seen along its
  // length, a single wall): the spread of good poses around the best one, in metres and degrees.
  double max_spread_xy_m = 0.03;
  double max_spread_theta_deg = 1.0;
  // Throws std::invalid_argument naming the first bad option.
  void validate() const;
};

// A map's occupied cells on its own raster: cell (i, j), row-major from (0, 0), is centred at
// first_centre + (i, j) * resolution.
struct OccupiedCells {
  Eigen::Vector2d first_centre{0.0, 0.0};
  double resolution = 0.05;
  int width = 0;
  int height = 0;
  std::vector<bool> occupied;
};

// Distance from every point of the map to its nearest occupied cell, in metres.
class LikelihoodField {
 public:
  // Throws std::invalid_argument when `occupied` does not hold width x height cells or the
  // resolution is not positive.
  explicit LikelihoodField(const OccupiedCells& cells);
  explicit LikelihoodField(const planning::OccupancyGrid& grid);
  // Bilinear between cell centres; far (`max_distance()`) outside the grid.
  double distance(const Eigen::Vector2d& p) const;
  double max_distance() const { return max_distance_; }
  bool empty() const { return width_ == 0; }

 private:
  Eigen::Vector2d origin_{0.0, 0.0};  // centre of cell (0, 0)
  double resolution_ = 1.0;
  int width_ = 0;
  int height_ = 0;
  double max_distance_ = 1.0;
  std::vector<float> distance_;
};

struct ScanMatch {
  bool accepted = false;
  std::string reason;  // why it was refused, or empty
  Pose2D pose;         // the refined pose where accepted, else the estimate
  int returns = 0;     // beams with a return
  int inliers_before = 0;
  int inliers = 0;
  double spread_xy_m = 0.0;
  double spread_theta_deg = 0.0;
  std::string describe() const;
};

// Searches the window around `estimate` for the pose under which `scan` best fits the map.
ScanMatch match_scan(const LikelihoodField& field, const Scan& scan, const Pose2D& estimate,
                     const ScanMatchOptions& options);

// A point measured in the frame of `measured_from` placed again from `corrected` (the rigid
// change between the two poses applied to it).
Eigen::Vector3d correct_point(const Eigen::Vector3d& point, const Pose2D& measured_from,
                              const Pose2D& corrected);

}  // namespace lookout::localization
