#include "planning/views.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace lookout::planning {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(ViewsTest, WrapAndPans) {
  EXPECT_NEAR(wrap_angle(3 * std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(wrap_angle(-0.5 - 2 * std::numbers::pi), -0.5, 1e-12);
  EXPECT_NEAR(candidate_pan(4, 16), 90 * kDeg, 1e-12);
  EXPECT_NEAR(candidate_pan(12, 16), -90 * kDeg, 1e-12);
}

TEST(ViewsTest, FieldOfViewIsTheHalfAngleAroundThePan) {
  const Eigen::Vector2d o(1, 1);
  const double half = 47.5 / 2 * kDeg;
  EXPECT_TRUE(in_field_of_view(o, 0.0, half, {3, 1 + 2 * std::tan(23 * kDeg)}));
  EXPECT_FALSE(in_field_of_view(o, 0.0, half, {3, 1 + 2 * std::tan(24 * kDeg)}));
  // Across the +-pi seam.
  EXPECT_TRUE(in_field_of_view(o, std::numbers::pi, half, {-1, 1.1}));
  EXPECT_TRUE(in_field_of_view(o, -std::numbers::pi, half, {-1, 0.9}));
  EXPECT_FALSE(in_field_of_view(o, 0.0, half, o));
}

TEST(ViewsTest, CandidatesRespectDistanceAndDirection) {
  PlannerOptions opt;
  opt.pan_directions = 4;
  ObjectConstraints near{0.0, 1.5, 0.0, 1.5};
  ObjectConstraints far{0.0, 10.0, 0.0, 10.0};
  // Cell 0 one metre east, cell 1 three metres north.
  const auto c = candidate_views({{0, 0}}, {0}, {{1, 0}, {0, 3}}, {near, far}, opt);
  ASSERT_EQ(c.views.size(), 2u);
  EXPECT_EQ(c.views[0].direction, 0);
  EXPECT_EQ(c.pairs[0], (std::vector<std::uint32_t>{0, 2}));  // near@cell0, far@cell0
  EXPECT_EQ(c.views[1].direction, 1);
  EXPECT_EQ(c.pairs[1], (std::vector<std::uint32_t>{3}));  // far@cell1 only: near cannot reach
}

TEST(ViewsTest, SeveralViewsPerPairComeFromDifferentNodes) {
  PlannerOptions opt;  // 16 directions, 47.5 degrees: every bearing is in two or three of them
  ObjectConstraints any{0.0, 10.0, 0.0, 10.0};
  const std::vector<Eigen::Vector2d> cell{{2, 0.3}};
  const auto one = candidate_views({{0, 0}}, {0}, cell, {any}, opt);
  EXPECT_GE(one.views.size(), 2u);  // views_per_pair 1: every direction that sees the cell
  opt.views_per_pair = 2;
  const auto two = candidate_views({{0, 0}, {4, 0}}, {0, 1}, cell, {any}, opt);
  // Each node offers the pair once, in its most central direction.
  ASSERT_EQ(two.views.size(), 2u);
  EXPECT_NE(two.views[0].node, two.views[1].node);
  EXPECT_EQ(two.views[0].direction, 0);  // the cell lies at 8.5 degrees: 0 is nearer than 22.5
  EXPECT_EQ(two.views[1].direction, 8);  // from (4, 0) at 171.5 degrees: 180 is nearest
}

TEST(ViewsTest, TiltsCoverTheHeightBoundsWithoutOverlap) {
  const PlannerOptions opt;
  const double v = opt.vertical_fov();
  for (double d : {0.3, 0.6, 1.0, 1.5, 1.99}) {
    auto tilts = select_tilts(d, opt);
    ASSERT_FALSE(tilts.empty()) << d;
    tilts.push_back(0.0);
    std::sort(tilts.begin(), tilts.end());
    const double lower = std::atan2(opt.object_height_min - opt.camera_height, d);
    const double upper = std::atan2(opt.object_height_max - opt.camera_height, d);
    EXPECT_LE(tilts.front() - v / 2, lower + 1e-9) << d;
    EXPECT_GE(tilts.back() + v / 2, upper - 1e-9) << d;
    for (std::size_t k = 1; k < tilts.size(); ++k)
      EXPECT_NEAR(tilts[k] - tilts[k - 1], v, 1e-9) << d;  // edge to edge: no overlap, no gap
    // No view is wasted: without the outermost one on either side a bound would be uncovered.
    if (tilts.front() < 0.0) {
      EXPECT_GT(tilts[1] - v / 2, lower) << d;
    }
    if (tilts.back() > 0.0) {
      EXPECT_LT(tilts[tilts.size() - 2] + v / 2, upper) << d;
    }
  }
  // At 1 m the bounds are at -45 and +45 degrees: one view up, one down.
  const auto one_m = select_tilts(1.0, opt);
  ASSERT_EQ(one_m.size(), 2u);
  EXPECT_NEAR(one_m[0], v, 1e-12);
  EXPECT_NEAR(one_m[1], -v, 1e-12);
  // Far cells fit in the tilt-0 view.
  EXPECT_TRUE(select_tilts(5.0, opt).empty());
}

TEST(ViewsTest, TiltsAreClampedToTheCameraRange) {
  PlannerOptions opt;
  opt.tilt_max = 0.0;
  opt.tilt_min = -30 * kDeg;
  const auto tilts = select_tilts(0.3, opt);
  ASSERT_EQ(tilts.size(), 1u);
  EXPECT_NEAR(tilts[0], -30 * kDeg, 1e-12);
}

}  // namespace
}  // namespace lookout::planning
