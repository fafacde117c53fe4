#include "localization/scan_matcher.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

namespace lookout::localization {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

void require(bool ok, const char* key, double value, const char* rule) {
  if (ok) return;
  std::ostringstream s;
  s << "scan matching option " << key << " = " << value << ": " << rule;
  throw std::invalid_argument(s.str());
}

// The scan's returns as points in the base frame.
std::vector<Eigen::Vector2d> returns_in_base(const Scan& scan) {
  std::vector<Eigen::Vector2d> out;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    if (!std::isfinite(r) || r < scan.range_min || r >= scan.range_max) continue;
    const double a = scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    out.emplace_back(scan.mount_forward + r * std::cos(a), r * std::sin(a));
  }
  return out;
}

struct Scorer {
  const LikelihoodField& field;
  const std::vector<Eigen::Vector2d>& points;
  double inv_two_sigma2;

  double score(const Pose2D& p) const {
    const double c = std::cos(p.theta), s = std::sin(p.theta);
    double sum = 0.0;
    for (const auto& q : points) {
      const double d = field.distance({p.x + c * q.x() - s * q.y(), p.y + s * q.x() + c * q.y()});
      sum += std::exp(-d * d * inv_two_sigma2);
    }
    return sum;
  }
  int inliers(const Pose2D& p, double within) const {
    const double c = std::cos(p.theta), s = std::sin(p.theta);
    int n = 0;
    for (const auto& q : points) {
      if (field.distance({p.x + c * q.x() - s * q.y(), p.y + s * q.x() + c * q.y()}) <= within) ++n;
    }
    return n;
  }
};

}  // namespace

void ScanMatchOptions::validate() const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  require(positive(window_xy_m) && window_xy_m <= 5.0, "window_xy_m", window_xy_m,
          "must be in (0, 5] metres");
  require(positive(window_theta_deg) && window_theta_deg <= 90.0, "window_theta_deg",
          window_theta_deg, "must be in (0, 90] degrees");
  require(positive(coarse_step_xy_m) && coarse_step_xy_m <= window_xy_m, "coarse_step_xy_m",
          coarse_step_xy_m, "must be in (0, window_xy_m]");
  require(positive(coarse_step_theta_deg) && coarse_step_theta_deg <= window_theta_deg,
          "coarse_step_theta_deg", coarse_step_theta_deg, "must be in (0, window_theta_deg]");
  require(positive(refined_step_xy_m) && refined_step_xy_m <= coarse_step_xy_m, "refined_step_xy_m",
          refined_step_xy_m, "must be in (0, coarse_step_xy_m]");
  require(positive(hit_sigma_m), "hit_sigma_m", hit_sigma_m, "must be positive");
  require(positive(inlier_distance_m), "inlier_distance_m", inlier_distance_m, "must be positive");
  require(min_inlier_fraction >= 0.0 && min_inlier_fraction <= 1.0, "min_inlier_fraction",
          min_inlier_fraction, "must be in [0, 1]");
  require(min_returns >= 3, "min_returns", min_returns, "must be at least 3");
  require(positive(max_spread_xy_m), "max_spread_xy_m", max_spread_xy_m, "must be positive");
  require(positive(max_spread_theta_deg), "max_spread_theta_deg", max_spread_theta_deg,
          "must be positive");
  // The coarse grid's size: (2w/s + 1)^2 (2t/u + 1) poses, each scoring every beam.
  const double poses = std::pow(2.0 * window_xy_m / coarse_step_xy_m + 1.0, 2) *
                       (2.0 * window_theta_deg / coarse_step_theta_deg + 1.0);
  require(poses <= 2e6, "coarse_step_xy_m", coarse_step_xy_m,
          "with the window and theta step, over 2 million poses to score");
}

