#include "vision/zoom.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace lookout::vision {

ZoomRequirement required_magnification(double distance_m, double width_m, double height_m,
                                       cv::Size training_px, const CameraModel& camera) {
  if (!(distance_m > 0.0) || !(width_m > 0.0) || !(height_m > 0.0)) {
    throw std::invalid_argument("zoom: distance and object size must be positive");
  }
  if (training_px.width <= 0 || training_px.height <= 0) {
    throw std::invalid_argument("zoom: training image size must be positive");
  }
  const double alpha = 2.0 * std::atan(width_m / (2.0 * distance_m));
  const double beta = 2.0 * std::atan(height_m / (2.0 * distance_m));
  ZoomRequirement out;
  out.width_limited = static_cast<double>(camera.width_px()) / training_px.width <
                      static_cast<double>(camera.height_px()) / training_px.height;
  out.unclamped = out.width_limited ? camera.zoom_for_hfov(alpha) : camera.zoom_for_vfov(beta);
  out.magnification = camera.clamp_zoom(out.unclamped);
  return out;
}

}  // namespace lookout::vision
