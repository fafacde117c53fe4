// The PTZ head rejects out-of-range commands and models motion time.
#include "drivers/sim/ptz.hpp"

#include <gtest/gtest.h>

#include <numbers>

using namespace lookout::sim;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

TEST(PtzTest, RejectsValuesOutOfRangeWithAnErrorState) {
  PtzModel ptz(PtzOptions{});
  EXPECT_FALSE(ptz.command({101 * kDeg, 0, 1}));
  EXPECT_NE(ptz.error().find("pan"), std::string::npos) << ptz.error();
  EXPECT_FALSE(ptz.command({0, -31 * kDeg, 1}));
  EXPECT_NE(ptz.error().find("tilt"), std::string::npos) << ptz.error();
  EXPECT_FALSE(ptz.command({0, 0, 13.5}));
  EXPECT_NE(ptz.error().find("zoom"), std::string::npos) << ptz.error();
  EXPECT_FALSE(ptz.command({0, 0, 0.5}));
  EXPECT_TRUE(ptz.settled());  // the target did not change
  EXPECT_TRUE(ptz.command({-100 * kDeg, 90 * kDeg, 13}));
  EXPECT_TRUE(ptz.error().empty());
}

TEST(PtzTest, ModelsMotionTimeAndSettles) {
  PtzModel ptz(PtzOptions{});
  ASSERT_TRUE(ptz.command({90 * kDeg, 45 * kDeg, 1}));
  EXPECT_NEAR(ptz.time_to_settle(), 1.0, 1e-9);  // 90 deg at 90 deg/s, tilt in parallel
  ptz.advance(0.5);
  EXPECT_FALSE(ptz.settled());
  EXPECT_NEAR(ptz.current().pan, 45 * kDeg, 1e-9);
  EXPECT_NEAR(ptz.current().tilt, 45 * kDeg, 1e-9);
  ptz.advance(0.5);
  EXPECT_TRUE(ptz.settled());
  ASSERT_TRUE(ptz.command({90 * kDeg, 45 * kDeg, 13}));
  EXPECT_NEAR(ptz.time_to_settle(), 2.0, 1e-9);  // full zoom range in 2 s
  ptz.advance(1.0);
  EXPECT_NEAR(ptz.current().zoom, 7.0, 1e-9);
  ptz.advance(5.0);
  EXPECT_TRUE(ptz.settled());
  EXPECT_NEAR(ptz.modeled_time(), 7.0, 1e-9);
}

TEST(PtzTest, InvalidOptionsAreRejected) {
  PtzOptions o;
  o.zoom_max = 0.5;
  EXPECT_THROW(PtzModel{o}, std::invalid_argument);
  const auto err = o.validate();
  ASSERT_TRUE(err);
  EXPECT_EQ(err->key, "zoom_max");
}
