#include "vision/options.hpp"

#include <filesystem>
#include <fstream>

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
  EXPECT_DOUBLE_EQ(o.rfch.fields.intensity_weight, 0.4);   // beyond the notes
  EXPECT_DOUBLE_EQ(o.rfch.frame_background_weight, 0.0);   // beyond the notes, off
  EXPECT_DOUBLE_EQ(o.hypothesis_strongest_fraction, 0.5);  // beyond the paper
  EXPECT_DOUBLE_EQ(o.hypothesis_frame_weight, 64.0);       // beyond the paper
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
  auto& none = f.rfch.fields;
  none.normalized_colour = none.intensity = none.gradient_magnitude = none.laplacian = false;
  EXPECT_THROW(f.validate(), std::invalid_argument);
  VisionOptions w;
  w.vote_window_cells = 2;
  EXPECT_THROW(w.validate(), std::invalid_argument);
  VisionOptions r;
  r.sift_rough_matches = 11;  // above the adequate count
  EXPECT_THROW(r.validate(), std::invalid_argument);
  VisionOptions h;
  h.recognition_min_inliers = 3;  // a homography fits any 4 matches
  EXPECT_THROW(h.validate(), std::invalid_argument);
  VisionOptions d;
  d.recognition_max_distance_ratio = 0.5;  // a factor is at least 1 (0: off)
  EXPECT_THROW(d.validate(), std::invalid_argument);
  d.recognition_max_distance_ratio = 0.0;
  EXPECT_NO_THROW(d.validate());
  VisionOptions a;
  a.recognition_max_aspect_change = 0.9;
  EXPECT_THROW(a.validate(), std::invalid_argument);
}

TEST(VisionOptions, RecognitionDefaultsDoNotDependOnTrainingFeatures) {
  const VisionOptions o;
  EXPECT_EQ(o.recognition_min_matches, 6);
  EXPECT_EQ(o.recognition_min_inliers, 6);
  EXPECT_DOUBLE_EQ(o.recognition_min_outline_px, 100.0);
  EXPECT_DOUBLE_EQ(o.recognition_max_outline_image_area, 16.0);
  EXPECT_DOUBLE_EQ(o.recognition_max_aspect_change, 3.0);
  EXPECT_DOUBLE_EQ(o.recognition_max_distance_ratio, 3.0);
  EXPECT_EQ(o.sift_distance_min_inliers, 10);
  EXPECT_TRUE(o.confirm_rough_recognitions);
  EXPECT_DOUBLE_EQ(o.confirm_max_disagreement, 0.2);
  EXPECT_EQ(o.rfch.training_gains, (std::vector<double>{1.0, 0.8}));
}

std::filesystem::path write_yaml(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() /
                 ("lookout_vision_options_" + std::to_string(::getpid()) + "_" + name + ".yaml");
  std::ofstream(p) << "%YAML:1.0\n---\n" << text;
  return p;
}

