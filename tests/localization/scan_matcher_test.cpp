#include "localization/scan_matcher.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

namespace lookout::localization {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// A laser's scan of line segments from the true pose: 361 beams over 180 degrees, range noise.
Scan cast(const std::vector<planning::LineSegment>& walls, const Pose2D& truth, double noise,
          unsigned seed = 1) {
  Scan scan;
  scan.angle_min = -std::numbers::pi / 2;
  scan.angle_increment = std::numbers::pi / 360;
  scan.range_min = 0.02;
  scan.range_max = 8.0;
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, noise);
  for (int i = 0; i < 361; ++i) {
    const double a = truth.theta + scan.angle_min + i * scan.angle_increment;
    const Eigen::Vector2d o(truth.x, truth.y), d(std::cos(a), std::sin(a));
    double best = std::numeric_limits<double>::infinity();
    for (const auto& w : walls) {
      const Eigen::Vector2d e = w.b - w.a;
      const double den = d.x() * e.y() - d.y() * e.x();
      if (std::abs(den) < 1e-12) continue;
      const Eigen::Vector2d q = w.a - o;
      const double t = (q.x() * e.y() - q.y() * e.x()) / den;
      const double u = (q.x() * d.y() - q.y() * d.x()) / den;
      if (t > 0 && u >= 0 && u <= 1) best = std::min(best, t);
    }
    if (std::isfinite(best)) best += n(rng);
    scan.ranges.push_back(best < scan.range_max ? static_cast<float>(best)
                                                : std::numeric_limits<float>::infinity());
  }
  return scan;
}

std::vector<planning::LineSegment> box(double x0, double y0, double x1, double y1) {
  return {{{x0, y0}, {x1, y0}}, {{x1, y0}, {x1, y1}}, {{x1, y1}, {x0, y1}}, {{x0, y1}, {x0, y0}}};
}

// A 6 x 4 m room with a cupboard and a table against its walls.
std::vector<planning::LineSegment> room() {
  auto walls = box(0, 0, 6, 4);
  for (const auto& s : box(4.5, 3.2, 5.8, 3.8)) walls.push_back(s);
  for (const auto& s : box(0.2, 0.2, 1.0, 1.4)) walls.push_back(s);
  return walls;
}

LikelihoodField field_of(const std::vector<planning::LineSegment>& walls) {
  return LikelihoodField(planning::rasterize(planning::LineMap{walls}, 0.05));
}

TEST(ScanMatcher, RefinesAnEstimateOffByAmclsError) {
  const auto walls = room();
  const LikelihoodField field = field_of(walls);
  const Pose2D truth{2.3, 1.7, 25 * kDeg};
  const Scan scan = cast(walls, truth, 0.005);
  for (const Pose2D& error :
       {Pose2D{0.08, -0.05, 3 * kDeg}, Pose2D{-0.12, 0.1, -5 * kDeg}, Pose2D{0.0, 0.0, 0.0}}) {
    const Pose2D estimate{truth.x + error.x, truth.y + error.y, truth.theta + error.theta};
    const ScanMatch m = match_scan(field, scan, estimate, ScanMatchOptions{});
    ASSERT_TRUE(m.accepted) << m.describe();
    EXPECT_NEAR(m.pose.x, truth.x, 0.02) << m.describe();
    EXPECT_NEAR(m.pose.y, truth.y, 0.02) << m.describe();
    EXPECT_NEAR(m.pose.theta, truth.theta, 0.4 * kDeg) << m.describe();
    EXPECT_GE(m.inliers, m.inliers_before);
  }
}

TEST(ScanMatcher, RefusesACorridorSeenAlongItsLength) {
  // Two parallel walls, no end within the laser's range: nothing fixes the position along them.
  const std::vector<planning::LineSegment> walls{{{-20, 0}, {20, 0}}, {{-20, 2}, {20, 2}}};
  const LikelihoodField field = field_of(walls);
  const Pose2D truth{0.0, 1.0, 0.0};
  const ScanMatch m =
      match_scan(field, cast(walls, truth, 0.005), {0.05, 1.03, 1 * kDeg}, ScanMatchOptions{});
  EXPECT_FALSE(m.accepted);
  EXPECT_NE(m.reason.find("pin the pose down"), std::string::npos) << m.describe();
  EXPECT_DOUBLE_EQ(m.pose.x, 0.05);  // the estimate, untouched
}

