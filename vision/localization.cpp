#include "vision/localization.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

namespace lookout::vision {

Eigen::Vector3d pixel_ray(const CameraState& camera, const cv::Point2d& pixel,
                          const CameraModel& model) {
  const double f = model.focal_px(camera.zoom);
  const double xn = (pixel.x - model.width_px() / 2.0) / f;
  const double yn = (pixel.y - model.height_px() / 2.0) / f;
  const double cp = std::cos(camera.pan_rad), sp = std::sin(camera.pan_rad);
  const double ct = std::cos(camera.tilt_rad), st = std::sin(camera.tilt_rad);
  const Eigen::Vector3d forward(ct * cp, ct * sp, st);
  const Eigen::Vector3d right(sp, -cp, 0.0);
  const Eigen::Vector3d up(-st * cp, -st * sp, ct);
  return forward + xn * right - yn * up;  // image y grows downwards
}

Eigen::Vector3d localize_object(const RobotPose& robot, const CameraMount& mount,
                                const CameraState& camera, const cv::Point2d& pixel,
                                double distance_m, const CameraModel& model) {
  if (!(distance_m > 0.0)) throw std::invalid_argument("localization: distance must be positive");
  const Eigen::Vector3d in_base = mount.position_m + distance_m * pixel_ray(camera, pixel, model);
  const Eigen::AngleAxisd yaw(robot.yaw_rad, Eigen::Vector3d::UnitZ());
  return yaw * in_base + Eigen::Vector3d(robot.x_m, robot.y_m, 0.0);
}

Eigen::Vector3d camera_position(const RobotPose& robot, const CameraMount& mount) {
  const Eigen::AngleAxisd yaw(robot.yaw_rad, Eigen::Vector3d::UnitZ());
  return yaw * mount.position_m + Eigen::Vector3d(robot.x_m, robot.y_m, 0.0);
}

std::optional<Eigen::Vector3d> rest_on_floor(const Eigen::Vector3d& camera_m,
                                             const Eigen::Vector3d& estimate_m, double height_m,
                                             double max_bottom_m, double max_distance_change) {
  const double centre = height_m / 2.0;
  if (!(estimate_m.z() - centre < max_bottom_m) || !(height_m > 0.0)) return std::nullopt;
  const double drop = camera_m.z() - estimate_m.z();
  if (!(drop > 1e-6) || !(camera_m.z() > centre)) return std::nullopt;  // the ray must descend
  // The ray's parameter at the plane z = centre, the estimate being at 1.
  const double t = (camera_m.z() - centre) / drop;
  if (!(std::abs(t - 1.0) <= max_distance_change)) return std::nullopt;
  return camera_m + t * (estimate_m - camera_m);
}

CameraState point_camera_at(const CameraState& camera, const cv::Point2d& pixel, double zoom,
                            const CameraModel& model) {
  const Eigen::Vector3d ray = pixel_ray(camera, pixel, model);
  CameraState out;
  out.pan_rad = std::atan2(ray.y(), ray.x());
  out.tilt_rad = std::atan2(ray.z(), std::hypot(ray.x(), ray.y()));
  out.zoom = model.clamp_zoom(zoom);
  return out;
}

}  // namespace lookout::vision
