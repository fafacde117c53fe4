#include "vision/options.hpp"

#include <gtest/gtest.h>

namespace lookout::vision {
namespace {

TEST(VisionOptions, DefaultsAreThePapers) {
  const VisionOptions o;
  EXPECT_EQ(o.vote_cell_px, 15);
  EXPECT_EQ(o.sift_adequate_matches, 10);
  EXPECT_EQ(o.sift_rough_matches, 4);
  EXPECT_DOUBLE_EQ(o.sift_distance_below_magnification, 3.0);
  EXPECT_DOUBLE_EQ(o.middle_repeat_factor, 1.8);
  EXPECT_DOUBLE_EQ(o.recognition_skip_factor, 1.2);
  EXPECT_DOUBLE_EQ(o.window_removal_overlap, 0.20);
  EXPECT_DOUBLE_EQ(o.window_removal_hypothesis_ratio, 3.0);
  EXPECT_DOUBLE_EQ(o.middle_magnification_min, 0.70);
  EXPECT_DOUBLE_EQ(o.middle_magnification_max, 0.75);
  EXPECT_DOUBLE_EQ(o.recognition_fraction, 0.05);
  EXPECT_DOUBLE_EQ(o.min_zoom, 1.0);
  EXPECT_DOUBLE_EQ(o.max_zoom, 13.0);
  EXPECT_EQ(o.image_width_px, 320);
  EXPECT_EQ(o.image_height_px, 240);
  EXPECT_DOUBLE_EQ(o.hfov_at_1x_deg, 47.5);
  EXPECT_EQ(o.rfch.clusters, 80);
  EXPECT_EQ(o.rfch.radius_px, 10);
  EXPECT_NO_THROW(o.validate());
}

TEST(VisionOptions, ValidateNamesTheKeyAndTheRange) {
  VisionOptions o;
  o.vote_cell_px = 0;
  try {
    o.validate();
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("vote_cell_px"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("[2, 200]"), std::string::npos) << e.what();
  }
  VisionOptions m;
  m.middle_magnification_max = 0.6;  // below the minimum
  EXPECT_THROW(m.validate(), std::invalid_argument);
  VisionOptions f;
  f.rfch.fields = {false, false, false, false, {1.0}, 1.0};
  EXPECT_THROW(f.validate(), std::invalid_argument);
  VisionOptions w;
  w.vote_window_cells = 2;
  EXPECT_THROW(w.validate(), std::invalid_argument);
  VisionOptions r;
  r.sift_rough_matches = 11;  // above the adequate count
  EXPECT_THROW(r.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace lookout::vision
