#include "drivers/sim/laser_map.hpp"

#include "drivers/sim/laser.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace lookout::sim {

int8_t LaserMap::at(const Eigen::Vector2d& p) const {
  const double fx = std::floor((p.x() - origin.x()) / resolution);
  const double fy = std::floor((p.y() - origin.y()) / resolution);
  if (!(fx >= 0 && fy >= 0 && fx < width && fy < height)) return -1;
  return cells[static_cast<std::size_t>(fy) * static_cast<std::size_t>(width) +
               static_cast<std::size_t>(fx)];
}

namespace {

struct Beam {
  Eigen::Vector2d from, to;
  bool hit;
};

}  // namespace

LaserMap build_laser_map(const World& world, double resolution) {
  if (!(resolution > 0) || !std::isfinite(resolution)) {
    throw std::invalid_argument("laser map: resolution must be positive");
  }
  if (world.graph.nodes.empty()) throw std::invalid_argument("laser map: the world has no nodes");
  LaserOptions options = world.laser;
  options.noise_sigma = 0;
  const LaserScanner laser(world, options);
  const int headings = static_cast<int>(std::ceil(360.0 / options.fov_deg - 1e-9));

  // Cast every beam first: the grid spans what they saw.
  std::vector<Beam> beams;
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  auto extend = [&](const Eigen::Vector2d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const auto& node : world.graph.nodes) {
    for (int k = 0; k < headings; ++k) {
      const double theta = 2 * std::numbers::pi * k / headings;
      const Eigen::Vector2d origin =
          node.position + options.mount_forward * Eigen::Vector2d(std::cos(theta), std::sin(theta));
      const auto ranges = laser.scan({node.position.x(), node.position.y(), theta});
      extend(origin);
      for (std::size_t i = 0; i < ranges.size(); ++i) {
        const double angle =
            theta + laser.angle_min() + static_cast<double>(i) * laser.angle_increment();
        const bool hit = std::isfinite(ranges[i]);
        const double r = hit ? static_cast<double>(ranges[i]) : options.range_max;
        const Eigen::Vector2d to = origin + r * Eigen::Vector2d(std::cos(angle), std::sin(angle));
        extend(to);
        beams.push_back({origin, to, hit});
      }
    }
  }
  const double margin = 2 * resolution;
  lo -= Eigen::Vector2d(margin, margin);
  hi += Eigen::Vector2d(margin, margin);

  LaserMap map;
  map.origin = lo;
  map.resolution = resolution;
  map.width = std::max(1, static_cast<int>(std::ceil((hi.x() - lo.x()) / resolution)));
  map.height = std::max(1, static_cast<int>(std::ceil((hi.y() - lo.y()) / resolution)));
  map.cells.assign(static_cast<std::size_t>(map.width) * static_cast<std::size_t>(map.height), -1);
  auto cell = [&](const Eigen::Vector2d& p) -> int8_t* {
    const double fx = std::floor((p.x() - map.origin.x()) / resolution);
    const double fy = std::floor((p.y() - map.origin.y()) / resolution);
    if (!(fx >= 0 && fy >= 0 && fx < map.width && fy < map.height)) return nullptr;
    return &map.cells[static_cast<std::size_t>(fy) * static_cast<std::size_t>(map.width) +
                      static_cast<std::size_t>(fx)];
  };
  // A hit marks the cell its end point lies in; an end point on a cell boundary (within a hair,
  // as a wall on a multiple of the resolution gives) marks the cells on both sides, so rounding
  // never decides which of them the wall is in. The beam frees the cells up to a hair before its
  // end, walked densely (a tenth of a cell), so no cell is skipped.
  constexpr double kHair = 1e-6;
  for (const auto& b : beams) {
    const Eigen::Vector2d d = b.to - b.from;
    const double len = d.norm();
    if (len <= 0) continue;
    const Eigen::Vector2d u = d / len;
    const double free_len = b.hit ? std::max(0.0, len - kHair) : len;
    const int steps = std::max(1, static_cast<int>(std::ceil(free_len / (resolution * 0.1))));
    for (int s = 0; s <= steps; ++s) {
      if (int8_t* c = cell(b.from + u * (free_len * s / steps)); c && *c == -1) *c = 0;
    }
  }
  for (const auto& b : beams) {
    if (!b.hit) continue;
    const Eigen::Vector2d u = (b.to - b.from).normalized();
    for (double side : {-kHair, kHair}) {
      if (int8_t* c = cell(b.to + u * side)) *c = 100;
    }
  }
  return map;
}

}  // namespace lookout::sim
