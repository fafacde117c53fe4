#include "planning/occupancy_grid.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace lookout::planning {

OccupancyGrid::OccupancyGrid(const BoundingBox& box, double resolution, CellState fill)
    : resolution_(resolution) {
  if (!(std::isfinite(resolution) && resolution > 0.0))
    throw std::invalid_argument("occupancy grid: cell size " + std::to_string(resolution) +
                                " m must be > 0");
  if (!box.min.allFinite() || !box.max.allFinite())
    throw std::invalid_argument("occupancy grid: non-finite bounds");
  const double r = resolution;
  origin_ = Eigen::Vector2d((std::floor(box.min.x() / r + 0.5) - 1.0) * r - r / 2.0,
                            (std::floor(box.min.y() / r + 0.5) - 1.0) * r - r / 2.0);
  width_ = static_cast<int>(std::floor((box.max.x() - origin_.x()) / r)) + 2;
  height_ = static_cast<int>(std::floor((box.max.y() - origin_.y()) / r)) + 2;
  const double cells = static_cast<double>(width_) * height_;
  if (cells > 4e8)
    throw std::invalid_argument("occupancy grid: " + std::to_string(cells) +
                                " cells; use a larger cell size");
  cells_.assign(static_cast<std::size_t>(width_) * height_, fill);
}

OccupancyGrid::OccupancyGrid(const Eigen::Vector2d& origin, double resolution, int width,
                             int height, CellState fill)
    : origin_(origin), resolution_(resolution), width_(width), height_(height) {
  if (!(std::isfinite(resolution) && resolution > 0.0))
    throw std::invalid_argument("occupancy grid: cell size " + std::to_string(resolution) +
                                " m must be > 0");
  if (!origin.allFinite()) throw std::invalid_argument("occupancy grid: non-finite origin");
  if (width < 0 || height < 0 || static_cast<double>(width) * height > 4e8)
    throw std::invalid_argument("occupancy grid: " + std::to_string(width) + " x " +
                                std::to_string(height) + " cells");
  cells_.assign(static_cast<std::size_t>(width_) * height_, fill);
}

std::optional<std::size_t> OccupancyGrid::cell_at(const Eigen::Vector2d& p) const {
  const double fi = std::floor((p.x() - origin_.x()) / resolution_);
  const double fj = std::floor((p.y() - origin_.y()) / resolution_);
  if (!(fi >= 0 && fj >= 0 && fi < width_ && fj < height_)) return std::nullopt;
  return index(static_cast<int>(fi), static_cast<int>(fj));
}

Eigen::Vector2d OccupancyGrid::centre(std::size_t idx) const {
  return origin_ +
         Eigen::Vector2d((column(idx) + 0.5) * resolution_, (row(idx) + 0.5) * resolution_);
}

std::vector<std::size_t> OccupancyGrid::cells_in_state(CellState s) const {
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < cells_.size(); ++k)
    if (cells_[k] == s) out.push_back(k);
  return out;
}

std::vector<std::size_t> OccupancyGrid::occupied_cells() const {
  return cells_in_state(CellState::kOccupied);
}

std::vector<std::size_t> OccupancyGrid::traverse(const Eigen::Vector2d& a,
                                                 const Eigen::Vector2d& b) const {
  // Amanatides-Woo grid walk in cell coordinates.
  std::vector<std::size_t> out;
  const Eigen::Vector2d pa = (a - origin_) / resolution_;
  const Eigen::Vector2d pb = (b - origin_) / resolution_;
  int i = static_cast<int>(std::floor(pa.x()));
  int j = static_cast<int>(std::floor(pa.y()));
  const int i_end = static_cast<int>(std::floor(pb.x()));
  const int j_end = static_cast<int>(std::floor(pb.y()));
  const Eigen::Vector2d d = pb - pa;
  const int step_i = d.x() > 0 ? 1 : (d.x() < 0 ? -1 : 0);
  const int step_j = d.y() > 0 ? 1 : (d.y() < 0 ? -1 : 0);
  const double inf = std::numeric_limits<double>::infinity();
  const double delta_i = step_i != 0 ? std::abs(1.0 / d.x()) : inf;
  const double delta_j = step_j != 0 ? std::abs(1.0 / d.y()) : inf;
  double t_i = step_i > 0   ? (std::floor(pa.x()) + 1.0 - pa.x()) * delta_i
               : step_i < 0 ? (pa.x() - std::floor(pa.x())) * delta_i
                            : inf;
  double t_j = step_j > 0   ? (std::floor(pa.y()) + 1.0 - pa.y()) * delta_j
               : step_j < 0 ? (pa.y() - std::floor(pa.y())) * delta_j
                            : inf;
  const int max_steps = std::abs(i_end - i) + std::abs(j_end - j) + 1;
  for (int n = 0; n < max_steps; ++n) {
    if (in_bounds(i, j)) out.push_back(index(i, j));
    if (i == i_end && j == j_end) break;
    if (t_i < t_j) {
      t_i += delta_i;
      i += step_i;
    } else {
      t_j += delta_j;
      j += step_j;
    }
  }
  return out;
}

OccupancyGrid rasterize(const LineMap& map, double resolution) {
  OccupancyGrid grid(map.bounds(), resolution, CellState::kFree);
  for (const auto& s : map.segments)
    for (std::size_t c : grid.traverse(s.a, s.b)) grid.set_state(c, CellState::kOccupied);
  return grid;
}

OccupancyGrid from_laser_scans(const std::vector<LaserScan>& scans, const BoundingBox& bounds,
                               double resolution) {
  OccupancyGrid grid(bounds, resolution, CellState::kUnknown);
  std::vector<std::uint32_t> hits(grid.size(), 0), passes(grid.size(), 0);
  for (std::size_t s = 0; s < scans.size(); ++s) {
    const auto& scan = scans[s];
    if (!scan.position.allFinite() || !std::isfinite(scan.yaw) ||
        !(std::isfinite(scan.range_max) && scan.range_max > 0.0))
      throw std::invalid_argument("laser scan " + std::to_string(s) +
                                  ": pose and range_max must be finite, range_max > 0");
    for (std::size_t k = 0; k < scan.ranges.size(); ++k) {
      const double angle =
          scan.yaw + scan.angle_min + static_cast<double>(k) * scan.angle_increment;
      const double r = scan.ranges[k];
      const bool hit = std::isfinite(r) && r >= 0.0 && r < scan.range_max;
      const double len = hit ? r : scan.range_max;
      const Eigen::Vector2d end =
          scan.position + len * Eigen::Vector2d(std::cos(angle), std::sin(angle));
      auto cells = grid.traverse(scan.position, end);
      const auto end_cell = grid.cell_at(end);
      for (std::size_t c : cells) {
        if (hit && end_cell && c == *end_cell) continue;
        ++passes[c];
      }
      if (hit && end_cell) ++hits[*end_cell];
    }
  }
  for (std::size_t c = 0; c < grid.size(); ++c) {
    if (hits[c] > 0 && hits[c] >= passes[c])
      grid.set_state(c, CellState::kOccupied);
    else if (passes[c] > 0 || hits[c] > 0)
      grid.set_state(c, CellState::kFree);
  }
  return grid;
}

}  // namespace lookout::planning