TEST(ScanMatcher, RefusesAScanOfSomewhereElse) {
  const LikelihoodField field = field_of(room());
  // The robot is in a round-ish room the map does not have.
  std::vector<planning::LineSegment> other;
  for (int k = 0; k < 12; ++k) {
    const double a = k * std::numbers::pi / 6, b = (k + 1) * std::numbers::pi / 6;
    other.push_back({{3 + 1.3 * std::cos(a), 2 + 1.3 * std::sin(a)},
                     {3 + 1.3 * std::cos(b), 2 + 1.3 * std::sin(b)}});
  }
  const ScanMatch m = match_scan(field, cast(other, {3, 2, 0}, 0.005), {3, 2, 0}, {});
  EXPECT_FALSE(m.accepted) << m.describe();
}

TEST(ScanMatcher, RefusesTooFewReturnsAndNoMap) {
  const LikelihoodField field = field_of(room());
  Scan empty = cast(room(), {2, 2, 0}, 0.0);
  for (auto& r : empty.ranges) r = std::numeric_limits<float>::infinity();
  EXPECT_EQ(match_scan(field, empty, {2, 2, 0}, {}).reason, "too few returns");
  const LikelihoodField none{planning::OccupancyGrid{}};
  EXPECT_TRUE(none.empty());
  EXPECT_EQ(match_scan(none, cast(room(), {2, 2, 0}, 0.0), {2, 2, 0}, {}).reason, "no map");
  EXPECT_FALSE(match_scan(field, cast(room(), {2, 2, 0}, 0.0), {std::nan(""), 2, 0}, {}).accepted);
}

TEST(ScanMatcher, TheLaserMountIsAccountedFor) {
  const auto walls = room();
  const LikelihoodField field = field_of(walls);
  const Pose2D base{2.0, 2.0, -40 * kDeg};
  const double forward = 0.25;
  Scan scan = cast(walls,
                   {base.x + forward * std::cos(base.theta),
                    base.y + forward * std::sin(base.theta), base.theta},
                   0.005);
  scan.mount_forward = forward;
  const ScanMatch m = match_scan(field, scan, {base.x + 0.06, base.y - 0.04, base.theta}, {});
  ASSERT_TRUE(m.accepted) << m.describe();
  EXPECT_NEAR(m.pose.x, base.x, 0.02);
  EXPECT_NEAR(m.pose.y, base.y, 0.02);
}

TEST(ScanMatcher, CorrectPointMovesASightingWithThePose) {
  // Seen 3 m straight ahead from a pose believed to face +x, while the robot faced 2 degrees left.
  const Pose2D believed{1, 1, 0}, truth{1, 1, 2 * kDeg};
  const Eigen::Vector3d p = correct_point({4, 1, 0.7}, believed, truth);
  EXPECT_NEAR(p.x(), 1 + 3 * std::cos(2 * kDeg), 1e-12);
  EXPECT_NEAR(p.y(), 1 + 3 * std::sin(2 * kDeg), 1e-12);
  EXPECT_DOUBLE_EQ(p.z(), 0.7);
  const Eigen::Vector3d shifted = correct_point({4, 1, 0.7}, believed, {1.1, 0.9, 0});
  EXPECT_NEAR(shifted.x(), 4.1, 1e-12);
  EXPECT_NEAR(shifted.y(), 0.9, 1e-12);
}

TEST(ScanMatcher, OptionsAreValidatedByName) {
  ScanMatchOptions o;
  o.window_xy_m = -1;
  try {
    o.validate();
    FAIL() << "a negative window was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("window_xy_m"), std::string::npos) << e.what();
  }
  o = {};
  o.coarse_step_xy_m = 1e-5;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = {};
  o.min_inlier_fraction = 1.5;
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace lookout::localization
