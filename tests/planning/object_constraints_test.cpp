#include "planning/object_constraints.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace lookout::planning {
namespace {

ObjectModel book() {
  return ObjectModel{"book", 0.20, 0.25, true, {}, {}, {}, {}};
}

TEST(ObjectConstraintsTest, BookFromTheCameraModel) {
  const PlannerOptions o;
  const double f = 320.0 / (2.0 * std::tan(47.5 / 2.0 * std::numbers::pi / 180.0));
  const ObjectConstraints c = compute_constraints(book(), o);
  // Fills the 1x image: height-limited, 0.25 m over 240 px.
  EXPECT_NEAR(c.recognition_min, 0.25 * f / 240.0, 1e-12);
  EXPECT_NEAR(c.recognition_min, 0.3788, 1e-4);
  // Fills the 13x image.
  EXPECT_NEAR(c.recognition_max, 13.0 * c.recognition_min, 1e-12);
  // Shrinks to one 15 px vote cell at 1x (smaller side).
  EXPECT_NEAR(c.detection_max, 0.20 * f / 15.0, 1e-12);
  EXPECT_NEAR(c.detection_max, 4.848, 1e-3);
  EXPECT_DOUBLE_EQ(c.detection_min, c.recognition_min);
  EXPECT_DOUBLE_EQ(c.min_distance(), c.recognition_min);
  EXPECT_DOUBLE_EQ(c.max_distance(), c.detection_max);
  EXPECT_TRUE(c.admits(2.0));
  EXPECT_FALSE(c.admits(0.3));
  EXPECT_FALSE(c.admits(5.0));
}

TEST(ObjectConstraintsTest, SmallObjectsHaveShorterRange) {
  const PlannerOptions o;
  ObjectModel cup{"cup", 0.08, 0.10, true, {}, {}, {}, {}};
  EXPECT_LT(compute_constraints(cup, o).max_distance(),
            compute_constraints(book(), o).max_distance());
  EXPECT_NEAR(compute_constraints(cup, o).max_distance(), 0.08 * o.focal_length_pixels() / 15.0,
              1e-12);
}

TEST(ObjectConstraintsTest, LargerVoteCellsShortenDetection) {
  PlannerOptions o;
  const double at15 = compute_constraints(book(), o).detection_max;
  o.vote_cell_pixels = 30;
  EXPECT_NEAR(compute_constraints(book(), o).detection_max, at15 / 2.0, 1e-12);
}

TEST(ObjectConstraintsTest, DetectionVoteCellsScaleTheDetectionRange) {
  PlannerOptions o;
  const double one = compute_constraints(book(), o).detection_max;
  o.detection_vote_cells = 2.0;
  EXPECT_NEAR(compute_constraints(book(), o).detection_max, one / 2.0, 1e-12);
  EXPECT_NEAR(compute_constraints(book(), o).detection_max, 0.20 * o.focal_length_pixels() / 30.0,
              1e-12);
  o.detection_vote_cells = 0.5;
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

TEST(ObjectConstraintsTest, FinalZoomFillsTheImageAndBoundsTheReachableTilt) {
  PlannerOptions o;
  o.tilt_min = -30.0 * std::numbers::pi / 180.0;
  const ObjectConstraints c = compute_constraints(book(), o);
  EXPECT_NEAR(c.final_zoom(2.0 * c.recognition_min, o), 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(c.final_zoom(0.1, o), o.zoom_min);
  EXPECT_DOUBLE_EQ(c.final_zoom(100.0, o), o.zoom_max);
  const double deg = std::numbers::pi / 180.0;
  // At zoom 4 the vertical field is about +-4.6 degrees: -33 is held at tilt -30, -36 is not.
  const double d = 4.0 * c.recognition_min;
  const double half = o.vertical_fov_at(4.0) / 2.0;
  EXPECT_NEAR(half, std::atan(std::tan(o.vertical_fov() / 2.0) / 4.0), 1e-12);
  EXPECT_TRUE(c.tilt_reachable(-33.0 * deg, d, o));
  EXPECT_FALSE(c.tilt_reachable(-36.0 * deg, d, o));
  EXPECT_TRUE(c.tilt_reachable(-30.0 * deg - half + 1e-6, d, o));
  // At 1x the whole +-18 degree field helps: -45 is still in the frame.
  EXPECT_TRUE(c.tilt_reachable(-45.0 * deg, c.recognition_min, o));
  EXPECT_TRUE(c.tilt_reachable(80.0 * deg, d, o));
}

TEST(ObjectConstraintsTest, UserOverridesWin) {
  ObjectModel b = book();
  b.detection_max = 3.0;
  b.recognition_min = 1.0;
  const ObjectConstraints c = compute_constraints(b, PlannerOptions{});
  EXPECT_DOUBLE_EQ(c.detection_max, 3.0);
  EXPECT_DOUBLE_EQ(c.recognition_min, 1.0);
  EXPECT_DOUBLE_EQ(c.min_distance(), 1.0);
  EXPECT_DOUBLE_EQ(c.max_distance(), 3.0);
}

std::string error_of(const ObjectModel& m) {
  try {
    compute_constraints(m, PlannerOptions{});
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ObjectConstraintsTest, MinAboveMaxIsAnErrorNamingTheObject) {
  ObjectModel b = book();
  b.detection_min = 3.0;
  b.detection_max = 2.0;
  const std::string msg = error_of(b);
  EXPECT_NE(msg.find("'book'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("detection min distance 3 m is above its max distance 2 m"), std::string::npos)
      << msg;
  b = book();
  b.recognition_max = 0.1;  // below the computed recognition min
  EXPECT_NE(error_of(b).find("recognition"), std::string::npos);
  b = book();
  b.detection_min = 4.9;  // detection [4.9, 4.85] is empty
  EXPECT_NE(error_of(b).find("detection"), std::string::npos);
}

TEST(ObjectConstraintsTest, BadSizesAndNames) {
  ObjectModel b = book();
  b.width = 0.0;
  EXPECT_NE(error_of(b).find("width and height"), std::string::npos);
  EXPECT_THROW(compute_constraints(std::vector<ObjectModel>{book(), book()}, PlannerOptions{}),
               std::invalid_argument);
  ObjectModel unnamed = book();
  unnamed.name.clear();
  EXPECT_THROW(compute_constraints(std::vector<ObjectModel>{unnamed}, PlannerOptions{}),
               std::invalid_argument);
}

}  // namespace
}  // namespace lookout::planning
