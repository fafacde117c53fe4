// Where a recognized object is in the map (paper 3.5): from the robot pose, the camera's pan and
// tilt, the object's position in the image and its distance. Also the inverse used to point the
// camera at a zoom window. Frames: map, base_link (x forward, y left, z up), camera (REP 105).
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>

#include "vision/zoom.hpp"

namespace lookout::vision {

struct RobotPose {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
};

// The pan/tilt centre in base_link (paper 1.2: about 1 m above the floor).
struct CameraMount {
  Eigen::Vector3d position_m{0.0, 0.0, 1.0};
};

// Ray through pixel (u, v) in base_link, scaled so its component along the optical axis is 1.
Eigen::Vector3d pixel_ray(const CameraState& camera, const cv::Point2d& pixel,
                          const CameraModel& model);

// `distance_m` is the depth along the optical axis, as the distance equations give it.
Eigen::Vector3d localize_object(const RobotPose& robot, const CameraMount& mount,
                                const CameraState& camera, const cv::Point2d& pixel,
                                double distance_m, const CameraModel& model);

// Where the camera centre is in the map.
Eigen::Vector3d camera_position(const RobotPose& robot, const CameraMount& mount);

// An object `height_m` tall standing on the floor, seen at `estimate_m` from `camera_m`: the point
// of that ray at half its height, when the estimate's bottom (estimate z - height / 2) is below
// `max_bottom_m` and that point lies within `max_distance_change` of the estimate's distance
// along the ray (a fraction); nullopt otherwise (the ray does not descend, or the object is not
// on the floor).
std::optional<Eigen::Vector3d> rest_on_floor(const Eigen::Vector3d& camera_m,
                                             const Eigen::Vector3d& estimate_m, double height_m,
                                             double max_bottom_m, double max_distance_change);

// Pan and tilt that put `pixel` of an image taken with `camera` at the image centre, and `zoom`.
CameraState point_camera_at(const CameraState& camera, const cv::Point2d& pixel, double zoom,
                            const CameraModel& model);

}  // namespace lookout::vision
