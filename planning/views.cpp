#include "planning/views.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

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

CandidateViews candidate_views(const std::vector<Eigen::Vector2d>& node_positions,
                               const std::vector<std::size_t>& nodes,
                               const std::vector<Eigen::Vector2d>& cell_centres,
                               const std::vector<ObjectConstraints>& objects,
                               const PlannerOptions& options) {
  const int n_dir = options.pan_directions;
  const double half_fov = options.horizontal_fov / 2.0;
  const std::size_t n_cells = cell_centres.size();
  if (objects.size() * n_cells > 0xffffffffULL)
    throw std::invalid_argument("candidate views: too many (object, cell) pairs for 32-bit ids");
  CandidateViews out;
  std::vector<std::vector<std::uint32_t>> per_dir(n_dir);
  for (std::size_t node : nodes) {
    const Eigen::Vector2d origin = node_positions[node];
    for (auto& v : per_dir) v.clear();
    // Object-major so each direction's pair ids come out ascending.
    for (std::size_t o = 0; o < objects.size(); ++o) {
      for (std::size_t k = 0; k < n_cells; ++k) {
        const Eigen::Vector2d d = cell_centres[k] - origin;
        const double dist = d.norm();
        if (dist == 0.0 || !objects[o].admits(dist)) continue;
        const double bearing = std::atan2(d.y(), d.x());
        const auto id = static_cast<std::uint32_t>(o * n_cells + k);
        if (options.views_per_pair > 1) {
          // Several views of a pair must come from different nodes (paper 5.4: a face is seen
          // from some directions only), so each node offers the pair in one direction only: the
          // one it is most central in.
          int best = -1;
          double best_off = half_fov + 1e-12;
          for (int dir = 0; dir < n_dir; ++dir) {
            const double off = std::abs(wrap_angle(bearing - candidate_pan(dir, n_dir)));
            if (off <= best_off) {
              best_off = off;
              best = dir;
            }
          }
          if (best >= 0) per_dir[best].push_back(id);
          continue;
        }
        for (int dir = 0; dir < n_dir; ++dir) {
          if (std::abs(wrap_angle(bearing - candidate_pan(dir, n_dir))) <= half_fov + 1e-12)
            per_dir[dir].push_back(id);
        }
      }
    }
    for (int dir = 0; dir < n_dir; ++dir) {
      if (per_dir[dir].empty()) continue;
      out.views.push_back({node, dir, candidate_pan(dir, n_dir)});
      out.pairs.push_back(per_dir[dir]);
    }
  }
  return out;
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
