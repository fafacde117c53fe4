// The robot's camera, described once: image size, field of view, zoom range, head limits and
// mount (paper section 1.2: a Canon VC-C4 on a PeopleBot), and the pinhole relations between
// them that the simulator, the planner and vision share. Plain values: no OpenCV, no DDS.
//
// `kPaperCamera` is the paper's camera; the simulator's, the planner's and vision's options take
// their defaults from it. At run time the search takes the live camera from the camera's
// sensor_msgs/CameraInfo and the head's lookout_msgs/PtzState instead.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

namespace lookout {

// Pinhole relations (square pixels, angles in radians). A zoom of z multiplies the focal length
// by z, i.e. divides tan(fov / 2) by z.
namespace pinhole {

// Focal length in pixels of an image `width_px` wide whose horizontal field of view is `hfov_rad`,
// at `zoom` times that.
inline double focal_length_px(double width_px, double hfov_rad, double zoom = 1.0) {
  return width_px / 2.0 / std::tan(hfov_rad / 2.0) * zoom;
}

// The field of view that `size_px` pixels span at focal length `focal_px`.
inline double fov_of(double size_px, double focal_px) {
  return 2.0 * std::atan(size_px / 2.0 / focal_px);
}

// A field of view `fov_rad` at `zoom` times the magnification it is given at.
inline double fov_at_zoom(double fov_rad, double zoom) {
  return 2.0 * std::atan(std::tan(fov_rad / 2.0) / zoom);
}

// The vertical field of view of a `width_px` x `height_px` image whose horizontal one is
// `hfov_rad`, at `zoom` times that magnification.
inline double vertical_fov(double hfov_rad, double width_px, double height_px, double zoom = 1.0) {
  return 2.0 * std::atan(std::tan(hfov_rad / 2.0) * height_px / width_px / zoom);
}

// The zoom at which a field of view `fov_rad` (at zoom 1) narrows to `angle_rad`.
inline double zoom_for_fov(double fov_rad, double angle_rad) {
  return std::tan(fov_rad / 2.0) / std::tan(angle_rad / 2.0);
}

}  // namespace pinhole

struct CameraDescription {
  // Image size (pixels, square).
  int width_px = 320;
  int height_px = 240;
  // Horizontal field of view at zoom 1 (the widest), degrees; the vertical one follows from the
  // aspect ratio.
  double hfov_deg = 47.5;
  // Zoom range, as magnification (1 = widest).
  double zoom_min = 1.0;
  double zoom_max = 13.0;
  // Head limits, degrees: pan about the base's z axis (left positive), tilt up positive.
  double pan_min_deg = -100.0;
  double pan_max_deg = 100.0;
  double tilt_min_deg = -30.0;
  double tilt_max_deg = 90.0;
  // Optical centre above the floor and ahead of the base centre, metres.
  double mount_height_m = 1.0;
  double mount_forward_m = 0.0;

  // Degrees to radians, deg * pi / 180 in that order (as vision and the renderer compute them).
  static constexpr double rad(double deg) { return deg * std::numbers::pi / 180.0; }

  // Horizontal field of view at zoom 1, radians.
  constexpr double hfov_rad() const { return rad(hfov_deg); }
  // Fields of view and focal length (pixels) at magnification `zoom`.
  double hfov_rad(double zoom) const { return pinhole::fov_at_zoom(hfov_rad(), zoom); }
  double vfov_rad(double zoom = 1.0) const {
    return pinhole::vertical_fov(hfov_rad(), width_px, height_px, zoom);
  }
  double focal_length_px(double zoom = 1.0) const {
    return pinhole::focal_length_px(width_px, hfov_rad(), zoom);
  }
  // The zoom whose horizontal (vertical) field of view is `angle_rad`, unclamped.
  double zoom_for_hfov(double angle_rad) const {
    return pinhole::zoom_for_fov(hfov_rad(), angle_rad);
  }
  double zoom_for_vfov(double angle_rad) const {
    return std::tan(hfov_rad() / 2.0) * height_px / width_px / std::tan(angle_rad / 2.0);
  }
  double clamp_zoom(double zoom) const { return std::clamp(zoom, zoom_min, zoom_max); }
  // Head limits in radians.
  constexpr double pan_min_rad() const { return rad(pan_min_deg); }
  constexpr double pan_max_rad() const { return rad(pan_max_deg); }
  constexpr double tilt_min_rad() const { return rad(tilt_min_deg); }
  constexpr double tilt_max_rad() const { return rad(tilt_max_deg); }

  bool operator==(const CameraDescription&) const = default;
};

// The paper's camera (section 1.2): 320 x 240, 47.5 degrees wide at 1x, zoom 1x to 13x, pan
// -100 to 100 and tilt -30 to 90 degrees, 1.0 m above the floor over the base's centre.
inline constexpr CameraDescription kPaperCamera{};

}  // namespace lookout
