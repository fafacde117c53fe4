#include "vision/localization.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace lookout::vision {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Localization, ImageCentreStraightAheadIsAtTheDistanceInFront) {
  const CameraModel cam{VisionOptions{}};
  const Eigen::Vector3d p = localize_object({}, {}, {0, 0, 1}, {160, 120}, 2.0, cam);
  EXPECT_NEAR(p.x(), 2.0, 1e-12);
  EXPECT_NEAR(p.y(), 0.0, 1e-12);
  EXPECT_NEAR(p.z(), 1.0, 1e-12);  // camera 1 m above the floor
}

TEST(Localization, PanTiltRobotPoseAndImageOffsetCompose) {
  const CameraModel cam{VisionOptions{}};
  // Robot at (1, 2) facing +y; camera panned 90 deg left: looking along -x in the map.
  const RobotPose robot{1.0, 2.0, kPi / 2};
  const Eigen::Vector3d p = localize_object(robot, {}, {kPi / 2, 0, 1}, {160, 120}, 3.0, cam);
  EXPECT_NEAR(p.x(), 1.0 - 3.0, 1e-9);
  EXPECT_NEAR(p.y(), 2.0, 1e-9);
  // A pixel at the right edge of the image lies half the field of view to the right.
  const Eigen::Vector3d q = localize_object({}, {}, {0, 0, 1}, {320, 120}, 2.0, cam);
  EXPECT_NEAR(std::atan2(-q.y(), q.x()), cam.hfov_rad(1) / 2, 1e-9);
  // Tilted up 30 deg, image centre: height rises by d * tan(30).
  const Eigen::Vector3d t = localize_object({}, {}, {0, kPi / 6, 1}, {160, 120}, 2.0, cam);
  EXPECT_NEAR(t.z(), 1.0 + 2.0 * std::sin(kPi / 6), 1e-9);
  EXPECT_NEAR(std::hypot(t.x(), t.z() - 1.0), 2.0, 1e-9);
  EXPECT_THROW(localize_object({}, {}, {}, {160, 120}, 0.0, cam), std::invalid_argument);
}

TEST(Localization, PointingAtAPixelCentresIt) {
  const CameraModel cam{VisionOptions{}};
  const CameraState from{0.3, -0.1, 2.0};
  const cv::Point2d pixel(250, 40);
  const CameraState to = point_camera_at(from, pixel, 5.0, cam);
  EXPECT_DOUBLE_EQ(to.zoom, 5.0);
  const Eigen::Vector3d a = pixel_ray(from, pixel, cam).normalized();
  const Eigen::Vector3d b = pixel_ray(to, {160, 120}, cam).normalized();
  EXPECT_NEAR((a - b).norm(), 0.0, 1e-9);
  EXPECT_LT(to.pan_rad, from.pan_rad);    // right of centre: pan decreases
  EXPECT_GT(to.tilt_rad, from.tilt_rad);  // above centre: tilt increases
}

TEST(Localization, AnObjectOnTheFloorRestsWhereItsRayMeetsHalfItsHeight) {
  // Camera 1 m up; a 0.4 m tall object truly 2 m ahead on the floor (centre at 0.2 m), seen
  // along the ray to it but estimated 1.6 m away: 0.36 m up, 0.4 m short.
  const Eigen::Vector3d camera(0, 0, 1), truth(2, 0, 0.2);
  const Eigen::Vector3d estimate = camera + 0.8 * (truth - camera);
  const auto on_floor = rest_on_floor(camera, estimate, 0.4, 0.3, 0.5);
  ASSERT_TRUE(on_floor);
  EXPECT_NEAR((*on_floor - truth).norm(), 0.0, 1e-9);
  // On a table (bottom estimated 0.9 m up): left where it is.
  EXPECT_FALSE(rest_on_floor(camera, {2, 0, 1.0}, 0.2, 0.3, 0.5));
  // The plane crossing would more than halve or double the distance: not trusted.
  EXPECT_FALSE(rest_on_floor(camera, camera + 0.5 * (truth - camera), 0.4, 0.3, 0.5));
  // Seen level or from below: the ray never meets the plane ahead.
  EXPECT_FALSE(rest_on_floor({0, 0, 0.1}, {2, 0, 0.2}, 0.4, 0.3, 0.5));
  EXPECT_FALSE(rest_on_floor(camera, {2, 0, 1.0}, 2.0, 0.3, 0.5));
  // The camera position is the mount turned with the robot.
  CameraMount mount;
  mount.position_m = {0.1, 0.0, 1.2};
  const Eigen::Vector3d c = camera_position({1.0, 2.0, kPi / 2}, mount);
  EXPECT_NEAR(c.x(), 1.0, 1e-12);
  EXPECT_NEAR(c.y(), 2.1, 1e-12);
  EXPECT_NEAR(c.z(), 1.2, 1e-12);
}

}  // namespace
}  // namespace lookout::vision