std::string load_error(const std::filesystem::path& p) {
  try {
    load_vision_options(p);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(LoadVisionOptions, ReadsNestedKeysAndKeepsDefaults) {
  const auto p = write_yaml(
      "good",
      "vote_cell_px: 10\ngeometric_check: 1\nrfch:\n  clusters: 40\n"
      "  best_training_scale: 0\n  scale_mass_tolerance: 3\n  background_weight: 8\n"
      "  frame_background_weight: 16\n"
      "  fields:\n    scales_px: [1.5]\n    intensity_weight: 0.5\nthreshold:\n  blend: 0.5\n"
      "distance_vote_mass_max_box_cells: 5\ndistance_vote_mass_full_cell_vote: 0.3\n"
      "distance_label_region_margin_cells: -1\nhypothesis_strongest_fraction: 0\n"
      "hypothesis_frame_weight: 0\n"
      "recognition_min_matches: 9\nrecognition_min_inliers: 7\nrecognition_min_outline_px: 50\n"
      "recognition_max_outline_image_area: 4\nrecognition_max_aspect_change: 2.5\n"
      "recognition_max_distance_ratio: 2\nsift_distance_min_inliers: 12\n");
  const VisionOptions o = load_vision_options(p);
  EXPECT_EQ(o.recognition_min_matches, 9);
  EXPECT_EQ(o.recognition_min_inliers, 7);
  EXPECT_DOUBLE_EQ(o.recognition_min_outline_px, 50.0);
  EXPECT_DOUBLE_EQ(o.recognition_max_outline_image_area, 4.0);
  EXPECT_DOUBLE_EQ(o.recognition_max_aspect_change, 2.5);
  EXPECT_DOUBLE_EQ(o.recognition_max_distance_ratio, 2.0);
  EXPECT_EQ(o.sift_distance_min_inliers, 12);
  EXPECT_EQ(o.vote_cell_px, 10);
  EXPECT_TRUE(o.geometric_check);
  EXPECT_EQ(o.rfch.clusters, 40);
  EXPECT_FALSE(o.rfch.best_training_scale);
  EXPECT_DOUBLE_EQ(o.rfch.scale_mass_tolerance, 3.0);
  EXPECT_DOUBLE_EQ(o.rfch.background_weight, 8.0);
  EXPECT_DOUBLE_EQ(o.rfch.frame_background_weight, 16.0);
  EXPECT_EQ(o.distance_vote_mass_max_box_cells, 5);
  EXPECT_DOUBLE_EQ(o.distance_vote_mass_full_cell_vote, 0.3);
  EXPECT_EQ(o.distance_label_region_margin_cells, -1);
  EXPECT_DOUBLE_EQ(o.hypothesis_strongest_fraction, 0.0);
  EXPECT_DOUBLE_EQ(o.hypothesis_frame_weight, 0.0);
  EXPECT_EQ(o.rfch.fields.scales_px, std::vector<double>{1.5});
  EXPECT_DOUBLE_EQ(o.rfch.fields.intensity_weight, 0.5);
  EXPECT_DOUBLE_EQ(o.threshold.blend, 0.5);
  EXPECT_DOUBLE_EQ(o.middle_repeat_factor, 1.8);  // default kept
  std::filesystem::remove(p);
}

// Loading `yaml` (written as a file named after `name`) fails with an error that names `what`
// and the file.
void expect_error_names(const std::string& name, const std::string& yaml, const std::string& what) {
  const auto p = write_yaml(name, yaml);
  const std::string e = load_error(p);
  EXPECT_NE(e.find(what), std::string::npos) << e;
  EXPECT_NE(e.find(p.string()), std::string::npos) << e;
  std::filesystem::remove(p);
}

TEST(LoadVisionOptions, ErrorsNameTheFileAndTheKey) {
  expect_error_names("unknown", "rfch:\n  clusterz: 40\n", "'rfch.clusterz' is not a known option");
  expect_error_names("type", "vote_cell_px: fifteen\n", "'vote_cell_px' must be an integer");
  expect_error_names("tolerance", "rfch:\n  scale_mass_tolerance: 0.5\n",
                     "'rfch.scale_mass_tolerance'");
  expect_error_names("weight", "rfch:\n  background_weight: -1\n", "'rfch.background_weight'");
  expect_error_names("frame", "rfch:\n  frame_background_weight: 2000\n",
                     "'rfch.frame_background_weight'");
  expect_error_names("intensity", "rfch:\n  fields:\n    intensity_weight: -1\n",
                     "'rfch.fields.intensity_weight'");
  expect_error_names("range", "max_zoom: 200\n", "'max_zoom'");
  expect_error_names("full cell", "distance_vote_mass_full_cell_vote: 1.5\n",
                     "'distance_vote_mass_full_cell_vote'");
  expect_error_names("margin", "distance_label_region_margin_cells: -2\n",
                     "'distance_label_region_margin_cells'");
  expect_error_names("strongest", "hypothesis_strongest_fraction: 1.5\n",
                     "'hypothesis_strongest_fraction'");
  expect_error_names("hypothesis frame", "hypothesis_frame_weight: -3\n",
                     "'hypothesis_frame_weight'");
  EXPECT_THROW(load_vision_options("/nonexistent/vision.yaml"), std::invalid_argument);
}

// Inputs that once crashed or hung OpenCV's FileStorage parser (issue 21's fuzzing) are now plain
// errors naming the file: XML-looking text, a non-map root, a broken flow sequence, a key that is
// not a name, a huge list.
TEST(LoadVisionOptions, MalformedFilesAreErrorsNotCrashes) {
  auto error_for = [](const std::string& name, const std::string& text) {
    const auto p = std::filesystem::temp_directory_path() /
                   ("lookout_vision_options_raw_" + std::to_string(::getpid()) + "_" + name);
    std::ofstream(p) << text;
    const std::string e = load_error(p);
    std::filesystem::remove(p);
    EXPECT_NE(e.find(p.string()), std::string::npos) << name << ": " << e;
    return e;
  };
  error_for("xml", "<?xml ver=1?>");
  EXPECT_NE(error_for("root", "- 1\n- 2\n").find("must be a map"), std::string::npos);
  EXPECT_NE(error_for("flow", "rfch: {clusters: [1, 2\n").find("(syntax)"), std::string::npos);
  EXPECT_NE(error_for("key", "? [k]\n: 1\n").find("not a name"), std::string::npos);
  std::string many = "rfch:\n  training_scales: [";
  for (int i = 0; i < 100; ++i) many += "1, ";
  EXPECT_NE(error_for("many", many + "1]\n").find("up to 64 numbers"), std::string::npos);
  EXPECT_NE(error_for("nan", "max_zoom: .nan\n").find("must be a number"), std::string::npos);
  // launch_scripts/fuzz.sh: yaml-cpp gives ",/o" endless empty documents; it hung the alias check.
  EXPECT_NE(error_for("documents", ",/o").find("must be a map"), std::string::npos);
}

}  // namespace
}  // namespace lookout::vision
