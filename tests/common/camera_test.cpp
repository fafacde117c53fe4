// The camera description (common/camera.hpp): the paper's camera and its derived quantities.
#include "common/camera.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace lookout {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(CameraDescription, IsThePapersCamera) {
  const CameraDescription c = kPaperCamera;
  EXPECT_EQ(c.width_px, 320);
  EXPECT_EQ(c.height_px, 240);
  EXPECT_EQ(c.hfov_deg, 47.5);
  EXPECT_EQ(c.zoom_min, 1.0);
  EXPECT_EQ(c.zoom_max, 13.0);
  EXPECT_EQ(c.pan_min_deg, -100.0);
  EXPECT_EQ(c.pan_max_deg, 100.0);
  EXPECT_EQ(c.tilt_min_deg, -30.0);
  EXPECT_EQ(c.tilt_max_deg, 90.0);
  EXPECT_EQ(c.mount_height_m, 1.0);
  EXPECT_EQ(c.mount_forward_m, 0.0);
  EXPECT_EQ(c, CameraDescription{});
}

TEST(CameraDescription, FieldsOfViewAndFocalLength) {
  const CameraDescription c = kPaperCamera;
  EXPECT_DOUBLE_EQ(c.hfov_rad(), 47.5 * kDeg);
  EXPECT_DOUBLE_EQ(c.hfov_rad(1.0), 47.5 * kDeg);
  // Square pixels: the vertical field of view has tan(v/2) = tan(h/2) * 240 / 320.
  const double t = std::tan(47.5 * kDeg / 2.0);
  EXPECT_DOUBLE_EQ(c.vfov_rad(), 2.0 * std::atan(t * 0.75));
  EXPECT_NEAR(c.vfov_rad() / kDeg, 36.5, 0.1);
  // f = (W / 2) / tan(h / 2): about 364 px at 1x, and z times that at zoom z.
  EXPECT_DOUBLE_EQ(c.focal_length_px(), 160.0 / t);
  EXPECT_NEAR(c.focal_length_px(), 363.6, 0.1);
  EXPECT_DOUBLE_EQ(c.focal_length_px(13.0), 13.0 * 160.0 / t);
  // Zoom z divides tan(fov / 2) by z; the fields of view agree with the focal length.
  for (const double z : {1.0, 2.0, 6.5, 13.0}) {
    SCOPED_TRACE(z);
    EXPECT_DOUBLE_EQ(std::tan(c.hfov_rad(z) / 2.0), t / z);
    EXPECT_DOUBLE_EQ(c.hfov_rad(z), pinhole::fov_of(320, c.focal_length_px(z)));
    EXPECT_DOUBLE_EQ(c.vfov_rad(z), pinhole::fov_of(240, c.focal_length_px(z)));
    EXPECT_DOUBLE_EQ(c.zoom_for_hfov(c.hfov_rad(z)), z);
    EXPECT_DOUBLE_EQ(c.zoom_for_vfov(c.vfov_rad(z)), z);
  }
  EXPECT_EQ(c.clamp_zoom(0.5), 1.0);
  EXPECT_EQ(c.clamp_zoom(20.0), 13.0);
  EXPECT_EQ(c.clamp_zoom(4.0), 4.0);
}

TEST(CameraDescription, HeadLimitsInRadians) {
  const CameraDescription c = kPaperCamera;
  EXPECT_DOUBLE_EQ(c.pan_min_rad(), -100.0 * kDeg);
  EXPECT_DOUBLE_EQ(c.pan_max_rad(), 100.0 * kDeg);
  EXPECT_DOUBLE_EQ(c.tilt_min_rad(), -30.0 * kDeg);
  EXPECT_DOUBLE_EQ(c.tilt_max_rad(), std::numbers::pi / 2.0);
}

TEST(CameraDescription, AnotherCamera) {
  // A 640 x 480 camera 60 degrees wide zooming 2x to 10x: every quantity follows its numbers.
  CameraDescription c;
  c.width_px = 640;
  c.height_px = 480;
  c.hfov_deg = 60.0;
  c.zoom_min = 2.0;
  c.zoom_max = 10.0;
  EXPECT_DOUBLE_EQ(c.focal_length_px(), 320.0 / std::tan(30.0 * kDeg));
  EXPECT_DOUBLE_EQ(c.hfov_rad(2.0), 2.0 * std::atan(std::tan(30.0 * kDeg) / 2.0));
  EXPECT_DOUBLE_EQ(c.vfov_rad(2.0), 2.0 * std::atan(std::tan(30.0 * kDeg) * 0.75 / 2.0));
  EXPECT_EQ(c.clamp_zoom(1.0), 2.0);
  EXPECT_NE(c, kPaperCamera);
}

TEST(Pinhole, Relations) {
  const double h = 50.0 * kDeg;
  EXPECT_DOUBLE_EQ(pinhole::fov_of(400, pinhole::focal_length_px(400, h)), h);
  EXPECT_DOUBLE_EQ(pinhole::focal_length_px(400, h, 3.0), 3.0 * pinhole::focal_length_px(400, h));
  EXPECT_DOUBLE_EQ(pinhole::fov_at_zoom(h, 1.0), h);
  EXPECT_DOUBLE_EQ(pinhole::zoom_for_fov(h, pinhole::fov_at_zoom(h, 4.0)), 4.0);
  EXPECT_DOUBLE_EQ(pinhole::vertical_fov(h, 400, 400), h);
  EXPECT_DOUBLE_EQ(pinhole::vertical_fov(h, 400, 300, 2.0),
                   pinhole::fov_at_zoom(pinhole::vertical_fov(h, 400, 300), 2.0));
}

}  // namespace
}  // namespace lookout
