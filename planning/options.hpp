// The planner's tuning parameters, with the paper's values as defaults (sections 1.2, 2.1, 3.2).
// Angles in radians, lengths in metres.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

namespace lookout::planning {

struct PlannerOptions {
  // Occupancy grid cell edge (2.1.1).
  double cell_size = 0.5;
  // Candidate pan directions per node, evenly spaced over a full turn (2.1.2).
  int pan_directions = 16;
  // Views that must cover each (object, cell) pair before it is removed (2.1.4). Above 1 they
  // come from as many different nodes, so the pair is seen from several directions (5.4).
  int views_per_pair = 1;
  // Cells closer than this to a view's node get tilt views (2.1.5).
  double tilt_distance = 2.0;
  // Lower and upper bounds of where objects may be, height above floor (2.1.5).
  double object_height_min = 0.0;
  double object_height_max = 2.0;
  // Camera height above the floor (1.2).
  double camera_height = 1.0;
  // Mechanical tilt range of the camera; tilt views are clamped to it.
  double tilt_min = -std::numbers::pi / 2.0;
  double tilt_max = std::numbers::pi / 2.0;
  // Image size in pixels (1.2).
  int image_width = 320;
  int image_height = 240;
  // Zoom range (1.2).
  double zoom_min = 1.0;
  double zoom_max = 13.0;
  // Horizontal field of view at zoom_min; the vertical one follows from the aspect ratio.
  double horizontal_fov = 47.5 * std::numbers::pi / 180.0;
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
    return 2.0 * std::atan(std::tan(horizontal_fov / 2.0) * image_height / image_width);
  }
  // Vertical field of view at magnification `zoom` (at least zoom_min).
  double vertical_fov_at(double zoom) const {
    return 2.0 * std::atan(std::tan(vertical_fov() / 2.0) * zoom_min / std::max(zoom, zoom_min));
  }
  // Focal length in pixels at zoom_min (square pixels).
  double focal_length_pixels() const {
    return image_width / (2.0 * std::tan(horizontal_fov / 2.0));
  }

  // Throws std::invalid_argument naming the first bad key and its allowed range.
  void validate() const;
};

}  // namespace lookout::planning
