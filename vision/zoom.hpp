// The pan/tilt/zoom camera as the vision library sees it (pinhole, field of view shrinking with
// zoom) and the magnification that makes an object fill the image (paper 3.4, Eq. 1 with the
// aspect rule).
#pragma once

#include <opencv2/core.hpp>

#include "vision/options.hpp"

namespace lookout::vision {

// Where the camera points and how far it is zoomed. Radians (REP 103): pan about the base's z axis,
// positive to the left; tilt positive up; zoom 1 = widest.
struct CameraState {
  double pan_rad = 0.0;
  double tilt_rad = 0.0;
  double zoom = 1.0;
};

// The camera's pinhole relations (common/camera.hpp) for the options' camera.
class CameraModel {
 public:
  explicit CameraModel(const VisionOptions& options) : camera_(options.camera()) {}
  explicit CameraModel(const CameraDescription& camera) : camera_(camera) {}
  const CameraDescription& description() const { return camera_; }
  int width_px() const { return camera_.width_px; }
  int height_px() const { return camera_.height_px; }
  // A zoom of z divides tan(fov / 2) by z (focal length times z).
  double hfov_rad(double zoom) const { return camera_.hfov_rad(zoom); }
  double vfov_rad(double zoom) const { return camera_.vfov_rad(zoom); }
  double focal_px(double zoom) const { return camera_.focal_length_px(zoom); }
  double clamp_zoom(double zoom) const { return camera_.clamp_zoom(zoom); }
  // Zoom whose horizontal (vertical) field of view is `angle_rad`.
  double zoom_for_hfov(double angle_rad) const { return camera_.zoom_for_hfov(angle_rad); }
  double zoom_for_vfov(double angle_rad) const { return camera_.zoom_for_vfov(angle_rad); }

 private:
  CameraDescription camera_;
};

struct ZoomRequirement {
  double magnification = 1.0;  // absolute zoom, clamped to the camera's range
  double unclamped = 1.0;
  bool width_limited = true;  // the aspect rule chose alpha (width) rather than beta (height)
};

// Eq. 1: alpha = 2 atan(W_real / 2D), beta = 2 atan(H_real / 2D); alpha is used when
// W_im / W_tr < H_im / H_tr (W_tr, H_tr: the object's size in its training image, pixels),
// otherwise beta. Throws std::invalid_argument on a non-positive distance or size.
ZoomRequirement required_magnification(double distance_m, double width_m, double height_m,
                                       cv::Size training_px, const CameraModel& camera);

}  // namespace lookout::vision
