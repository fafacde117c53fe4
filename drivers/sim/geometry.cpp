#include "drivers/sim/geometry.hpp"

#include "drivers/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lookout::sim {
namespace {

double cross(const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
  return u.x() * v.y() - u.y() * v.x();
}

}  // namespace

double point_segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                              const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

bool segments_intersect(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                        const Eigen::Vector2d& c, const Eigen::Vector2d& d) {
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) {
    return true;
  }
  constexpr double eps = 1e-9;
  return (std::abs(d1) < eps && point_segment_distance(c, a, b) < 1e-9) ||
         (std::abs(d2) < eps && point_segment_distance(d, a, b) < 1e-9) ||
         (std::abs(d3) < eps && point_segment_distance(a, c, d) < 1e-9) ||
         (std::abs(d4) < eps && point_segment_distance(b, c, d) < 1e-9);
}

bool point_in_polygon(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& polygon) {
  bool inside = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const auto& a = polygon[i];
    const auto& b = polygon[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside;
}

bool segment_intersects_polygon(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                const std::vector<Eigen::Vector2d>& polygon) {
  if (point_in_polygon(a, polygon) || point_in_polygon(b, polygon)) return true;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    if (segments_intersect(a, b, polygon[i], polygon[j])) return true;
  }
  return false;
}

bool boxes_intersect(const Box& p, const Box& q, double tolerance) {
  const double z_overlap = std::min(p.position.z() + p.height, q.position.z() + q.height) -
                           std::max(p.position.z(), q.position.z());
  if (z_overlap <= tolerance) return false;
  const auto fp = p.footprint();
  const auto fq = q.footprint();
  // Separating axis theorem: rectangles overlap unless some edge normal separates them.
  for (const auto* poly : {&fp, &fq}) {
    for (std::size_t i = 0; i < 2; ++i) {
      const Eigen::Vector2d e = (*poly)[i + 1] - (*poly)[i];
      const Eigen::Vector2d axis = Eigen::Vector2d(-e.y(), e.x()).normalized();
      double pmin = std::numeric_limits<double>::max(), pmax = -pmin;
      double qmin = pmin, qmax = -pmin;
      for (const auto& v : fp) {
        pmin = std::min(pmin, v.dot(axis));
        pmax = std::max(pmax, v.dot(axis));
      }
      for (const auto& v : fq) {
        qmin = std::min(qmin, v.dot(axis));
        qmax = std::max(qmax, v.dot(axis));
      }
      if (std::min(pmax, qmax) - std::max(pmin, qmin) <= tolerance) return false;
    }
  }
  return true;
}

std::optional<double> ray_segment(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir,
                                  const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d e = b - a;
  const double denom = cross(dir, e);
  if (std::abs(denom) < 1e-12) return std::nullopt;
  const Eigen::Vector2d ao = a - origin;
  const double t = cross(ao, e) / denom;
  const double s = cross(ao, dir) / denom;
  // A ray through a segment's end point (two walls' shared corner) hits it, whatever the
  // rounding: without the tolerance a beam aimed exactly at a corner slips out between the walls.
  constexpr double kEndTolerance = 1e-9;
  if (t < 0 || s < -kEndTolerance || s > 1 + kEndTolerance) return std::nullopt;
  return t;
}

}  // namespace lookout::sim
