#include "vision/zoom.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace lookout::vision {

CameraModel::CameraModel(const VisionOptions& options)
    : width_(options.image_width_px),
      height_(options.image_height_px),
      tan_half_h1_(std::tan(options.hfov_at_1x_deg * std::numbers::pi / 360.0)),
      min_zoom_(options.min_zoom),
      max_zoom_(options.max_zoom) {}

double CameraModel::hfov_rad(double zoom) const {
  return 2.0 * std::atan(tan_half_h1_ / zoom);
}

double CameraModel::vfov_rad(double zoom) const {
  return 2.0 * std::atan(tan_half_h1_ * height_ / width_ / zoom);
}

double CameraModel::focal_px(double zoom) const {
  return width_ / 2.0 / tan_half_h1_ * zoom;
}

double CameraModel::clamp_zoom(double zoom) const {
  return std::clamp(zoom, min_zoom_, max_zoom_);
}

double CameraModel::zoom_for_hfov(double angle_rad) const {
  return tan_half_h1_ / std::tan(angle_rad / 2.0);
}

double CameraModel::zoom_for_vfov(double angle_rad) const {
  return tan_half_h1_ * height_ / width_ / std::tan(angle_rad / 2.0);
}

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
