// Occupancy grid for view planning (paper 2.1.1): rasterized from the line map (a cell is occupied
// when a feature crosses it) or built from laser scans at known poses (ray casting: cells a beam
// passes are free, the cell it ends in is hit). Occupied cells do not block the camera's view here.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "planning/map.hpp"

namespace lookout::planning {

enum class CellState : std::uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };

// Grid of square cells. Cell (i, j) spans [origin + (i, j) * resolution, + resolution) in x and y;
// the grid is laid so that cell centres fall on multiples of the resolution.
class OccupancyGrid {
 public:
  OccupancyGrid() = default;
  // Covers `box` plus a one cell margin. Throws std::invalid_argument on resolution <= 0.
  OccupancyGrid(const BoundingBox& box, double resolution, CellState fill);
  // Exactly `width` x `height` cells from the corner `origin` (a saved map's own raster). Throws
  // std::invalid_argument on resolution <= 0, a non-finite origin or a negative size.
  OccupancyGrid(const Eigen::Vector2d& origin, double resolution, int width, int height,
                CellState fill);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_; }
  const Eigen::Vector2d& origin() const { return origin_; }
  std::size_t size() const { return cells_.size(); }

  std::size_t index(int i, int j) const { return static_cast<std::size_t>(j) * width_ + i; }
  int column(std::size_t index) const { return static_cast<int>(index % width_); }
  int row(std::size_t index) const { return static_cast<int>(index / width_); }
  bool in_bounds(int i, int j) const { return i >= 0 && j >= 0 && i < width_ && j < height_; }
  // Cell containing p (floor), or nullopt outside the grid.
  std::optional<std::size_t> cell_at(const Eigen::Vector2d& p) const;
  Eigen::Vector2d centre(std::size_t index) const;

  CellState state(std::size_t index) const { return cells_[index]; }
  void set_state(std::size_t index, CellState s) { cells_[index] = s; }
  bool occupied(std::size_t index) const { return cells_[index] == CellState::kOccupied; }
  std::vector<std::size_t> occupied_cells() const;
  std::vector<std::size_t> cells_in_state(CellState s) const;

  // Cells crossed by the segment a-b, in order from a (grid traversal; the part outside the grid
  // is skipped).
  std::vector<std::size_t> traverse(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;

 private:
  Eigen::Vector2d origin_{0.0, 0.0};
  double resolution_ = 0.0;
  int width_ = 0;
  int height_ = 0;
  std::vector<CellState> cells_;
};

// Occupied where a line feature crosses a cell, free elsewhere.
OccupancyGrid rasterize(const LineMap& map, double resolution);

// One planar laser scan at a known sensor pose in the map frame (sensor_msgs/LaserScan style).
struct LaserScan {
  Eigen::Vector2d position{0.0, 0.0};
  double yaw = 0.0;
  double angle_min = 0.0;
  double angle_increment = 0.0;
  double range_max = 0.0;
  // Beam ranges; a range >= range_max or non-finite is a miss (free up to range_max).
  std::vector<double> ranges;
};

// Ray casts every beam. A cell is occupied when its hit count reaches its pass count (and is at
// least one), free when only passed, unknown when never seen. The grid spans `bounds`.
OccupancyGrid from_laser_scans(const std::vector<LaserScan>& scans, const BoundingBox& bounds,
                               double resolution);

}  // namespace lookout::planning