LikelihoodField::LikelihoodField(const OccupiedCells& cells) {
  if (!(std::isfinite(cells.resolution) && cells.resolution > 0.0) || cells.width < 0 ||
      cells.height < 0 ||
      cells.occupied.size() != static_cast<std::size_t>(cells.width) * cells.height) {
    throw std::invalid_argument("likelihood field: " + std::to_string(cells.occupied.size()) +
                                " cells for " + std::to_string(cells.width) + " x " +
                                std::to_string(cells.height) + " at resolution " +
                                std::to_string(cells.resolution));
  }
  if (cells.width < 2 || cells.height < 2) return;  // too small to interpolate in
  resolution_ = cells.resolution;
  width_ = cells.width;
  height_ = cells.height;
  origin_ = cells.first_centre;
  // OpenCV measures to the nearest zero pixel: occupied cells are the zeros.
  cv::Mat free(height_, width_, CV_8U, cv::Scalar(255));
  bool any = false;
  for (std::size_t c = 0; c < cells.occupied.size(); ++c) {
    if (!cells.occupied[c]) continue;
    free.at<std::uint8_t>(static_cast<int>(c) / width_, static_cast<int>(c) % width_) = 0;
    any = true;
  }
  if (!any) {
    distance_.assign(cells.occupied.size(), static_cast<float>(max_distance_));
    return;
  }
  cv::Mat d;
  cv::distanceTransform(free, d, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  distance_.resize(cells.occupied.size());
  for (int j = 0; j < height_; ++j)
    for (int i = 0; i < width_; ++i)
      distance_[static_cast<std::size_t>(j) * width_ + i] =
          static_cast<float>(std::min(max_distance_, d.at<float>(j, i) * resolution_));
}

namespace {

OccupiedCells cells_of(const planning::OccupancyGrid& grid) {
  OccupiedCells c;
  c.resolution = grid.resolution() > 0 ? grid.resolution() : 1.0;
  c.width = grid.width();
  c.height = grid.height();
  if (grid.size() > 0) c.first_centre = grid.centre(0);
  c.occupied.reserve(grid.size());
  for (std::size_t k = 0; k < grid.size(); ++k) c.occupied.push_back(grid.occupied(k));
  return c;
}

}  // namespace

LikelihoodField::LikelihoodField(const planning::OccupancyGrid& grid)
    : LikelihoodField(cells_of(grid)) {}

double LikelihoodField::distance(const Eigen::Vector2d& p) const {
  if (width_ == 0) return max_distance_;
  const double u = (p.x() - origin_.x()) / resolution_, v = (p.y() - origin_.y()) / resolution_;
  if (!(u >= 0.0 && v >= 0.0 && u <= width_ - 1 && v <= height_ - 1)) return max_distance_;
  const int i = std::min(static_cast<int>(u), width_ - 2);
  const int j = std::min(static_cast<int>(v), height_ - 2);
  const double fu = u - i, fv = v - j;
  auto at = [&](int a, int b) {
    return static_cast<double>(distance_[static_cast<std::size_t>(b) * width_ + a]);
  };
  return (1 - fv) * ((1 - fu) * at(i, j) + fu * at(i + 1, j)) +
         fv * ((1 - fu) * at(i, j + 1) + fu * at(i + 1, j + 1));
}

std::string ScanMatch::describe() const {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(3);
  if (!accepted) {
    s << "kept the estimate: " << reason << " (" << returns << " returns, " << inliers_before
      << " on the map)";
  } else {
    s << "refined to (" << pose.x << ", " << pose.y << ", " << pose.theta / kDeg
      << " deg): " << inliers << " of " << returns
      << " returns on the map (before: " << inliers_before << "), spread " << spread_xy_m << " m "
      << spread_theta_deg << " deg";
  }
  return s.str();
}

ScanMatch match_scan(const LikelihoodField& field, const Scan& scan, const Pose2D& estimate,
                     const ScanMatchOptions& options) {
  options.validate();
  ScanMatch out;
  out.pose = estimate;
  const std::vector<Eigen::Vector2d> points = returns_in_base(scan);
  const Scorer scorer{field, points, 1.0 / (2.0 * options.hit_sigma_m * options.hit_sigma_m)};
  out.returns = static_cast<int>(points.size());
  if (field.empty()) {
    out.reason = "no map";
    return out;
  }
  if (!std::isfinite(estimate.x) || !std::isfinite(estimate.y) || !std::isfinite(estimate.theta)) {
    out.reason = "the estimate is not finite";
    return out;
  }
  out.inliers_before = scorer.inliers(estimate, options.inlier_distance_m);
  if (out.returns < options.min_returns) {
    out.reason = "too few returns";
    return out;
  }

  // Every pose of the coarse grid, scored; kept to see how sharply the best one stands out.
  const int nxy = static_cast<int>(std::round(options.window_xy_m / options.coarse_step_xy_m));
  const int nth =
      static_cast<int>(std::round(options.window_theta_deg / options.coarse_step_theta_deg));
  struct Scored {
    double dx, dy, dth, score;
  };
  std::vector<Scored> grid;
  grid.reserve(static_cast<std::size_t>((2 * nxy + 1) * (2 * nxy + 1) * (2 * nth + 1)));
  Scored best{0, 0, 0, -1.0};
  for (int t = -nth; t <= nth; ++t) {
    const double dth = t * options.coarse_step_theta_deg * kDeg;
    const double c = std::cos(estimate.theta + dth), s = std::sin(estimate.theta + dth);
    std::vector<Eigen::Vector2d> rotated;
    rotated.reserve(points.size());
    for (const auto& q : points) rotated.emplace_back(c * q.x() - s * q.y(), s * q.x() + c * q.y());
    for (int a = -nxy; a <= nxy; ++a) {
      for (int b = -nxy; b <= nxy; ++b) {
        const double dx = a * options.coarse_step_xy_m, dy = b * options.coarse_step_xy_m;
        const Eigen::Vector2d at(estimate.x + dx, estimate.y + dy);
        double sum = 0.0;
        for (const auto& q : rotated) {
          const double d = field.distance(at + q);
          sum += std::exp(-d * d * scorer.inv_two_sigma2);
        }
        grid.push_back({dx, dy, dth, sum});
        if (sum > best.score) best = grid.back();
      }
    }
  }

  // The spread of the poses that score nearly as well: the score is read as a log-likelihood,
  // so a pose one point below the best weighs e^-1 of it.
  double wsum = 0.0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& g : grid) {
    const double w = std::exp(g.score - best.score);
    wsum += w;
    mean += w * Eigen::Vector3d(g.dx, g.dy, g.dth);
  }
  mean /= wsum;
  Eigen::Matrix2d cov_xy = Eigen::Matrix2d::Zero();
  double var_th = 0.0;
  for (const auto& g : grid) {
    const double w = std::exp(g.score - best.score) / wsum;
    const Eigen::Vector2d d(g.dx - mean.x(), g.dy - mean.y());
    cov_xy += w * d * d.transpose();
    var_th += w * (g.dth - mean.z()) * (g.dth - mean.z());
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov_xy);
  out.spread_xy_m = std::sqrt(std::max(0.0, eig.eigenvalues().maxCoeff()));
  out.spread_theta_deg = std::sqrt(var_th) / kDeg;

  // Refine the best coarse pose by halving steps.
  Pose2D p{estimate.x + best.dx, estimate.y + best.dy, estimate.theta + best.dth};
  double score = best.score;
  double step_xy = options.coarse_step_xy_m / 2.0;
  double step_th = options.coarse_step_theta_deg * kDeg / 2.0;
  while (step_xy >= options.refined_step_xy_m) {
    bool moved = false;
    for (const Pose2D& d :
         {Pose2D{step_xy, 0, 0}, Pose2D{-step_xy, 0, 0}, Pose2D{0, step_xy, 0},
          Pose2D{0, -step_xy, 0}, Pose2D{0, 0, step_th}, Pose2D{0, 0, -step_th}}) {
      const Pose2D q{p.x + d.x, p.y + d.y, p.theta + d.theta};
      const double s = scorer.score(q);
      if (s > score) {
        score = s;
        p = q;
        moved = true;
      }
    }
    if (!moved) {
      step_xy /= 2.0;
      step_th /= 2.0;
    }
  }
  out.inliers = scorer.inliers(p, options.inlier_distance_m);

  const bool on_edge = std::abs(best.dx) >= nxy * options.coarse_step_xy_m - 1e-9 ||
                       std::abs(best.dy) >= nxy * options.coarse_step_xy_m - 1e-9 ||
                       std::abs(best.dth) >= nth * options.coarse_step_theta_deg * kDeg - 1e-9;
  if (out.inliers < options.min_inlier_fraction * out.returns) {
    out.reason = "too few returns fit the map (" + std::to_string(out.inliers) + " at best)";
  } else if (out.spread_xy_m > options.max_spread_xy_m ||
             out.spread_theta_deg > options.max_spread_theta_deg) {
    out.reason = "the scan does not pin the pose down";
  } else if (on_edge) {
    out.reason = "the best fit lies on the search window's edge";
  } else {
    out.accepted = true;
    out.pose = {p.x, p.y, std::remainder(p.theta, 2.0 * std::numbers::pi)};
  }
  return out;
}

Eigen::Vector3d correct_point(const Eigen::Vector3d& point, const Pose2D& measured_from,
                              const Pose2D& corrected) {
  const double dth = corrected.theta - measured_from.theta;
  const double c = std::cos(dth), s = std::sin(dth);
  const double ux = point.x() - measured_from.x, uy = point.y() - measured_from.y;
  return {corrected.x + c * ux - s * uy, corrected.y + s * ux + c * uy, point.z()};
}

}  // namespace lookout::localization
