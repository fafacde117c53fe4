#include "components/search/scan_localizer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "components/runtime/time.hpp"

namespace lookout::search {
namespace {

// A 4 x 3 m room at 5 cm cells, its walls one cell thick on the grid's border.
nav_msgs::msg::OccupancyGrid room_map() {
  nav_msgs::msg::OccupancyGrid m;
  m.info.resolution = 0.05f;
  m.info.width = 80;
  m.info.height = 60;
  m.info.origin.orientation.w = 1.0;
  m.data.assign(80 * 60, 0);
  for (uint32_t j = 0; j < 60; ++j)
    for (uint32_t i = 0; i < 80; ++i)
      if (i == 0 || j == 0 || i == 79 || j == 59) m.data[j * 80 + i] = 100;
  return m;
}

// The scan of that room's walls (cell centres 0.025 m and 3.975 / 2.975 m) from a pose.
sensor_msgs::msg::LaserScan scan_from(double x, double y, double theta, double stamp) {
  sensor_msgs::msg::LaserScan s;
  s.header.stamp = runtime::to_stamp<builtin_interfaces::msg::Time>(stamp);
  s.angle_min = static_cast<float>(-std::numbers::pi / 2);
  s.angle_increment = static_cast<float>(std::numbers::pi / 360);
  s.angle_max = static_cast<float>(std::numbers::pi / 2);
  s.range_min = 0.02f;
  s.range_max = 8.0f;
  for (int i = 0; i < 361; ++i) {
    const double a = theta + s.angle_min + i * s.angle_increment;
    const double c = std::cos(a), d = std::sin(a);
    double t = std::numeric_limits<double>::infinity();
    if (c > 1e-9) t = std::min(t, (3.975 - x) / c);
    if (c < -1e-9) t = std::min(t, (0.025 - x) / c);
    if (d > 1e-9) t = std::min(t, (2.975 - y) / d);
    if (d < -1e-9) t = std::min(t, (0.025 - y) / d);
    s.ranges.push_back(static_cast<float>(t));
  }
  return s;
}

geometry_msgs::msg::Pose2D pose(double x, double y, double theta) {
  geometry_msgs::msg::Pose2D p;
  p.x = x;
  p.y = y;
  p.theta = theta;
  return p;
}

TEST(ScanLocalizer, RefinesFromAScanTakenAtRestOnly) {
  ScanLocalizer l({}, 0.0);
  const auto estimate = pose(1.56, 1.47, 0.5 + 0.04);
  EXPECT_EQ(l.refine(estimate, 10.0).reason, "no map");
  l.set_map(room_map());
  // The only scan was taken before the robot stopped at 10 s.
  l.add_scan(scan_from(1.0, 1.0, 0.2, 9.0));
  EXPECT_EQ(l.refine(estimate, 10.0).reason, "no laser scan taken since the robot stopped");
  l.add_scan(scan_from(1.5, 1.5, 0.5, 10.0));
  const auto m = l.refine(estimate, 10.0);
  ASSERT_TRUE(m.accepted) << m.describe();
  EXPECT_NEAR(m.pose.x, 1.5, 0.02);
  EXPECT_NEAR(m.pose.y, 1.5, 0.02);
  EXPECT_NEAR(m.pose.theta, 0.5, 0.01);
  // An older scan arriving late does not replace it; one stop is matched once.
  l.add_scan(scan_from(1.0, 1.0, 0.2, 9.5));
  EXPECT_NEAR(l.refine(estimate, 10.0).pose.x, m.pose.x, 1e-12);
}

TEST(ScanLocalizer, ABadMapIsRefusedAndTheOldOneKept) {
  ScanLocalizer l({}, 0.0);
  l.set_map(room_map());
  auto bad = room_map();
  bad.data.pop_back();
  EXPECT_THROW(l.set_map(bad), std::invalid_argument);
  l.add_scan(scan_from(2.0, 1.0, -0.3, 5.0));
  EXPECT_TRUE(l.refine(pose(2.03, 1.02, -0.32), 5.0).accepted);
}

}  // namespace
}  // namespace lookout::search
