// A uniform 2D grid over the floor plan that indexes items (wall segments, box footprints) by
// the cells their bounding boxes overlap, so a ray visits only the items near its path instead
// of every item of the world (issue 25: a building of a thousand rooms has thousands of walls).
// The ray walks the cells in order (Amanatides and Woo's traversal) and stops at the first cell
// whose far edge lies beyond the nearest hit found so far: the same nearest hit as testing every
// item, since an item that could be hit before that edge is in a cell already visited.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace lookout::sim {

class RayGrid {
 public:
  struct Bounds {
    Eigen::Vector2d min, max;
  };

  // `cell`: the cell edge, metres. Items are numbered in the order given.
  explicit RayGrid(const std::vector<Bounds>& items, double cell = 1.0) : cell_(cell) {
    if (items.empty()) return;
    lo_ = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector2d hi = -lo_;
    for (const auto& b : items) {
      lo_ = lo_.cwiseMin(b.min);
      hi = hi.cwiseMax(b.max);
    }
    lo_ -= Eigen::Vector2d::Constant(kPad);
    hi += Eigen::Vector2d::Constant(kPad);
    // Larger cells where the extent would need more than kMaxCells a side (a malformed world's
    // far coordinates): the hits are the same whatever the cell, and the cells stay countable.
    cell_ = std::max(cell_, (hi - lo_).maxCoeff() / kMaxCells);
    nx_ = cells((hi.x() - lo_.x()) / cell_);
    ny_ = cells((hi.y() - lo_.y()) / cell_);
    // Two passes (count, then fill) into one flat array: no vector per cell.
    start_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_) + 1, 0);
    auto each_cell = [&](const Bounds& b, auto&& f) {
      const int x0 = clamp_x(b.min.x() - kPad), x1 = clamp_x(b.max.x() + kPad);
      const int y0 = clamp_y(b.min.y() - kPad), y1 = clamp_y(b.max.y() + kPad);
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) f(index(x, y));
    };
    for (const auto& b : items) each_cell(b, [&](std::size_t c) { ++start_[c + 1]; });
    for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    items_.resize(start_.back());
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < items.size(); ++i)
      each_cell(items[i],
                [&](std::size_t c) { items_[fill[c]++] = static_cast<std::uint32_t>(i); });
  }

  // Calls test(item) for the items of each cell the ray origin + t * dir (0 <= t <= best) crosses,
  // nearest cell first; test lowers `best` when it finds a nearer hit. An item may be tested more
  // than once (it spans several cells). dir need not be a unit vector (t is the caller's).
  template <class Test>
  void cast(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir, double& best,
            Test&& test) const {
    if (items_.empty()) return;
    double t_in = 0.0, t_out = best;
    for (int i = 0; i < 2; ++i) {  // clip to the grid's extent
      const double lo = lo_[i], hi = lo_[i] + cell_ * (i == 0 ? nx_ : ny_);
      if (std::abs(dir[i]) < 1e-15) {
        if (origin[i] < lo || origin[i] > hi) return;
        continue;
      }
      double a = (lo - origin[i]) / dir[i], b = (hi - origin[i]) / dir[i];
      if (a > b) std::swap(a, b);
      t_in = std::max(t_in, a);
      t_out = std::min(t_out, b);
    }
    if (t_in > t_out) return;
    const Eigen::Vector2d p = origin + t_in * dir;
    int x = clamp_x(p.x()), y = clamp_y(p.y());
    const int sx = dir.x() > 0 ? 1 : -1, sy = dir.y() > 0 ? 1 : -1;
    constexpr double kInf = std::numeric_limits<double>::infinity();
    double next_x = std::abs(dir.x()) < 1e-15
                        ? kInf
                        : (lo_.x() + (x + (sx > 0 ? 1 : 0)) * cell_ - origin.x()) / dir.x();
    double next_y = std::abs(dir.y()) < 1e-15
                        ? kInf
                        : (lo_.y() + (y + (sy > 0 ? 1 : 0)) * cell_ - origin.y()) / dir.y();
    const double step_x = std::abs(dir.x()) < 1e-15 ? kInf : cell_ / std::abs(dir.x());
    const double step_y = std::abs(dir.y()) < 1e-15 ? kInf : cell_ / std::abs(dir.y());
    for (;;) {
      const std::size_t c = index(x, y);
      for (std::uint32_t k = start_[c]; k < start_[c + 1]; ++k) test(items_[k]);
      const double exit = std::min(next_x, next_y);
      if (exit >= best || exit >= t_out) return;
      if (next_x < next_y) {
        x += sx;
        next_x += step_x;
        if (x < 0 || x >= nx_) return;
      } else {
        y += sy;
        next_y += step_y;
        if (y < 0 || y >= ny_) return;
      }
    }
  }

  // Sets `out` to the items whose cells `b` overlaps, ascending and once each: every item whose
  // bounds meet `b`, and some near it (a check of each against `b` itself stays the caller's).
  void near(const Bounds& b, std::vector<std::uint32_t>& out) const {
    out.clear();
    if (items_.empty()) return;
    const int x0 = clamp_x(b.min.x() - kPad), x1 = clamp_x(b.max.x() + kPad);
    const int y0 = clamp_y(b.min.y() - kPad), y1 = clamp_y(b.max.y() + kPad);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const std::size_t c = index(x, y);
        out.insert(out.end(), items_.begin() + start_[c], items_.begin() + start_[c + 1]);
      }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }

 private:
  static constexpr double kPad = 1e-6;  // an item on a cell edge is in the cells on both sides
  static constexpr int kMaxCells = 4096;
  // Cells a side for an extent of `n` cells, at least 1 (NaN gives 1).
  static int cells(double n) {
    return std::ceil(n) >= 1.0 ? static_cast<int>(std::min(std::ceil(n), double{kMaxCells})) : 1;
  }
  // The cell of coordinate `v`, clamped to [0, n) before the cast: a far query (a malformed
  // world's node) does not overflow int, and NaN gives 0.
  int clamp_cell(double v, double lo, int n) const {
    const double c = std::floor((v - lo) / cell_);
    return c > 0.0 ? static_cast<int>(std::min(c, static_cast<double>(n - 1))) : 0;
  }
  int clamp_x(double v) const { return clamp_cell(v, lo_.x(), nx_); }
  int clamp_y(double v) const { return clamp_cell(v, lo_.y(), ny_); }
  std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(nx_) +
           static_cast<std::size_t>(x);
  }

  double cell_;
  Eigen::Vector2d lo_{0, 0};
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> start_;  // items of cell c: items_[start_[c] .. start_[c + 1])
  std::vector<std::uint32_t> items_;
};

}  // namespace lookout::sim
