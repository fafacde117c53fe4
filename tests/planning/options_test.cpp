#include "planning/options.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <stdexcept>
#include <string>

namespace lookout::planning {
namespace {

std::string error_of(const PlannerOptions& o) {
  try {
    o.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(PlannerOptionsTest, DefaultsAreThePapers) {
  PlannerOptions o;
  EXPECT_EQ(error_of(o), "");
  EXPECT_DOUBLE_EQ(o.cell_size, 0.5);
  EXPECT_EQ(o.pan_directions, 16);
  EXPECT_EQ(o.views_per_pair, 1);
  EXPECT_DOUBLE_EQ(o.tilt_distance, 2.0);
  EXPECT_DOUBLE_EQ(o.object_height_min, 0.0);
  EXPECT_DOUBLE_EQ(o.object_height_max, 2.0);
  EXPECT_DOUBLE_EQ(o.camera_height, 1.0);
  EXPECT_EQ(o.image_width, 320);
  EXPECT_EQ(o.image_height, 240);
  EXPECT_DOUBLE_EQ(o.zoom_min, 1.0);
  EXPECT_DOUBLE_EQ(o.zoom_max, 13.0);
  EXPECT_EQ(o.vote_cell_pixels, 15);
  EXPECT_NEAR(o.horizontal_fov * 180.0 / std::numbers::pi, 47.5, 1e-12);
  // tan(v/2) = tan(h/2) * 240 / 320.
  EXPECT_NEAR(o.vertical_fov() * 180.0 / std::numbers::pi, 36.527, 1e-3);
  EXPECT_NEAR(o.focal_length_pixels(), 363.628, 1e-3);
}

TEST(PlannerOptionsTest, ErrorsNameKeyAndRange) {
  PlannerOptions o;
  o.cell_size = 0.0;
  EXPECT_NE(error_of(o).find("cell_size"), std::string::npos);
  EXPECT_NE(error_of(o).find("(0, inf)"), std::string::npos);
  o = {};
  o.cell_size = -0.5;
  EXPECT_NE(error_of(o).find("cell_size"), std::string::npos);
  o = {};
  o.pan_directions = 0;
  EXPECT_NE(error_of(o).find("pan_directions"), std::string::npos);
  o = {};
  o.views_per_pair = 0;
  EXPECT_NE(error_of(o).find("views_per_pair"), std::string::npos);
  o = {};
  o.object_height_max = -1.0;
  EXPECT_NE(error_of(o).find("object_height_max"), std::string::npos);
  o = {};
  o.zoom_max = 0.5;
  EXPECT_NE(error_of(o).find("zoom_max"), std::string::npos);
  o = {};
  o.horizontal_fov = 4.0;
  EXPECT_NE(error_of(o).find("horizontal_fov"), std::string::npos);
  o = {};
  o.vote_cell_pixels = 500;
  EXPECT_NE(error_of(o).find("vote_cell_pixels"), std::string::npos);
}

}  // namespace
}  // namespace lookout::planning
