#include "planning/views.hpp"

#include <cmath>
#include <numbers>

namespace lookout::planning {

double wrap_angle(double a) {
  const double two_pi = 2.0 * std::numbers::pi;
  a = std::fmod(a, two_pi);
  if (a <= -std::numbers::pi) a += two_pi;
  if (a > std::numbers::pi) a -= two_pi;
  return a;
}

double candidate_pan(int k, int n) {
  return wrap_angle(2.0 * std::numbers::pi * k / n);
}

bool in_field_of_view(const Eigen::Vector2d& origin, double pan, double half_fov,
                      const Eigen::Vector2d& target) {
  const Eigen::Vector2d d = target - origin;
  if (d.squaredNorm() == 0.0) return false;
  return std::abs(wrap_angle(std::atan2(d.y(), d.x()) - pan)) <= half_fov + 1e-12;
}

std::vector<double> select_tilts(double mean_distance, const PlannerOptions& options) {
  const double v = options.vertical_fov();
  const double d = std::max(mean_distance, 1e-6);
  const double lower = std::atan2(options.object_height_min - options.camera_height, d);
  const double upper = std::atan2(options.object_height_max - options.camera_height, d);
  std::vector<double> tilts;
  // Upwards: each new view starts where the previous one ends.
  for (double edge = v / 2.0; edge < upper - 1e-9;) {
    const double tilt = std::min(edge + v / 2.0, options.tilt_max);
    if (tilt <= edge - v / 2.0 + 1e-12) break;
    tilts.push_back(tilt);
    if (tilt == options.tilt_max) break;
    edge = tilt + v / 2.0;
  }
  for (double edge = -v / 2.0; edge > lower + 1e-9;) {
    const double tilt = std::max(edge - v / 2.0, options.tilt_min);
    if (tilt >= edge + v / 2.0 - 1e-12) break;
    tilts.push_back(tilt);
    if (tilt == options.tilt_min) break;
    edge = tilt - v / 2.0;
  }
  return tilts;
}

}  // namespace lookout::planning
