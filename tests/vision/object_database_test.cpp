#include "vision/object_database.hpp"

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "tests/vision/vision_test_support.hpp"
#include "vision/threshold.hpp"

namespace lookout::vision {
namespace {

namespace fs = std::filesystem;

::testing::AssertionResult Holds(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << text << "' does not hold '" << part << "'";
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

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
  fs::path entry() const { return dir_ / "box.yaml"; }
  void rewrite_entry(const std::string& from, const std::string& to) {
    std::string text = read_text(entry());
    const size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    std::ofstream(entry()) << text;
  }
  // The offset of the first line "KEY: VALUE" or "KEY:" of the entry, at any indentation.
  static size_t find_key(const std::string& text, const std::string& key) {
    for (size_t start = 0; start < text.size();) {
      start = text.find_first_not_of(' ', start);
      if (start == std::string::npos) break;
      if (text.compare(start, key.size() + 1, key + ":") == 0 &&
          (text[start + key.size() + 1] == ' ' || text[start + key.size() + 1] == '\n')) {
        return start;
      }
      const size_t nl = text.find('\n', start);
      if (nl == std::string::npos) break;
      start = nl + 1;
    }
    return std::string::npos;
  }
  // The value of KEY (a matrix's up to its closing brace) becomes `value`; the line (and its
  // newline) is removed when `value` is empty.
  void replace_value(const std::string& key, const std::string& value) {
    std::string text = read_text(entry());
    const size_t at = find_key(text, key);
    ASSERT_NE(at, std::string::npos) << key;
    const size_t begin = at + key.size() + 2;
    size_t end = text.find('\n', begin);
    if (text.compare(begin, 1, "{") == 0) end = text.find('}', begin) + 1;
    if (value.empty()) {
      text.erase(text.rfind('\n', at) + 1, end + 1 - (text.rfind('\n', at) + 1));
    } else {
      text.replace(begin, end - begin, value);
    }
    std::ofstream(entry()) << text;
  }
  // The 1-based line of KEY in the entry, as text.
  std::string line_of(const std::string& key) {
    const std::string text = read_text(entry());
    const size_t at = find_key(text, key);
    if (at == std::string::npos) {
      ADD_FAILURE() << "no key " << key;
      return "?";
    }
    return std::to_string(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n') + 1);
  }
  void drop_key(const std::string& key) { replace_value(key, ""); }
  std::string load_error() {
    try {
      ObjectDatabase::load(dir_);
    } catch (const DatabaseError& e) {
      return e.what();
    }
    return "";
  }
  // The error of loading with the entry's text replaced.
  std::string entry_error(const std::string& text) {
    std::ofstream(entry()) << text;
    return load_error();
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
  EXPECT_EQ(m.threshold, model_->threshold);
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
  EXPECT_EQ(m.rfch.rejection_distance, model_->rfch.rejection_distance);
  ASSERT_EQ(m.sift.size(), model_->sift.size());
  for (size_t i = 0; i < m.sift.size(); ++i) {
    const cv::KeyPoint &a = m.sift.keypoints[i], &b = model_->sift.keypoints[i];
    EXPECT_TRUE(a.pt == b.pt && a.size == b.size && a.angle == b.angle &&
                a.response == b.response && a.octave == b.octave && a.class_id == b.class_id)
        << "key point " << i;
  }
  EXPECT_EQ(cv::norm(m.sift.descriptors, model_->sift.descriptors, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(m.training_image, model_->training_image, cv::NORM_INF), 0.0);
  // The loaded model votes exactly as the trained one.
  const cv::Mat scene = testing::to_camera_size(testing::load_photo("box_in_scene.png"));
  EXPECT_EQ(cv::norm(compute_vote_matrix(scene, m.rfch, {}).votes,
                     compute_vote_matrix(scene, model_->rfch, {}).votes, cv::NORM_INF),
            0.0);
}

// Version 2: yaml-cpp's output, matrices as flow maps; saved again, a loaded database is the same
// bytes.
TEST_F(Database, TheFormatIsVersionTwoAndSavingALoadedDatabaseWritesTheSameFiles) {
  EXPECT_TRUE(Holds(read_text(dir_ / "objects.yaml"), "version: 2\n"));
  const std::string text = read_text(entry());
  EXPECT_TRUE(Holds(text, "\n  centres: {rows: 80, cols: 10, data: ["));
  EXPECT_TRUE(Holds(text, "\n  descriptors: {rows: " + std::to_string(model_->sift.size()) +
                              ", cols: 128, data: ["));
  EXPECT_TRUE(Holds(text, "\n  keypoints:\n    - ["));
  EXPECT_EQ(text.find("opencv"), std::string::npos);
  const fs::path again = dir_ / "again";
  ObjectDatabase::load(dir_).save(again);
  EXPECT_EQ(read_text(again / "box.yaml"), text);
  EXPECT_EQ(read_text(again / "objects.yaml"), read_text(dir_ / "objects.yaml"));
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
  // An entry without the intensity weight votes at full intensity weight.
  drop_key("intensity_weight");
  EXPECT_FALSE(trained_with(ObjectDatabase::load(dir_).get("box"), defaults));
}

TEST_F(Database, MissingOrUnknownKeyIsAClearError) {
  drop_key("width_m");
  std::string e = load_error();
  EXPECT_TRUE(Holds(e, entry().string() + ":1: width_m: is required")) << e;
  rewrite_entry("height_m:", "widht_m: 0.1\nheight_m:");
  e = load_error();
  EXPECT_TRUE(Holds(e, entry().string() + ":2: widht_m: unknown key (allowed: name, ")) << e;
}

TEST_F(Database, OutOfRangeValueIsAClearError) {
  rewrite_entry("threshold: ", "threshold: 7.5 #");
  EXPECT_TRUE(Holds(load_error(), "box.yaml:5: threshold: 7.5 is out of range [0, 1]"));
  replace_value("threshold", "0.5");
  EXPECT_EQ(load_error(), "");
  replace_value("radius_px", "1.5");
  EXPECT_TRUE(Holds(load_error(), "box.yaml:18: rfch.radius_px: must be an integer, got '1.5'"));
  replace_value("radius_px", "65");
  EXPECT_TRUE(Holds(load_error(), "box.yaml:18: rfch.radius_px: 65 is out of range [1, 64]"));
}

TEST_F(Database, CentresNotMatchingTheReceptiveFieldsIsAClearError) {
  rewrite_entry("intensity: 1", "intensity: 0");  // 2 responses fewer than the centres have
  const std::string e = load_error();
  EXPECT_TRUE(Holds(e, "box.yaml:21: rfch.centres: has 10 columns, the receptive fields give 8"));
}

TEST_F(Database, GarbageMatrixIsAClearError) {
  replace_value("histogram", "[1, 2, 3]");
  EXPECT_TRUE(Holds(load_error(), "box.yaml:101: rfch.histogram: must be a matrix {rows: R"));
  replace_value("histogram", "{rows: 1, cols: 3, data: [1, 2, 3], dt: d}");
  EXPECT_TRUE(Holds(load_error(), "box.yaml:101: rfch.histogram.dt: unknown key"));
  replace_value("histogram", "{rows: 1, cols: 3, data: [1, [2], 3]}");
  EXPECT_TRUE(Holds(load_error(), "rfch.histogram.data[1]: must be a number"));
  replace_value("histogram", "{rows: 1, cols: 3, data: [1, 2, 3]}");
  EXPECT_TRUE(Holds(load_error(), "box.yaml:101: rfch.histogram: has 3 bins, expected 3240"));
}

TEST_F(Database, MatrixDataDisagreeingWithItsShapeIsAClearError) {
  rewrite_entry("centres: {rows: 80,", "centres: {rows: 79,");
  EXPECT_TRUE(
      Holds(load_error(), "box.yaml:21: rfch.centres.data: holds 800 numbers, rows x cols is 790"));
  rewrite_entry("centres: {rows: 79,", "centres: {rows: 81,");
  EXPECT_TRUE(Holds(load_error(), "rfch.centres.data: holds 800 numbers, rows x cols is 810"));
}

// Refused from the shape alone: nothing is allocated for it.
TEST_F(Database, AHugeMatrixIsAClearError) {
  const std::string line = line_of("descriptors");
  replace_value("descriptors", "{rows: 16777216, cols: 16777216, data: [1]}");
  EXPECT_TRUE(Holds(load_error(),
                    "box.yaml:" + line +
                        ": sift.descriptors: 16777216 x 16777216 is more than 16777216 elements"));
  replace_value("descriptors", "{rows: 4096, cols: 4096, data: [1]}");
  EXPECT_TRUE(
      Holds(load_error(), "sift.descriptors.data: holds 1 numbers, rows x cols is 16777216"));
  replace_value("descriptors", "{rows: 99999999999, cols: 1, data: [1]}");
  EXPECT_TRUE(Holds(load_error(), "sift.descriptors.rows: must be an integer, got '99999999999'"));
  replace_value("descriptors", "{rows: -1, cols: 128, data: []}");
  EXPECT_TRUE(Holds(load_error(), "sift.descriptors.rows: -1 is out of range [1, 16777216]"));
}

TEST_F(Database, NotANumberInAHistogramIsAClearError) {
  rewrite_entry("histogram: {rows: 1, cols: 3240, data: [",
                "histogram: {rows: 1, cols: 3240, data: [.nan, ");
  rewrite_entry(", 0.0084090909090909095", "");  // still 3240 numbers
  EXPECT_TRUE(Holds(load_error(),
                    "box.yaml:101: rfch.histogram.data[0]: must be a finite number, got '.nan'"));
  rewrite_entry("[.nan, ", "[-1, ");
  EXPECT_TRUE(Holds(load_error(), "box.yaml:101: rfch.histogram: holds a negative value"));
  rewrite_entry("[-1, ", "[1e39, ");
  EXPECT_EQ(load_error(), "");  // a double: 1e39 is not out of range
}

TEST_F(Database, AFloatOutOfRangeIsAClearError) {
  rewrite_entry("centres: {rows: 80, cols: 10, data: [",
                "centres: {rows: 80, cols: 10, data: [1e39, ");
  rewrite_entry("[1e39, 0.333175689, ", "[1e39, ");
  EXPECT_TRUE(
      Holds(load_error(),
            "box.yaml:21: rfch.centres.data[0]: '1e39' is out of the range of a 32-bit float"));
}

TEST_F(Database, ScaleHistogramsOfTheWrongLengthAreAClearError) {
  replace_value("scale_histograms", "{rows: 2, cols: 1, data: [0, 0]}");
  EXPECT_TRUE(Holds(load_error(), "box.yaml:" + line_of("scale_histograms") +
                                      ": rfch.scale_histograms: needs 1 to 8 rows of 3240 bins"));
}

TEST_F(Database, AnEntryWithoutTheScaleMassToleranceHasNone) {
  replace_value("scale_mass_tolerance", "-3");
  EXPECT_TRUE(Holds(load_error(), "box.yaml:14: rfch.scale_mass_tolerance: -3 is out of range"));
  replace_value("scale_mass_tolerance", "0.5");
  EXPECT_TRUE(Holds(load_error(), "rfch.scale_mass_tolerance: must be 0 (none) or at least 1"));
  drop_key("scale_mass_tolerance");
  EXPECT_EQ(ObjectDatabase::load(dir_).get("box").rfch.scale_mass_tolerance, 0.0);
}

TEST_F(Database, FrameWeightsAreReadAndOptional) {
  replace_value("frame_background_weight", "64");
  const ObjectModel framed = ObjectDatabase::load(dir_).get("box");
  EXPECT_EQ(framed.rfch.frame_background_weight, 64.0);
  EXPECT_FALSE(trained_with(framed, VisionOptions{}));
  replace_value("frame_background_weight", "-2");
  EXPECT_TRUE(Holds(load_error(), "rfch.frame_background_weight: -2 is out of range [0, 1000]"));
  drop_key("frame_background_weight");
  EXPECT_EQ(ObjectDatabase::load(dir_).get("box").rfch.frame_background_weight, 0.0);
}

TEST_F(Database, AnEntryWithoutTheIntensityWeightHasFullIntensity) {
  replace_value("intensity_weight", "-1");
  EXPECT_TRUE(Holds(load_error(), "rfch.intensity_weight: -1 is out of range [0, 100]"));
  drop_key("intensity_weight");
  EXPECT_DOUBLE_EQ(ObjectDatabase::load(dir_).get("box").rfch.fields.intensity_weight, 1.0);
}

TEST_F(Database, BinWeightsOutOfRangeOrOfTheWrongShapeAreAClearError) {
  replace_value("bin_weights", "{rows: 3, cols: 1, data: [0, 0, 0]}");
  EXPECT_TRUE(Holds(load_error(), "box.yaml:" + line_of("bin_weights") +
                                      ": rfch.bin_weights: needs 3 rows of 3240 bins"));
}

TEST_F(Database, ABinWeightAboveOneIsAClearError) {
  // The first weight, whatever it is, becomes 2.
  std::string text = read_text(entry());
  const size_t data = text.find("data: [", text.find("bin_weights:"));
  ASSERT_NE(data, std::string::npos);
  const size_t first = data + 7;
  text.replace(first, text.find(',', first) - first, "2.");
  std::ofstream(entry()) << text;
  EXPECT_TRUE(Holds(load_error(), "box.yaml:" + line_of("bin_weights") +
                                      ": rfch.bin_weights: holds a value outside [0, 1]"));
}

TEST_F(Database, AnEntryWithoutBinWeightsWeighsEveryBinOne) {
  drop_key("bin_weights");
  EXPECT_TRUE(ObjectDatabase::load(dir_).get("box").rfch.bin_weights.empty());
}

TEST_F(Database, KeyPointsNotMatchingTheDescriptorsAreAClearError) {
  const std::string first =
      "\n    - [3.60748601, 213.300705, 2.98627019, 281.020111, 0.0568323024, "
      "3343359, -1]";
  std::string text = read_text(entry());
  ASSERT_TRUE(Holds(text, first)) << "the first key point of box.png changed";
  rewrite_entry(first, "");
  EXPECT_TRUE(Holds(load_error(), "sift.descriptors: must have one 128-wide row per key point"));
  rewrite_entry("\n  keypoints:", "\n  keypoints:\n    - [1, 2, 3]");
  EXPECT_TRUE(
      Holds(load_error(),
            "box.yaml:" + std::to_string(std::stoi(line_of("keypoints")) + 1) +
                ": sift.keypoints[0]: must be [x, y, size, angle, response, octave, class_id]"));
  rewrite_entry("[1, 2, 3]", "[1, 2, 3, 4, 5, 6.5, -1]");
  EXPECT_TRUE(Holds(load_error(), "sift.keypoints[0].octave: must be an integer, got '6.5'"));
}

TEST_F(Database, ARegionOutsideTheTrainingImageIsAClearError) {
  replace_value("roi", "[0, 0, 321, 220]");
  EXPECT_TRUE(Holds(load_error(), "box.yaml:4: roi: is not inside the 320x220 training image"));
}

TEST_F(Database, TruncatedEntryIsAClearError) {
  fs::resize_file(entry(), fs::file_size(entry()) / 2);
  const std::string e = load_error();
  EXPECT_TRUE(Holds(e, entry().string() + ":")) << e;
  EXPECT_TRUE(Holds(e, ": (syntax): ")) << e;
}

// Regressions of OpenCV's FileStorage reader, which crashed on the first (SIGSEGV) and let
// exceptions without the file's name escape.
TEST_F(Database, AnXmlLookingEntryIsAClearError) {
  const std::string xml = "<?xml ver=\"1";
  ASSERT_EQ(xml.size() + 1, 13u);
  const std::string e = entry_error(xml + "\n");
  EXPECT_TRUE(Holds(e, entry().string() + ":1: (root): must be a mapping")) << e;
}

TEST_F(Database, ANonMappingRootIsAClearError) {
  EXPECT_TRUE(Holds(entry_error("- name\n- box\n"), "box.yaml:1: (root): must be a mapping"));
  EXPECT_TRUE(Holds(entry_error(""), "box.yaml:0: (root): must be a mapping"));
  std::ofstream(dir_ / "objects.yaml") << "[lookout-object-database, 2]\n";
  EXPECT_TRUE(Holds(load_error(), "objects.yaml:1: (root): must be a mapping"));
}

TEST_F(Database, AYamlAliasIsAClearError) {
  replace_value("width_m", "&w 0.2");
  replace_value("height_m", "*w");
  EXPECT_TRUE(Holds(load_error(),
                    "box.yaml:2: (yaml): anchors and aliases (&name, *name) are not supported"));
}

TEST_F(Database, AFileTooLargeIsRefusedUnread) {
  fs::resize_file(entry(), std::uintmax_t{33} << 20);
  EXPECT_TRUE(Holds(load_error(),
                    "box.yaml:0: (file): 34603008 bytes is more than a database "
                    "file may hold (33554432)"));
}

// The format cv::FileStorage wrote: refused, asking to retrain.
TEST_F(Database, AVersionOneDatabaseIsRefusedAskingToRetrain) {
  const fs::path index = dir_ / "objects.yaml";
  std::ofstream(index) << "%YAML:1.0\n---\nformat: lookout-object-database\nversion: 1\n"
                          "objects:\n   - box\n";
  std::string e = load_error();
  EXPECT_TRUE(Holds(e, index.string() +
                           ":1: version: version 1 of the object database format (OpenCV "
                           "FileStorage) is no longer read: retrain the database"))
      << e;
  std::ofstream(index) << "format: lookout-object-database\nversion: 1\nobjects: [box]\n";
  e = load_error();
  EXPECT_TRUE(Holds(e, index.string() + ":2: version: version 1 of the object database")) << e;
  std::ofstream(index) << "format: lookout-object-database\nversion: 3\nobjects: [box]\n";
  EXPECT_TRUE(Holds(load_error(), "objects.yaml:2: version: 3 is not a version this build reads"));
  // A version 1 entry under a version 2 index.
  std::ofstream(index) << "format: lookout-object-database\nversion: 2\nobjects: [box]\n";
  e = entry_error(
      "%YAML:1.0\n---\nname: box\nwidth_m: 2.0000000000000001e-01\nrfch:\n"
      "   centres: !!opencv-matrix\n      rows: 2\n      cols: 1\n      dt: f\n"
      "      data: [ 1., 2. ]\n");
  EXPECT_TRUE(Holds(e, entry().string() + ":1: (format): version 1 of the object database")) << e;
}

TEST_F(Database, TheIndexIsChecked) {
  const fs::path index = dir_ / "objects.yaml";
  std::ofstream(index) << "format: lookout-object-database\nversion: 2\nobjects: [box, a/b]\n";
  EXPECT_TRUE(Holds(load_error(), "objects.yaml:3: objects[1]: 'a/b' is not a valid object name"));
  std::ofstream(index) << "format: lookout-object-database\nversion: 2\nobjects: [box, box]\n";
  EXPECT_TRUE(Holds(load_error(), "objects.yaml:3: objects[1]: 'box' is named twice"));
  std::ofstream(index) << "format: lookout-object-database\nversion: 2\nobjects: [box]\nextra: 1\n";
  EXPECT_TRUE(Holds(load_error(), "objects.yaml:4: extra: unknown key"));
  std::ofstream(index) << "format: lookout-database\nversion: 2\nobjects: [box]\n";
  EXPECT_TRUE(Holds(load_error(), "objects.yaml:1: format: must be \"lookout-object-database\""));
  fs::copy_file(entry(), dir_ / "other.yaml");
  fs::copy_file(dir_ / "box.png", dir_ / "other.png");
  std::ofstream(index) << "format: lookout-object-database\nversion: 2\nobjects: [other]\n";
  EXPECT_TRUE(Holds(load_error(), "objects.yaml:3: objects[0]: names 'other', whose entry "));
}

TEST_F(Database, MissingTrainingImageIsAClearError) {
  fs::remove(dir_ / "box.png");
  EXPECT_TRUE(Holds(load_error(), "box.yaml:1: name: training image "));
}

TEST_F(Database, IndexNamingAMissingEntryIsAClearError) {
  fs::remove(entry());
  EXPECT_TRUE(Holds(load_error(), entry().string() + ":0: (file): cannot open the file"));
  try {
    ObjectDatabase::load(dir_ / "nowhere");
    FAIL() << "expected an error";
  } catch (const DatabaseError& e) {
    EXPECT_TRUE(Holds(e.what(), "nowhere/objects.yaml:0: (file): cannot open the file"));
  }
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
