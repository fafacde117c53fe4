// The nearest of a fixed set of floor points, by a uniform grid of buckets searched in growing
// rings (issue 25): a query looks at the buckets near it instead of at every point, so assigning
// each of a building's hundreds of thousands of location cells to its nearest node stays near
// linear. Ties go to the lowest point index, as a linear scan with a strict `<` gives them.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace lookout::planning {

class NearestPointIndex {
 public:
  NearestPointIndex() = default;
  explicit NearestPointIndex(std::vector<Eigen::Vector2d> points) : points_(std::move(points)) {
    if (points_.empty()) return;
    lo_ = points_[0];
    Eigen::Vector2d hi = lo_;
    for (const auto& p : points_) {
      lo_ = lo_.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    // About one point per bucket.
    const Eigen::Vector2d extent = (hi - lo_).cwiseMax(1e-6);
    bucket_ = std::max(std::sqrt(extent.prod() / static_cast<double>(points_.size())),
                       std::max(extent.x(), extent.y()) / 4096.0);
    nx_ = static_cast<int>(extent.x() / bucket_) + 1;
    ny_ = static_cast<int>(extent.y() / bucket_) + 1;
    start_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_) + 1, 0);
    for (const auto& p : points_) ++start_[bucket_index(p) + 1];
    for (std::size_t b = 1; b < start_.size(); ++b) start_[b] += start_[b - 1];
    order_.resize(points_.size());
    std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < points_.size(); ++i) order_[fill[bucket_index(points_[i])]++] = i;
  }

  bool empty() const { return points_.empty(); }
  std::size_t size() const { return points_.size(); }

  // Index of the point nearest p (lowest index among equally near ones); size() when empty.
  std::size_t nearest(const Eigen::Vector2d& p) const {
    std::size_t best = points_.size();
    double best_d = std::numeric_limits<double>::infinity();
    if (points_.empty()) return best;
    // p's bucket, possibly outside the grid: rings are counted from it.
    const long cx = static_cast<long>(std::floor((p.x() - lo_.x()) / bucket_));
    const long cy = static_cast<long>(std::floor((p.y() - lo_.y()) / bucket_));
    const long first = std::max({0L, -cx, cx - (nx_ - 1), -cy, cy - (ny_ - 1)});
    const long last = std::max({cx, nx_ - 1 - cx, cy, ny_ - 1 - cy, first});
    auto visit = [&](long x, long y) {
      if (x < 0 || y < 0 || x >= nx_ || y >= ny_) return;
      const std::size_t b =
          static_cast<std::size_t>(y) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(x);
      for (std::size_t k = start_[b]; k < start_[b + 1]; ++k) {
        const std::size_t i = order_[k];
        const double d = (points_[i] - p).squaredNorm();
        if (d < best_d || (d == best_d && i < best)) {
          best_d = d;
          best = i;
        }
      }
    };
    for (long r = first; r <= last; ++r) {
      if (r == 0) {
        visit(cx, cy);
      } else {
        for (long x = std::max(cx - r, 0L); x <= std::min(cx + r, static_cast<long>(nx_) - 1);
             ++x) {
          visit(x, cy - r);
          visit(x, cy + r);
        }
        for (long y = std::max(cy - r + 1, 0L);
             y <= std::min(cy + r - 1, static_cast<long>(ny_) - 1); ++y) {
          visit(cx - r, y);
          visit(cx + r, y);
        }
      }
      // Points in rings beyond r are at least r bucket widths away (p lies in its own bucket).
      const double reach = static_cast<double>(r) * bucket_;
      if (best < points_.size() && best_d < reach * reach) break;
    }
    return best;
  }

 private:
  std::size_t bucket_index(const Eigen::Vector2d& p) const {
    const int x = std::clamp(static_cast<int>((p.x() - lo_.x()) / bucket_), 0, nx_ - 1);
    const int y = std::clamp(static_cast<int>((p.y() - lo_.y()) / bucket_), 0, ny_ - 1);
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(nx_) +
           static_cast<std::size_t>(x);
  }

  std::vector<Eigen::Vector2d> points_;
  Eigen::Vector2d lo_{0, 0};
  double bucket_ = 1.0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::size_t> start_;  // points of bucket b: order_[start_[b] .. start_[b + 1])
  std::vector<std::size_t> order_;
};

}  // namespace lookout::planning
