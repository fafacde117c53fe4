#include "drivers/sim/laser.hpp"

#include "drivers/sim/geometry.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>

namespace lookout::sim {

LaserScanner::LaserScanner(const World& world, LaserOptions options)
    : options_(std::move(options)) {
  if (auto err = options_.validate()) {
    throw std::invalid_argument("laser option " + err->key + ": " + err->message);
  }
  const double h = options_.mount_height;
  for (const auto& w : world.walls) {
    if (w.height >= h) segments_.push_back({w.a, w.b});
  }
  auto add_box = [&](const Box& b) {
    if (b.position.z() > h || b.position.z() + b.height < h) return;
    const auto fp = b.footprint();
    for (std::size_t i = 0; i < fp.size(); ++i)
      segments_.push_back({fp[i], fp[(i + 1) % fp.size()]});
  };
  for (const auto& f : world.furniture) add_box(f.box);
  for (const auto& o : world.objects) add_box(o.box);
  std::vector<RayGrid::Bounds> bounds;
  for (const auto& s : segments_) bounds.push_back({s.a.cwiseMin(s.b), s.a.cwiseMax(s.b)});
  grid_.emplace(bounds);
}

double LaserScanner::angle_min() const {
  return -options_.fov_deg * std::numbers::pi / 360.0;
}

double LaserScanner::angle_increment() const {
  return options_.fov_deg * std::numbers::pi / 180.0 / (options_.beams - 1);
}

std::vector<float> LaserScanner::scan(const Pose2D& robot, std::uint64_t seed) const {
  std::vector<float> ranges(static_cast<std::size_t>(options_.beams));
  const Eigen::Vector2d origin(robot.x + options_.mount_forward * std::cos(robot.theta),
                               robot.y + options_.mount_forward * std::sin(robot.theta));
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, options_.noise_sigma);
  for (int i = 0; i < options_.beams; ++i) {
    const double angle = robot.theta + angle_min() + i * angle_increment();
    const Eigen::Vector2d dir(std::cos(angle), std::sin(angle));
    double best = std::numeric_limits<double>::infinity();
    grid_->cast(origin, dir, best, [&](std::uint32_t k) {
      const Segment& s = segments_[k];
      if (auto t = ray_segment(origin, dir, s.a, s.b); t && *t < best) best = *t;
    });
    if (options_.noise_sigma > 0 && std::isfinite(best)) best += noise(rng);
    if (best > options_.range_max || best < options_.range_min) {
      best = std::numeric_limits<double>::infinity();
    }
    ranges[static_cast<std::size_t>(i)] = static_cast<float>(best);
  }
  return ranges;
}

}  // namespace lookout::sim
