#include "planning/object_constraints.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_set>

namespace lookout::planning {
namespace {

std::string fmt(double v) {
  std::string s = std::to_string(v);
  while (s.size() > 1 && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

void check_interval(const std::string& name, const char* what, double lo, double hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || lo < 0.0)
    throw std::invalid_argument("object '" + name + "': " + what + " distances must be finite" +
                                " and non-negative, got [" + fmt(lo) + ", " + fmt(hi) + "] m");
  if (lo > hi)
    throw std::invalid_argument("object '" + name + "': " + what + " min distance " + fmt(lo) +
                                " m is above its max distance " + fmt(hi) + " m");
}

}  // namespace

double ObjectConstraints::min_distance() const {
  return std::max(detection_min, recognition_min);
}
double ObjectConstraints::max_distance() const {
  return std::min(detection_max, recognition_max);
}

double ObjectConstraints::final_zoom(double distance, const PlannerOptions& options) const {
  if (recognition_min <= 0.0) return options.zoom_max;
  return std::clamp(options.zoom_min * distance / recognition_min, options.zoom_min,
                    options.zoom_max);
}

bool ObjectConstraints::tilt_reachable(double elevation, double distance,
                                       const PlannerOptions& options) const {
  const double half = options.vertical_fov_at(final_zoom(distance, options)) / 2.0;
  return elevation >= options.tilt_min - half - 1e-12 &&
         elevation <= options.tilt_max + half + 1e-12;
}

double fill_image_distance(double width, double height, double zoom,
                           const PlannerOptions& options) {
  const double f = options.focal_length_pixels() * zoom / options.zoom_min;
  return std::max(width * f / options.image_width, height * f / options.image_height);
}

ObjectConstraints compute_constraints(const ObjectModel& object, const PlannerOptions& options) {
  if (!(std::isfinite(object.width) && object.width > 0.0 && std::isfinite(object.height) &&
        object.height > 0.0))
    throw std::invalid_argument("object '" + object.name +
                                "': width and height must be > 0 m, got " + fmt(object.width) +
                                " x " + fmt(object.height));
  ObjectConstraints c;
  c.recognition_min = fill_image_distance(object.width, object.height, options.zoom_min, options);
  c.recognition_max = fill_image_distance(object.width, object.height, options.zoom_max, options);
  // RFCH needs the whole object in the unzoomed image, and at least one vote cell of it.
  c.detection_min = c.recognition_min;
  c.detection_max = std::min(object.width, object.height) * options.focal_length_pixels() /
                    (options.vote_cell_pixels * options.detection_vote_cells);
  if (object.detection_min) c.detection_min = *object.detection_min;
  if (object.detection_max) c.detection_max = *object.detection_max;
  if (object.recognition_min) c.recognition_min = *object.recognition_min;
  if (object.recognition_max) c.recognition_max = *object.recognition_max;
  check_interval(object.name, "detection", c.detection_min, c.detection_max);
  check_interval(object.name, "recognition", c.recognition_min, c.recognition_max);
  if (c.min_distance() > c.max_distance())
    throw std::invalid_argument("object '" + object.name + "': detection [" + fmt(c.detection_min) +
                                ", " + fmt(c.detection_max) + "] m and recognition [" +
                                fmt(c.recognition_min) + ", " + fmt(c.recognition_max) +
                                "] m intervals do not overlap");
  return c;
}

std::vector<ObjectConstraints> compute_constraints(const std::vector<ObjectModel>& objects,
                                                   const PlannerOptions& options) {
  std::unordered_set<std::string> names;
  std::vector<ObjectConstraints> out;
  out.reserve(objects.size());
  for (std::size_t i = 0; i < objects.size(); ++i) {
    if (objects[i].name.empty())
      throw std::invalid_argument("object " + std::to_string(i) + ": empty name");
    if (!names.insert(objects[i].name).second)
      throw std::invalid_argument("object '" + objects[i].name + "': duplicate name");
    out.push_back(compute_constraints(objects[i], options));
  }
  return out;
}

}  // namespace lookout::planning
