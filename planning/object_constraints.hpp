// Object distance constraints (paper 2.1.3 and 3.2): from an object's size, the camera's field of
// view, its zoom range and the RFCH vote cell size, the distance intervals in which the object can
// be detected (at no zoom) and recognized (with zoom). The planner only plans an object for cells
// inside both intervals.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "planning/options.hpp"

namespace lookout::planning {

// A sought object. Width and height (metres) are those of its bounding box facing the camera.
// Any of the four distances may be set by the user, replacing the computed value.
struct ObjectModel {
  std::string name;
  double width = 0.0;
  double height = 0.0;
  // A unique object is removed from the plan once found (2.1.4).
  bool unique = true;
  std::optional<double> detection_min;
  std::optional<double> detection_max;
  std::optional<double> recognition_min;
  std::optional<double> recognition_max;
};

struct ObjectConstraints {
  // Detection: from where the object fits in the 1x image, to where it shrinks to one vote cell.
  double detection_min = 0.0;
  double detection_max = 0.0;
  // Recognition: from where it fills the image at minimum zoom to where it fills it at maximum.
  double recognition_min = 0.0;
  double recognition_max = 0.0;
  // The interval the planner uses: detectable at 1x and then recognizable by zooming.
  double min_distance() const;
  double max_distance() const;
  bool admits(double distance) const {
    return distance >= min_distance() && distance <= max_distance();
  }
  // The zoom at which the object fills the image at `distance` (the final zoom of 3.4): distance
  // over recognition_min times zoom_min, within the zoom range.
  double final_zoom(double distance, const PlannerOptions& options) const;
  // Whether a head within [tilt_min, tilt_max] can hold the object's centre, at `elevation` (rad,
  // above the camera's horizontal plane) and `distance`, in the frame at its final zoom.
  bool tilt_reachable(double elevation, double distance, const PlannerOptions& options) const;
};

// Distance at which an object of the given size just fills the image at magnification `zoom`
// (the larger of the width- and height-limited distances, as in section 3.4).
double fill_image_distance(double width, double height, double zoom, const PlannerOptions& options);

// Computes the constraints, applying the user's overrides. Throws std::invalid_argument naming the
// object when its size is not positive or an interval is empty (a min above its max).
ObjectConstraints compute_constraints(const ObjectModel& object, const PlannerOptions& options);

// Constraints of every object, in order; also rejects duplicate or empty names.
std::vector<ObjectConstraints> compute_constraints(const std::vector<ObjectModel>& objects,
                                                   const PlannerOptions& options);

}  // namespace lookout::planning
