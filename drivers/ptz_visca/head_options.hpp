// The head's units: VISCA positions to Lookout's degrees and magnifications, and back.
//
// Lookout's pan is left positive and its tilt up positive (common/camera.hpp); VISCA's pan is
// right positive and its tilt up positive (image flip off), so pan changes sign by default.
#pragma once

#include <cstdint>
#include <vector>

namespace lookout::visca {

// One entry of the camera's zoom table: a CAM_Zoom position and the magnification it gives.
struct ZoomPoint {
  std::uint16_t position = 0;
  double magnification = 1.0;
};

struct ViscaHeadOptions {
  // The camera's VISCA address on its chain (1 when it is the only one).
  int address = 1;
  // Degrees per position unit. The Sony EVI-D70's command list: pan F725h..08DBh is -170..+170
  // degrees, tilt FE70h..04B0h is -30..+90, 0.075 degrees a unit on both axes (many VISCA
  // clones copy it; an EVI-D80/D90 in its native mode is finer).
  double pan_deg_per_unit = 0.075;
  double tilt_deg_per_unit = 0.075;
  // VISCA pans right for positive units; Lookout's pan is left positive.
  bool invert_pan = true;
  // A ceiling-mounted camera with image flip on tilts the other way.
  bool invert_tilt = false;
  // Limits in Lookout's degrees (the EVI-D70's travel); commands are clamped to them.
  double pan_min_deg = -170.0;
  double pan_max_deg = 170.0;
  double tilt_min_deg = -30.0;
  double tilt_max_deg = 90.0;
  // Pan-tiltDrive speeds (01 slowest; the EVI-D70's fastest by default).
  int pan_speed = 0x18;
  int tilt_speed = 0x17;
  // CAM_Zoom positions (0000h wide end .. 4000h optical tele end) and their magnifications,
  // interpolated linearly between entries. The default holds only the EVI-D70's two optical ends
  // (1x, 18x); magnification is not linear in the position, so a lab enters its camera's table
  // (its technical manual lists one, or measure the field of view at a few positions).
  std::vector<ZoomPoint> zoom_table = {{0x0000, 1.0}, {0x4000, 18.0}};

  // The magnification at the table's tele end.
  double max_zoom() const;
  // Throws std::invalid_argument naming the first bad key and its range.
  void validate() const;
};

// Degrees (Lookout's) to position units, clamped to the limits; and back. The options must be
// valid.
std::int16_t pan_units(const ViscaHeadOptions& options, double pan_deg);
std::int16_t tilt_units(const ViscaHeadOptions& options, double tilt_deg);
double pan_degrees(const ViscaHeadOptions& options, std::int16_t units);
double tilt_degrees(const ViscaHeadOptions& options, std::int16_t units);

// Magnification to CAM_Zoom position, clamped to 1..max_zoom; and a position (clamped to the
// table) to its magnification.
std::uint16_t zoom_position(const ViscaHeadOptions& options, double magnification);
double zoom_magnification(const ViscaHeadOptions& options, std::uint16_t position);

}  // namespace lookout::visca
