// The planner's tuning parameters, with the paper's values as defaults (sections 1.2, 2.1, 3.2).
// Angles in radians, lengths in metres.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/camera.hpp"

namespace lookout::planning {

struct PlannerOptions {
  // Occupancy grid cell edge (2.1.1).
  double cell_size = 0.5;
  // Candidate pan directions per node, evenly spaced over a full turn (2.1.2).
  int pan_directions = 16;
  // Views that must cover each (object, cell) pair before it is removed (2.1.4). Above 1 they
  // come from as many different nodes, so the pair is seen from several directions (5.4).
  int views_per_pair = 1;
  // Beyond the paper, with views_per_pair > 1: the search goes in two passes. Pass 1 is a greedy
  // cover of every pair once over each room's chosen views, in every room; pass 2 the rest of
  // the chosen views, after it, so they look only for the objects pass 1 did not find and may
  // return to a node (docs/EVALUATION.md, issue 23). Off: the paper's one pass, each node's
  // views together.
  bool second_pass = false;
  // Cells closer than this to a view's node get tilt views (2.1.5).
  double tilt_distance = 2.0;
  // Lower and upper bounds of where objects may be, height above floor (2.1.5).
  double object_height_min = 0.0;
  double object_height_max = 2.0;
  // The camera (1.2): the paper's (common/camera.hpp) by default; with_camera below sets these
  // from a camera description. Camera height above the floor.
  double camera_height = kPaperCamera.mount_height_m;
  // Mechanical tilt range of the camera; tilt views are clamped to it. By default the full half
  // turn (the paper's views are not clamped); with_camera takes the head's.
  double tilt_min = -std::numbers::pi / 2.0;
  double tilt_max = std::numbers::pi / 2.0;
  // Image size in pixels.
  int image_width = kPaperCamera.width_px;
  int image_height = kPaperCamera.height_px;
  // Zoom range.
  double zoom_min = kPaperCamera.zoom_min;
  double zoom_max = kPaperCamera.zoom_max;
  // Horizontal field of view at zoom_min (the paper's is 1x); the vertical one follows from the
  // aspect ratio.
  double horizontal_fov = kPaperCamera.hfov_rad();
  // RFCH vote cell edge in pixels (3.2): the detection range ends where an object fills one cell.
  int vote_cell_pixels = 15;
  // How many vote cells the object's smaller side must span to be detected at 1x: the paper's 1
  // (3.2) by default. The launch files set 2, where Lookout's vision detects and localizes
  // reliably in the simulator (docs/EVALUATION.md, "The whole search").
  double detection_vote_cells = 1.0;
  // Beyond the paper: a location counts as seen from a node only if the head can hold the
  // object's centre in the frame at its final zoom (the one at which it fills the image, 3.4):
  // its elevation within [tilt_min - v/2, tilt_max + v/2], v that zoom's vertical field of view.
  // Needs the location's height, so only the OctoMap planner applies it (the grid planner's 2D
  // cells have none). Off by default (the paper assumes a head that reaches every tilt).
  bool tilt_at_final_zoom = false;
  // After the cover is chosen, drop views whose pairs all stay covered without them (a
  // post-pass on top of the paper's greedy; never adds views, never uncovers a pair).
  bool prune_redundant_views = true;
  // Then local search: add an unchosen view when it makes two or more chosen ones redundant.
  // Brings greedy to within a few percent of the ILP optimum (docs/BENCHMARKS.md).
  bool improve_by_swaps = true;
  // Also cover free cells (not only occupied ones, where objects rest on structures).
  bool cover_free_cells = false;

  // Vertical field of view at zoom_min, from the horizontal one and the image aspect ratio.
  double vertical_fov() const {
    return pinhole::vertical_fov(horizontal_fov, image_width, image_height);
  }
  // Vertical field of view at magnification `zoom` (at least zoom_min).
  double vertical_fov_at(double zoom) const {
    return pinhole::fov_at_zoom(vertical_fov(), std::max(zoom, zoom_min) / zoom_min);
  }
  // Focal length in pixels at zoom_min (square pixels).
  double focal_length_pixels() const {
    return pinhole::focal_length_px(image_width, horizontal_fov);
  }

  // Throws std::invalid_argument naming the first bad key and its allowed range.
  void validate() const;
};

// `base` with the camera of `camera`: image size, field of view at its widest zoom, height, zoom
// range and tilt limits (within the half turn the planner's tilts span).
PlannerOptions with_camera(PlannerOptions base, const CameraDescription& camera);

}  // namespace lookout::planning
