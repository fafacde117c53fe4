// The 2D map a mapping robot would build with its laser: the simulated laser (its own range,
// beams and mount height, world.laser) swept around the full circle at every navigation node,
// each beam's end cell occupied and the cells it passes free, the rest unknown. Walls at least
// as high as the laser and every box whose vertical extent crosses its height (a table, a shelf,
// an object standing on the floor) show as the laser sees them: their faces towards the nodes.
#pragma once

#include "drivers/sim/world.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace lookout::sim {

struct LaserMap {
  Eigen::Vector2d origin{0, 0};  // corner of cell (0, 0), metres, map frame
  double resolution = 0;         // cell size, metres
  int width = 0;
  int height = 0;
  // Row-major from the origin corner, as nav_msgs/OccupancyGrid: -1 unknown, 0 free, 100
  // occupied.
  std::vector<int8_t> cells;
  // The cell containing p, or -1 outside the grid.
  int8_t at(const Eigen::Vector2d& p) const;
};

// Scans at every node of world.graph, ceil(360 / fov) headings each, evenly spaced, so the fans
// cover the full circle. The beams are noise-free (a map builder averages the range noise out).
// Occupied wins over free; an end on a cell boundary (a wall on a multiple of the resolution)
// marks the cells on both sides; a beam with no return within range_max frees the cells up to it.
// The grid covers what the scans saw (nodes and beam ends) with a margin of two unknown cells.
// Throws std::invalid_argument unless 0 < resolution, or if the world has no nodes.
LaserMap build_laser_map(const World& world, double resolution);

}  // namespace lookout::sim
