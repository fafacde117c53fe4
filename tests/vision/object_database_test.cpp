#include "vision/object_database.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "tests/vision/vision_test_support.hpp"
#include "vision/threshold.hpp"

namespace lookout::vision {
namespace {

namespace fs = std::filesystem;

class Database : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const VisionOptions options;  // the default background weight: every field is written
    ASSERT_GT(options.rfch.background_weight, 0.0);
    model_ = new ObjectModel(train_object(testing::box_training_input(), options));
  }
  static void TearDownTestSuite() { delete model_; }
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("lookout_vision_db_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    ObjectDatabase db;
    db.add(*model_);
    db.save(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  void rewrite_entry(const std::string& from, const std::string& to) {
    const fs::path p = dir_ / "box.yaml";
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    std::string text = ss.str();
    const size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    std::ofstream(p) << text;
  }
  std::string load_error() {
    try {
      ObjectDatabase::load(dir_);
    } catch (const DatabaseError& e) {
      return e.what();
    }
    return "";
  }
  static ObjectModel* model_;
  fs::path dir_;
};
ObjectModel* Database::model_ = nullptr;

TEST_F(Database, SavesAndLoadsEveryField) {
  const ObjectDatabase db = ObjectDatabase::load(dir_);
  ASSERT_EQ(db.names(), std::vector<std::string>{"box"});
  const ObjectModel& m = db.get("box");
  EXPECT_EQ(m.width_m, model_->width_m);
  EXPECT_EQ(m.height_m, model_->height_m);
  EXPECT_EQ(m.roi, model_->roi);
  EXPECT_DOUBLE_EQ(m.threshold, model_->threshold);
  EXPECT_EQ(m.threshold_method, "automatic");
  EXPECT_EQ(cv::norm(m.rfch.centres, model_->rfch.centres, cv::NORM_INF), 0.0);
  EXPECT_EQ(m.rfch.histogram, model_->rfch.histogram);
  ASSERT_EQ(model_->rfch.scale_histograms.size(), 2u);  // the default second and third scales
  EXPECT_EQ(m.rfch.scale_histograms, model_->rfch.scale_histograms);
  EXPECT_EQ(m.rfch.scale_mass_tolerance, model_->rfch.scale_mass_tolerance);
  ASSERT_EQ(model_->rfch.bin_weights.size(), 3u);  // trained with backgrounds: weighted
  EXPECT_EQ(m.rfch.bin_weights, model_->rfch.bin_weights);
  EXPECT_GT(m.rfch.scale_mass_tolerance, 0.0);
  EXPECT_EQ(m.rfch.fields, model_->rfch.fields);
  EXPECT_DOUBLE_EQ(m.rfch.fields.intensity_weight, 0.4);
  EXPECT_EQ(m.rfch.frame_background_weight, model_->rfch.frame_background_weight);
  EXPECT_FLOAT_EQ(m.rfch.rejection_distance, model_->rfch.rejection_distance);
  EXPECT_EQ(m.sift.size(), model_->sift.size());
  EXPECT_EQ(cv::norm(m.sift.descriptors, model_->sift.descriptors, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(m.training_image, model_->training_image, cv::NORM_INF), 0.0);
  // The loaded model votes exactly as the trained one.
  const cv::Mat scene = testing::to_camera_size(testing::load_photo("box_in_scene.png"));
  EXPECT_EQ(cv::norm(compute_vote_matrix(scene, m.rfch, {}).votes,
                     compute_vote_matrix(scene, model_->rfch, {}).votes, cv::NORM_INF),
            0.0);
}

// A database cached under other options (an older default) is recognized as such.
TEST_F(Database, TrainedWithComparesTheModelToTheOptions) {
  const VisionOptions defaults;
  EXPECT_TRUE(trained_with(*model_, defaults));
  EXPECT_TRUE(trained_with(ObjectDatabase::load(dir_).get("box"), defaults));
  VisionOptions full = defaults;
  full.rfch.fields.intensity_weight = 1.0;
  EXPECT_FALSE(trained_with(*model_, full));
  VisionOptions unweighted = defaults;
  unweighted.rfch.background_weight = 0.0;
  EXPECT_FALSE(trained_with(*model_, unweighted));
  VisionOptions framed = defaults;
  framed.rfch.frame_background_weight = 64.0;
  EXPECT_FALSE(trained_with(*model_, framed));
  VisionOptions two_scales = defaults;
  two_scales.rfch.training_scales = {1.0, 0.25};
  EXPECT_FALSE(trained_with(*model_, two_scales));
  VisionOptions stride = defaults;
  stride.rfch.label_stride_px = 1;
  EXPECT_FALSE(trained_with(*model_, stride));
  // A scale too small for the region is not learned, and not expected.
  VisionOptions tiny = defaults;
  tiny.rfch.training_scales.push_back(0.001);
  EXPECT_TRUE(trained_with(*model_, tiny));
  // An entry saved before the intensity weight votes at full intensity weight.
  rewrite_entry("intensity_weight:", "old_intensity_weight:");
  EXPECT_FALSE(trained_with(ObjectDatabase::load(dir_).get("box"), defaults));
}

TEST_F(Database, MissingKeyIsAClearError) {
  rewrite_entry("width_m:", "widht_m:");
  const std::string e = load_error();
  EXPECT_NE(e.find("box.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("'width_m' is missing"), std::string::npos) << e;
}

TEST_F(Database, OutOfRangeValueIsAClearError) {
  rewrite_entry("threshold: ", "threshold: 7.5 #");
  EXPECT_NE(load_error().find("'threshold'"), std::string::npos) << load_error();
}

TEST_F(Database, CentresNotMatchingTheReceptiveFieldsIsAClearError) {
  rewrite_entry("intensity: 1", "intensity: 0");  // 2 responses fewer than the centres have
  const std::string e = load_error();
  EXPECT_NE(e.find("'rfch.centres' has 10 columns, the receptive fields give 8"), std::string::npos)
      << e;
}

TEST_F(Database, GarbageMatrixIsAClearError) {
  rewrite_entry("histogram: !!opencv-matrix", "histogram: [1, 2, 3]\n   old: !!opencv-matrix");
  const std::string e = load_error();
  EXPECT_NE(e.find("rfch.histogram"), std::string::npos) << e;
}

TEST_F(Database, ScaleHistogramsOfTheWrongLengthAreAClearError) {
  rewrite_entry("scale_histograms: !!opencv-matrix\n      rows: 2\n      cols: ",
                "scale_histograms: !!opencv-matrix\n      rows: 2\n      cols: 1\n      old: ");
  const std::string e = load_error();
  EXPECT_NE(e.find("rfch.scale_histograms"), std::string::npos) << e;
}

TEST_F(Database, AnEntryWrittenBeforeTheScaleMassToleranceHasNone) {
  rewrite_entry("scale_mass_tolerance:", "old_scale_mass_tolerance:");
  EXPECT_EQ(ObjectDatabase::load(dir_).get("box").rfch.scale_mass_tolerance, 0.0);
  rewrite_entry("old_scale_mass_tolerance: ", "scale_mass_tolerance: -3 #");
  EXPECT_NE(load_error().find("'rfch.scale_mass_tolerance'"), std::string::npos) << load_error();
}

TEST_F(Database, FrameWeightsAreReadAndAbsentInOlderEntries) {
  rewrite_entry("frame_background_weight: 0.", "frame_background_weight: 64. #");
  const ObjectModel framed = ObjectDatabase::load(dir_).get("box");
  EXPECT_EQ(framed.rfch.frame_background_weight, 64.0);
  EXPECT_FALSE(trained_with(framed, VisionOptions{}));
  rewrite_entry("frame_background_weight:", "old_frame_background_weight:");
  EXPECT_EQ(ObjectDatabase::load(dir_).get("box").rfch.frame_background_weight, 0.0);
  rewrite_entry("old_frame_background_weight: ", "frame_background_weight: -2 #");
  EXPECT_NE(load_error().find("'rfch.frame_background_weight'"), std::string::npos) << load_error();
}

TEST_F(Database, AnEntryWrittenBeforeTheIntensityWeightHasFullIntensity) {
  rewrite_entry("intensity_weight:", "old_intensity_weight:");
  EXPECT_DOUBLE_EQ(ObjectDatabase::load(dir_).get("box").rfch.fields.intensity_weight, 1.0);
  rewrite_entry("old_intensity_weight: ", "intensity_weight: -1 #");
  EXPECT_NE(load_error().find("'rfch.intensity_weight'"), std::string::npos) << load_error();
}

TEST_F(Database, BinWeightsOutOfRangeOrOfTheWrongShapeAreAClearError) {
  rewrite_entry("bin_weights: !!opencv-matrix\n      rows: 3\n      cols: ",
                "bin_weights: !!opencv-matrix\n      rows: 3\n      cols: 1\n      old: ");
  EXPECT_NE(load_error().find("rfch.bin_weights"), std::string::npos) << load_error();
}

TEST_F(Database, ABinWeightAboveOneIsAClearError) {
  // The first weight, whatever it is, becomes 2.
  const fs::path p = dir_ / "box.yaml";
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const size_t data = text.find("data: [ ", text.find("bin_weights:"));
  ASSERT_NE(data, std::string::npos);
  const size_t first = data + 8;
  text.replace(first, text.find(',', first) - first, "2.");
  std::ofstream(p) << text;
  EXPECT_NE(load_error().find("rfch.bin_weights' holds a value outside [0, 1]"), std::string::npos)
      << load_error();
}

TEST_F(Database, AnEntryWithoutBinWeightsWeighsEveryBinOne) {
  rewrite_entry("bin_weights:", "old_bin_weights:");
  EXPECT_TRUE(ObjectDatabase::load(dir_).get("box").rfch.bin_weights.empty());
}

TEST_F(Database, TruncatedEntryIsAClearError) {
  const fs::path p = dir_ / "box.yaml";
  const auto size = fs::file_size(p);
  fs::resize_file(p, size / 2);
  const std::string e = load_error();
  EXPECT_NE(e.find("box.yaml"), std::string::npos) << e;
}

TEST_F(Database, MissingTrainingImageIsAClearError) {
  fs::remove(dir_ / "box.png");
  EXPECT_NE(load_error().find("training image"), std::string::npos) << load_error();
}

TEST_F(Database, IndexNamingAMissingEntryIsAClearError) {
  fs::remove(dir_ / "box.yaml");
  EXPECT_NE(load_error().find("box.yaml"), std::string::npos);
  EXPECT_THROW(ObjectDatabase::load(dir_ / "nowhere"), DatabaseError);
}

TEST(Training, RejectsBadInput) {
  const VisionOptions o;
  auto in = testing::box_training_input(false);
  auto bad = in;
  bad.name = "a/b";
  EXPECT_THROW(train_object(bad, o), std::invalid_argument);
  bad = in;
  bad.width_m = 0;
  EXPECT_THROW(train_object(bad, o), std::invalid_argument);
  bad = in;
  bad.roi = cv::Rect(300, 200, 100, 100);
  EXPECT_THROW(train_object(bad, o), std::invalid_argument);
  bad = in;
  bad.image = cv::Mat();
  EXPECT_THROW(train_object(bad, o), std::invalid_argument);
  bad = in;  // a plain card has no SIFT features
  bad.image = cv::Mat(200, 300, CV_8UC3, cv::Scalar(40, 120, 200));
  try {
    train_object(bad, o);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no SIFT features"), std::string::npos) << e.what();
  }
  bad = in;
  bad.manual_threshold = 1.5;
  EXPECT_THROW(train_object(bad, o), std::invalid_argument);
}

TEST(Training, ManualThresholdOverridesTheAutomaticOne) {
  auto in = testing::box_training_input(false);
  in.manual_threshold = 0.33;
  const ObjectModel m = train_object(in, {});
  EXPECT_DOUBLE_EQ(m.threshold, 0.33);
  EXPECT_EQ(m.threshold_method, "manual");
}

TEST(AutomaticThreshold, FollowsTheDocumentedFormula) {
  VisionOptions o;
  const auto in = testing::box_training_input();
  const ObjectModel m = train_object(in, o);
  const ThresholdEstimate t =
      automatic_threshold(m.rfch, m.training_image(m.roi), in.backgrounds, o);
  EXPECT_DOUBLE_EQ(m.threshold, t.threshold);
  EXPECT_GT(t.positive_cells, 100);
  EXPECT_EQ(t.negative_cells, 6 * 16 * 22);
  const double expected =
      t.positive_quantile > t.negative_quantile
          ? t.negative_quantile + o.threshold.blend * (t.positive_quantile - t.negative_quantile)
          : t.positive_quantile;
  EXPECT_DOUBLE_EQ(t.threshold, expected);
  // Without backgrounds: the positive quantile lowered by the blend.
  const ThresholdEstimate alone = automatic_threshold(m.rfch, m.training_image(m.roi), {}, o);
  EXPECT_DOUBLE_EQ(alone.threshold, (1 - o.threshold.blend) * alone.positive_quantile);
  EXPECT_GT(alone.threshold, 0.0);
}

}  // namespace
}  // namespace lookout::vision
