#include "vision/zoom.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace lookout::vision {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(CameraModel, FieldOfViewShrinksWithZoom) {
  const CameraModel cam{VisionOptions{}};
  EXPECT_NEAR(cam.hfov_rad(1.0), 47.5 * kDeg, 1e-12);
  EXPECT_NEAR(std::tan(cam.hfov_rad(4.0) / 2), std::tan(47.5 * kDeg / 2) / 4, 1e-12);
  EXPECT_NEAR(std::tan(cam.vfov_rad(1.0) / 2), std::tan(47.5 * kDeg / 2) * 0.75, 1e-12);
  EXPECT_NEAR(cam.focal_px(1.0), 160.0 / std::tan(47.5 * kDeg / 2), 1e-9);
  EXPECT_NEAR(cam.zoom_for_hfov(cam.hfov_rad(6.5)), 6.5, 1e-9);
  EXPECT_DOUBLE_EQ(cam.clamp_zoom(20.0), 13.0);
  EXPECT_DOUBLE_EQ(cam.clamp_zoom(0.5), 1.0);
}

TEST(RequiredMagnification, EquationOneFillsTheImageWidthForAWideObject) {
  const CameraModel cam{VisionOptions{}};
  // 0.4 m x 0.1 m object (wide) trained at 400 x 100 px: W_im/W_tr = 0.8 < H_im/H_tr = 2.4.
  const auto z = required_magnification(2.0, 0.4, 0.1, {400, 100}, cam);
  EXPECT_TRUE(z.width_limited);
  const double alpha = 2 * std::atan(0.4 / (2 * 2.0));
  EXPECT_NEAR(z.unclamped, std::tan(47.5 * kDeg / 2) / std::tan(alpha / 2), 1e-9);
  // The object then spans exactly the image width.
  EXPECT_NEAR(cam.focal_px(z.magnification) * 0.4 / 2.0, 320.0, 1e-6);
}

TEST(RequiredMagnification, AspectRuleUsesHeightForATallObject) {
  const CameraModel cam{VisionOptions{}};
  // 0.1 m x 0.4 m (tall) at 100 x 400 px: W_im/W_tr = 3.2 >= H_im/H_tr = 0.6, so beta.
  const auto z = required_magnification(2.0, 0.1, 0.4, {100, 400}, cam);
  EXPECT_FALSE(z.width_limited);
  EXPECT_NEAR(cam.focal_px(z.magnification) * 0.4 / 2.0, 240.0, 1e-6);  // fills the height
  // The lower of the two magnifications is the one chosen: the width would allow more.
  const auto by_width = cam.zoom_for_hfov(2 * std::atan(0.1 / 4.0));
  EXPECT_LT(z.magnification, by_width);
}

TEST(RequiredMagnification, ClampsToTheZoomRangeAndRejectsBadInput) {
  const CameraModel cam{VisionOptions{}};
  const auto far = required_magnification(40.0, 0.1, 0.1, {100, 100}, cam);
  EXPECT_DOUBLE_EQ(far.magnification, 13.0);
  EXPECT_GT(far.unclamped, 13.0);
  EXPECT_DOUBLE_EQ(required_magnification(0.1, 1.0, 1.0, {10, 10}, cam).magnification, 1.0);
  EXPECT_THROW(required_magnification(0.0, 0.1, 0.1, {10, 10}, cam), std::invalid_argument);
  EXPECT_THROW(required_magnification(1.0, -0.1, 0.1, {10, 10}, cam), std::invalid_argument);
  EXPECT_THROW(required_magnification(1.0, 0.1, 0.1, {0, 10}, cam), std::invalid_argument);
}

}  // namespace
}  // namespace lookout::vision
