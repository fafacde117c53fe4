// Parameters of the simulated robot's sensors and actuators (paper section 1.2): one plain struct
// per piece with the paper's values as defaults, each validated in one place (`validate`), which
// names the offending key and its allowed range. The world file may override any of them.
#pragma once

#include <optional>
#include <string>

#include "common/camera.hpp"

namespace lookout::sim {

// A validation failure of one option: `key` is the option's name as written in the world file.
struct OptionError {
  std::string key;
  std::string message;
};

// The rendered camera (Canon VC-C4R on the paper's PeopleBot): the paper's camera
// (common/camera.hpp) by default; camera_description() below joins it with the head's limits.
struct CameraOptions {
  int width = kPaperCamera.width_px;        // pixels
  int height = kPaperCamera.height_px;      // pixels
  double hfov_deg = kPaperCamera.hfov_deg;  // horizontal field of view at 1x zoom; vertical
                                            // follows from the aspect ratio (square pixels)
  double mount_height = kPaperCamera.mount_height_m;    // optical centre above the floor, metres
  double mount_forward = kPaperCamera.mount_forward_m;  // ... ahead of the base centre, metres
  double noise_sigma = 2.0;                             // Gaussian sensor noise, 8-bit grey levels
  double blur_sigma = 0.5;           // Gaussian optical blur, pixels (0 disables)
  double lighting_variation = 0.04;  // per-frame gain drawn uniformly in [1-v, 1+v]
  std::optional<OptionError> validate() const;
};

// The pan/tilt/zoom head: limits and motion model.
struct PtzOptions {
  double pan_min_deg = kPaperCamera.pan_min_deg;
  double pan_max_deg = kPaperCamera.pan_max_deg;
  double tilt_min_deg = kPaperCamera.tilt_min_deg;
  double tilt_max_deg = kPaperCamera.tilt_max_deg;
  double zoom_min = kPaperCamera.zoom_min;
  double zoom_max = kPaperCamera.zoom_max;
  double pan_speed_deg_s = 90.0;
  double tilt_speed_deg_s = 90.0;
  double zoom_full_range_s = 2.0;  // time to go from zoom_min to zoom_max
  std::optional<OptionError> validate() const;
};

// The SICK laser range finder.
struct LaserOptions {
  double fov_deg = 180.0;
  int beams = 361;             // evenly spaced over fov, first beam at -fov/2 (right)
  double mount_height = 0.30;  // metres above the floor
  double mount_forward = 0.0;  // metres ahead of the base centre
  double range_min = 0.02;     // metres
  double range_max = 8.0;      // metres; no return beyond (reported as +inf)
  double noise_sigma = 0.005;  // Gaussian range noise, metres
  std::optional<OptionError> validate() const;
};

// The differential-drive base, driving along navigation graph edges.
struct BaseOptions {
  double speed = 0.5;  // metres per second along an edge
  std::optional<OptionError> validate() const;
};

// Node reservation between robots in one world (issue 27; drivers/sim/reservations.hpp). Wall
// seconds: each robot's modeled clock is its own, so robots can only agree on the wall clock.
struct ReservationOptions {
  double timeout = 3.0;  // a robot not heard for this long holds nothing
  double period = 1.0;   // a robot's reservation is published again this often (and on change)
  // A robot enters a node only once its want of it has been out this long, so two robots that
  // want a free node at once hear each other first (loopback latency is well under half of it).
  double settle = 0.1;
  std::optional<OptionError> validate() const;
};

// The camera these describe: image, field of view and mount from `camera`, zoom range and head
// limits from `head`.
inline CameraDescription camera_description(const CameraOptions& camera, const PtzOptions& head) {
  CameraDescription c;
  c.width_px = camera.width;
  c.height_px = camera.height;
  c.hfov_deg = camera.hfov_deg;
  c.mount_height_m = camera.mount_height;
  c.mount_forward_m = camera.mount_forward;
  c.zoom_min = head.zoom_min;
  c.zoom_max = head.zoom_max;
  c.pan_min_deg = head.pan_min_deg;
  c.pan_max_deg = head.pan_max_deg;
  c.tilt_min_deg = head.tilt_min_deg;
  c.tilt_max_deg = head.tilt_max_deg;
  return c;
}

}  // namespace lookout::sim
