#include "vision/object_database.hpp"

#include <yaml-cpp/yaml.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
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

// Values as little-endian bytes in base64, and a matrix of them as the database writes it:
// {rows: R, cols: C, type: f32 | f64 | u8, data: !!binary "BASE64"}.
template <typename T>
std::string base64_of(const std::vector<T>& values) {
  static_assert(std::endian::native == std::endian::little);
  return YAML::EncodeBase64(reinterpret_cast<const unsigned char*>(values.data()),
                            values.size() * sizeof(T));
}
template <typename T>
std::string binary_matrix(int rows, int cols, const std::vector<T>& values) {
  const char* type = sizeof(T) == 1 ? "u8" : sizeof(T) == 4 ? "f32" : "f64";
  return "{rows: " + std::to_string(rows) + ", cols: " + std::to_string(cols) + ", type: " + type +
         ", data: !!binary \"" + base64_of(values) + "\"}";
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
    fill(db);
    db.save(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  // The database each test starts from, and the entry its tests rewrite.
  virtual void fill(ObjectDatabase& db) const { db.add(*model_); }
  virtual fs::path entry() const { return dir_ / "box.yaml"; }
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
  // The base64 text of matrix KEY's data.
  std::string data_of(const std::string& key) {
    const std::string text = read_text(entry());
    const size_t at = find_key(text, key);
    if (at == std::string::npos) {
      ADD_FAILURE() << "no key " << key;
      return "";
    }
    const std::string mark = "data: !!binary \"";
    const size_t begin = text.find(mark, at) + mark.size();
    return text.substr(begin, text.find('"', begin) - begin);
  }
  // Matrix KEY's data becomes `base64`.
  void replace_data(const std::string& key, const std::string& base64) {
    rewrite_entry("\"" + data_of(key) + "\"", "\"" + base64 + "\"");
  }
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

// Version 3: yaml-cpp's output, matrices as flow maps of base64 data (the descriptors, whole
// numbers 0 to 255, a byte a value); saved again, a loaded database is the same bytes.
TEST_F(Database, TheFormatIsVersionThreeAndSavingALoadedDatabaseWritesTheSameFiles) {
  EXPECT_TRUE(Holds(read_text(dir_ / "objects.yaml"), "version: 3\n"));
  const std::string text = read_text(entry());
  const std::string n = std::to_string(model_->sift.size());
  EXPECT_TRUE(Holds(text, "\n  centres: {rows: 80, cols: 10, type: f32, data: !!binary \""));
  EXPECT_TRUE(Holds(text, "\n  histogram: {rows: 1, cols: 3240, type: f64, data: !!binary \""));
  EXPECT_TRUE(Holds(text, "\n  bin_weights: {rows: 3, cols: 3240, type: f64, data: !!binary \""));
  EXPECT_TRUE(
      Holds(text, "\n  keypoints: {rows: " + n + ", cols: 7, type: f64, data: !!binary \""));
  EXPECT_TRUE(
      Holds(text, "\n  descriptors: {rows: " + n + ", cols: 128, type: u8, data: !!binary \""));
  EXPECT_EQ(text.find("data: ["), std::string::npos);
  EXPECT_EQ(text.find("opencv"), std::string::npos);
  // Little-endian IEEE 754: the first centre value's bytes.
  const std::vector<unsigned char> centres = YAML::DecodeBase64(data_of("centres"));
  ASSERT_EQ(centres.size(), 80u * 10u * 4u);
  const float first = model_->rfch.centres.at<float>(0, 0);
  std::uint32_t bits = 0;
  std::memcpy(&bits, &first, 4);
  EXPECT_EQ(centres[0] | centres[1] << 8 | centres[2] << 16 | std::uint32_t{centres[3]} << 24,
            bits);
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
  const std::string at = "box.yaml:" + line_of("histogram") + ": rfch.histogram";
  ASSERT_EQ(at, "box.yaml:22: rfch.histogram");
  replace_value("histogram", "[1, 2, 3]");
  EXPECT_TRUE(Holds(load_error(), at + ": must be a matrix {rows: R"));
  replace_value("histogram", "{rows: 1, cols: 3, type: f64, data: !!binary \"\", dt: d}");
  EXPECT_TRUE(Holds(load_error(), at + ".dt: unknown key"));
  replace_value("histogram", "{rows: 1, cols: 3, data: !!binary \"\"}");
  EXPECT_TRUE(Holds(load_error(), at + ".type: is required"));
  replace_value("histogram", binary_matrix<float>(1, 3, {1, 2, 3}));
  EXPECT_TRUE(Holds(load_error(), at + ".type: must be f64, got 'f32'"));
  replace_value("histogram", binary_matrix<unsigned char>(1, 3, {1, 2, 3}));
  EXPECT_TRUE(Holds(load_error(), at + ".type: must be f64, got 'u8'"));  // descriptors only
  replace_value("histogram", "{rows: 1, cols: 3, type: f64, data: [1, 2, 3]}");
  EXPECT_TRUE(Holds(load_error(), at + ".data: is a list of numbers, the layout of version 2 of "
                                       "the format: retrain the database"));
  replace_value("histogram", "{rows: 1, cols: 3, type: f64, data: \"AAAA\"}");
  EXPECT_TRUE(Holds(load_error(), at + ".data: must be !!binary base64 data"));
  replace_value("histogram", binary_matrix<double>(1, 3, {1, 2, 3}));
  EXPECT_TRUE(Holds(load_error(), at + ": has 3 bins, expected 3240"));
  replace_value("histogram", "{rows: 1, cols: 3, type: f64, data: !!binary {a: 1}}");
  EXPECT_TRUE(Holds(load_error(), at + ".data: must be !!binary base64 data"));
}

// The decoded byte count is checked against rows x cols x the value's size before the matrix is
// allocated.
TEST_F(Database, MatrixDataDisagreeingWithItsShapeIsAClearError) {
  rewrite_entry("centres: {rows: 80,", "centres: {rows: 79,");
  EXPECT_TRUE(Holds(load_error(),
                    "box.yaml:21: rfch.centres.data: holds 3200 bytes, rows x cols f32 values "
                    "are 3160"));
  rewrite_entry("centres: {rows: 79,", "centres: {rows: 81,");
  EXPECT_TRUE(Holds(load_error(),
                    "rfch.centres.data: holds 3200 bytes, rows x cols f32 values "
                    "are 3240"));
  rewrite_entry("centres: {rows: 81,", "centres: {rows: 80,");
  EXPECT_EQ(load_error(), "");
  // One value short: 3239 doubles for 1 x 3240.
  std::vector<double> short_of_one = model_->rfch.histogram;
  short_of_one.pop_back();
  replace_data("histogram", base64_of(short_of_one));
  EXPECT_TRUE(Holds(load_error(),
                    "box.yaml:22: rfch.histogram.data: holds 25912 bytes, rows x "
                    "cols f64 values are 25920"));
  replace_data("histogram", base64_of(model_->rfch.histogram));
  EXPECT_EQ(load_error(), "");
  // The descriptors' bytes read as floats.
  rewrite_entry("cols: 128, type: u8,", "cols: 128, type: f32,");
  EXPECT_TRUE(Holds(load_error(), "sift.descriptors.data: holds " +
                                      std::to_string(model_->sift.size() * 128) +
                                      " bytes, rows x cols f32 values are " +
                                      std::to_string(model_->sift.size() * 512)));
}

TEST_F(Database, DataThatIsNotBase64IsAClearError) {
  const std::string at = "box.yaml:21: rfch.centres.data: is not base64: ";
  const std::string data = data_of("centres");
  ASSERT_EQ(data.size(), 4268u);  // 3200 bytes: 1066 groups of 4 and "xxx="
  replace_data("centres", "%" + data.substr(1));
  EXPECT_TRUE(Holds(load_error(), at + "character 1 is '%'"));
  replace_data("centres", data.substr(0, 10) + "-" + data.substr(11));  // base64url's 62
  EXPECT_TRUE(Holds(load_error(), at + "character 11 is '-'"));
  replace_data("centres", data.substr(0, 10) + "\\x01" + data.substr(11));
  EXPECT_TRUE(Holds(load_error(), at + "character 11 is byte 1"));
  replace_data("centres", data.substr(0, 8) + "====" + data.substr(12));
  EXPECT_TRUE(Holds(load_error(),
                    at + "character 13 is '" + data.substr(12, 1) + "', after the '=' padding"));
  replace_data("centres", data.substr(1));
  EXPECT_TRUE(Holds(load_error(), at + "4266 characters and 1 '=' are not whole groups of 4"));
  replace_data("centres", data.substr(0, data.size() - 1));  // the padding dropped
  EXPECT_TRUE(Holds(load_error(), at + "4267 characters and 0 '=' are not whole groups of 4"));
  replace_data("centres", data + "AAAA");
  EXPECT_TRUE(Holds(load_error(), at + "character 4269 is 'A', after the '=' padding"));
  // White space is not data: the base64 as a literal block of 76-character lines reads the same.
  std::string lines;
  for (size_t i = 0; i < data.size(); i += 76) lines += "\n      " + data.substr(i, 76);
  replace_value("centres", "");
  rewrite_entry("  histogram:",
                "  centres:\n    rows: 80\n    cols: 10\n    type: f32\n"
                "    data: !!binary |" +
                    lines + "\n  histogram:");
  EXPECT_EQ(load_error(), "");
  EXPECT_EQ(cv::norm(ObjectDatabase::load(dir_).get("box").rfch.centres, model_->rfch.centres,
                     cv::NORM_INF),
            0.0);
}

// Refused from the shape alone: nothing is allocated for it.
TEST_F(Database, AHugeMatrixIsAClearError) {
  const std::string line = line_of("descriptors");
  replace_value("descriptors", "{rows: 16777216, cols: 16777216, data: [1]}");
  EXPECT_TRUE(Holds(load_error(),
                    "box.yaml:" + line +
                        ": sift.descriptors: 16777216 x 16777216 is more than 16777216 elements"));
  replace_value("descriptors", "{rows: 4096, cols: 4096, type: f32, data: !!binary \"AAAAAA==\"}");
  EXPECT_TRUE(Holds(load_error(),
                    "sift.descriptors.data: holds 4 bytes, rows x cols f32 values are 67108864"));
  replace_value("descriptors", "{rows: 99999999999, cols: 1, data: [1]}");
  EXPECT_TRUE(Holds(load_error(), "sift.descriptors.rows: must be an integer, got '99999999999'"));
  replace_value("descriptors", "{rows: -1, cols: 128, data: []}");
  EXPECT_TRUE(Holds(load_error(), "sift.descriptors.rows: -1 is out of range [1, 16777216]"));
}

TEST_F(Database, NotANumberInAHistogramIsAClearError) {
  std::vector<double> values = model_->rfch.histogram;
  values[7] = std::numeric_limits<double>::quiet_NaN();
  replace_value("histogram", binary_matrix(1, 3240, values));
  EXPECT_TRUE(
      Holds(load_error(), "box.yaml:22: rfch.histogram.data[7]: must be a finite number, got nan"));
  values[7] = -std::numeric_limits<double>::infinity();
  replace_value("histogram", binary_matrix(1, 3240, values));
  EXPECT_TRUE(Holds(load_error(), "rfch.histogram.data[7]: must be a finite number, got -inf"));
  values[7] = -1;
  replace_value("histogram", binary_matrix(1, 3240, values));
  EXPECT_TRUE(Holds(load_error(), "box.yaml:22: rfch.histogram: holds a negative value"));
  values[7] = 1e300;
  replace_value("histogram", binary_matrix(1, 3240, values));
  EXPECT_EQ(load_error(), "");  // a double: 1e300 is not out of range
}

TEST_F(Database, NotANumberInAFloatMatrixIsAClearError) {
  std::vector<float> centres(model_->rfch.centres.begin<float>(),
                             model_->rfch.centres.end<float>());
  centres[12] = std::numeric_limits<float>::quiet_NaN();
  replace_value("centres", binary_matrix(80, 10, centres));
  EXPECT_TRUE(
      Holds(load_error(), "box.yaml:21: rfch.centres.data[12]: must be a finite number, got nan"));
  replace_value("centres", binary_matrix(80, 10,
                                         std::vector<float>(model_->rfch.centres.begin<float>(),
                                                            model_->rfch.centres.end<float>())));
  EXPECT_EQ(load_error(), "");
  // Descriptors as floats (they are written as bytes when they can be): one infinite.
  const cv::Mat& d = model_->sift.descriptors;
  std::vector<float> descriptors(d.begin<float>(), d.end<float>());
  descriptors[130] = std::numeric_limits<float>::infinity();
  replace_value("descriptors", binary_matrix(d.rows, 128, descriptors));
  EXPECT_TRUE(Holds(load_error(), "box.yaml:" + line_of("descriptors") +
                                      ": sift.descriptors.data[130]: must be a finite number, "
                                      "got inf"));
  // As floats, finite, they read back as written.
  descriptors[130] = 0.5f;
  replace_value("descriptors", binary_matrix(d.rows, 128, descriptors));
  EXPECT_EQ(ObjectDatabase::load(dir_).get("box").sift.descriptors.at<float>(1, 2), 0.5f);
}

// A key point's x, y, size, angle and response are floats, its octave and class id ints.
TEST_F(Database, AKeyPointOutOfRangeIsAClearError) {
  const int n = static_cast<int>(model_->sift.size());
  std::vector<double> keypoints;
  for (const cv::KeyPoint& k : model_->sift.keypoints) {
    keypoints.insert(keypoints.end(),
                     {k.pt.x, k.pt.y, k.size, k.angle, k.response, static_cast<double>(k.octave),
                      static_cast<double>(k.class_id)});
  }
  const std::string at = "box.yaml:" + line_of("keypoints") + ": sift.keypoints";
  auto bad = keypoints;
  bad[7 * 2 + 1] = 1e39;
  replace_value("keypoints", binary_matrix(n, 7, bad));
  EXPECT_TRUE(Holds(load_error(), at + "[2].y: 1e+39 is out of the range of a 32-bit float"));
  bad = keypoints;
  bad[4] = std::numeric_limits<double>::quiet_NaN();
  replace_value("keypoints", binary_matrix(n, 7, bad));
  EXPECT_TRUE(Holds(load_error(), at + ".data[4]: must be a finite number, got nan"));
  bad = keypoints;
  bad[7 + 6] = 3e9;
  replace_value("keypoints", binary_matrix(n, 7, bad));
  EXPECT_TRUE(Holds(load_error(), at + "[1].class_id: must be an integer, got 3e+09"));
}

TEST_F(Database, ScaleHistogramsOfTheWrongLengthAreAClearError) {
  replace_value("scale_histograms", binary_matrix<double>(2, 1, {0, 0}));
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
  replace_value("bin_weights", binary_matrix<double>(3, 1, {0, 0, 0}));
  EXPECT_TRUE(Holds(load_error(), "box.yaml:" + line_of("bin_weights") +
                                      ": rfch.bin_weights: needs 3 rows of 3240 bins"));
}

TEST_F(Database, ABinWeightAboveOneIsAClearError) {
  // The first weight, whatever it is, becomes 2.
  std::vector<double> weights;
  for (const auto& w : model_->rfch.bin_weights) weights.insert(weights.end(), w.begin(), w.end());
  weights[0] = 2.0;
  replace_value("bin_weights", binary_matrix(3, 3240, weights));
  EXPECT_TRUE(Holds(load_error(), "box.yaml:" + line_of("bin_weights") +
                                      ": rfch.bin_weights: holds a value outside [0, 1]"));
}

TEST_F(Database, AnEntryWithoutBinWeightsWeighsEveryBinOne) {
  drop_key("bin_weights");
  EXPECT_TRUE(ObjectDatabase::load(dir_).get("box").rfch.bin_weights.empty());
}

TEST_F(Database, KeyPointsNotMatchingTheDescriptorsAreAClearError) {
  const int n = static_cast<int>(model_->sift.size());
  std::vector<double> keypoints;
  for (const cv::KeyPoint& k : model_->sift.keypoints) {
    keypoints.insert(keypoints.end(),
                     {k.pt.x, k.pt.y, k.size, k.angle, k.response, static_cast<double>(k.octave),
                      static_cast<double>(k.class_id)});
  }
  const std::string line = line_of("keypoints");
  replace_value(
      "keypoints",
      binary_matrix(n - 1, 7, std::vector<double>(keypoints.begin() + 7, keypoints.end())));
  EXPECT_TRUE(Holds(load_error(), "sift.descriptors: must have one 128-wide row per key point (" +
                                      std::to_string(n - 1) + " key points, " + std::to_string(n) +
                                      " x 128)"));
  replace_value("keypoints", binary_matrix<double>(1, 3, {1, 2, 3}));
  EXPECT_TRUE(
      Holds(load_error(), "box.yaml:" + line +
                              ": sift.keypoints: has 3 columns, must be 7: [x, y, size, angle, "
                              "response, octave, class_id]"));
  keypoints[5] = 6.5;
  replace_value("keypoints", binary_matrix(n, 7, keypoints));
  EXPECT_TRUE(Holds(load_error(), "sift.keypoints[0].octave: must be an integer, got 6.5"));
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
  std::ofstream(index) << "format: lookout-object-database\nversion: 4\nobjects: [box]\n";
  EXPECT_TRUE(
      Holds(load_error(), "objects.yaml:2: version: 4 is not a version this build reads (3)"));
  // A version 1 entry under a version 3 index.
  std::ofstream(index) << "format: lookout-object-database\nversion: 3\nobjects: [box]\n";
  e = entry_error(
      "%YAML:1.0\n---\nname: box\nwidth_m: 2.0000000000000001e-01\nrfch:\n"
      "   centres: !!opencv-matrix\n      rows: 2\n      cols: 1\n      dt: f\n"
      "      data: [ 1., 2. ]\n");
  EXPECT_TRUE(Holds(e, entry().string() + ":1: (format): version 1 of the object database")) << e;
}

// Version 2 (matrices as lists of numbers, key points as lists): refused, asking to retrain.
TEST_F(Database, AVersionTwoDatabaseIsRefusedAskingToRetrain) {
  const fs::path index = dir_ / "objects.yaml";
  std::ofstream(index) << "format: lookout-object-database\nversion: 2\nobjects: [box]\n";
  const std::string e = load_error();
  EXPECT_TRUE(Holds(e, index.string() +
                           ":2: version: version 2 of the object database format (matrices as "
                           "lists of numbers) is no longer read: retrain the database"))
      << e;
}

TEST_F(Database, TheIndexIsChecked) {
  const fs::path index = dir_ / "objects.yaml";
  std::ofstream(index) << "format: lookout-object-database\nversion: 3\nobjects: [box, a/b]\n";
  EXPECT_TRUE(Holds(load_error(), "objects.yaml:3: objects[1]: 'a/b' is not a valid object name"));
  std::ofstream(index) << "format: lookout-object-database\nversion: 3\nobjects: [box, box]\n";
  EXPECT_TRUE(Holds(load_error(), "objects.yaml:3: objects[1]: 'box' is named twice"));
  std::ofstream(index) << "format: lookout-object-database\nversion: 3\nobjects: [box]\nextra: 1\n";
  EXPECT_TRUE(Holds(load_error(), "objects.yaml:4: extra: unknown key"));
  std::ofstream(index) << "format: lookout-database\nversion: 3\nobjects: [box]\n";
  EXPECT_TRUE(Holds(load_error(), "objects.yaml:1: format: must be \"lookout-object-database\""));
  fs::copy_file(entry(), dir_ / "other.yaml");
  fs::copy_file(dir_ / "box.png", dir_ / "other.png");
  std::ofstream(index) << "format: lookout-object-database\nversion: 3\nobjects: [other]\n";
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

// Every field of one training photo, as saved and loaded.
void expect_same_photo(const PhotoModel& a, const PhotoModel& b, const std::string& which) {
  SCOPED_TRACE(which);
  EXPECT_EQ(a.roi, b.roi);
  EXPECT_EQ(a.threshold, b.threshold);
  EXPECT_EQ(a.threshold_method, b.threshold_method);
  EXPECT_EQ(a.rfch.fields, b.rfch.fields);
  EXPECT_EQ(a.rfch.radius_px, b.rfch.radius_px);
  EXPECT_EQ(a.rfch.label_stride, b.rfch.label_stride);
  EXPECT_EQ(cv::norm(a.rfch.centres, b.rfch.centres, cv::NORM_INF), 0.0);
  EXPECT_EQ(a.rfch.rejection_distance, b.rfch.rejection_distance);
  EXPECT_EQ(a.rfch.histogram, b.rfch.histogram);
  EXPECT_EQ(a.rfch.scale_histograms, b.rfch.scale_histograms);
  EXPECT_EQ(a.rfch.bin_weights, b.rfch.bin_weights);
  EXPECT_EQ(a.rfch.scale_mass_tolerance, b.rfch.scale_mass_tolerance);
  EXPECT_EQ(a.rfch.frame_background_weight, b.rfch.frame_background_weight);
  EXPECT_EQ(a.rfch.normalize_by_smaller_mass, b.rfch.normalize_by_smaller_mass);
  ASSERT_EQ(a.sift.size(), b.sift.size());
  for (size_t i = 0; i < a.sift.size(); ++i) {
    const cv::KeyPoint &p = a.sift.keypoints[i], &q = b.sift.keypoints[i];
    EXPECT_TRUE(p.pt == q.pt && p.size == q.size && p.angle == q.angle &&
                p.response == q.response && p.octave == q.octave && p.class_id == q.class_id)
        << "key point " << i;
  }
  EXPECT_EQ(cv::norm(a.sift.descriptors, b.sift.descriptors, cv::NORM_INF), 0.0);
  ASSERT_EQ(a.training_image.size(), b.training_image.size());
  EXPECT_EQ(cv::norm(a.training_image, b.training_image, cv::NORM_INF), 0.0);
}

// An object trained on two photos: each photo its own model, and the database keeps them all.
// The database holds it and the carton trained on one photo.
class TwoPhotoDatabase : public Database {
 protected:
  static void SetUpTestSuite() {
    two_ = new ObjectModel(train_object(testing::two_photo_training_input(), VisionOptions{}));
    one_ = new ObjectModel(train_object(testing::box_training_input(false), VisionOptions{}));
  }
  static void TearDownTestSuite() {
    delete two_;
    delete one_;
  }
  void fill(ObjectDatabase& db) const override {
    db.add(*two_);
    db.add(*one_);
  }
  fs::path entry() const override { return dir_ / "twofaced.yaml"; }
  static ObjectModel* two_;
  static ObjectModel* one_;
};
ObjectModel* TwoPhotoDatabase::two_ = nullptr;
ObjectModel* TwoPhotoDatabase::one_ = nullptr;

TEST_F(TwoPhotoDatabase, TrainingLearnsEveryPhotoOnItsOwn) {
  const ObjectModel& m = *two_;
  ASSERT_EQ(m.photo_count(), 2u);
  EXPECT_EQ(&m.photo(0), static_cast<const PhotoModel*>(&m));
  EXPECT_EQ(m.photo(0).roi, cv::Rect(0, 0, 320, 220));  // box.png fitted to the camera image
  EXPECT_EQ(m.photo(1).roi, cv::Rect(0, 0, 240, 165));  // the butterfly, already small enough
  EXPECT_EQ(m.photo(1).training_image.size(), cv::Size(240, 165));
  EXPECT_GT(m.photo(1).sift.size(), 20u);
  EXPECT_EQ(m.photo(1).rfch.bin_weights.size(), m.photo(1).rfch.densities());
  EXPECT_GT(m.photo(1).threshold, 0.0);
  EXPECT_NE(m.photo(1).threshold, m.photo(0).threshold);
  EXPECT_TRUE(trained_with(m, VisionOptions{}));
  // Every photo is compared to the options, not only the first.
  ObjectModel stale = m;
  stale.more_photos[0].rfch.label_stride = 3;
  EXPECT_FALSE(trained_with(stale, VisionOptions{}));
  EXPECT_THROW(m.photo(2), std::out_of_range);
}

TEST_F(TwoPhotoDatabase, SavesAndLoadsEveryPhoto) {
  EXPECT_TRUE(fs::exists(dir_ / "twofaced.png"));
  EXPECT_TRUE(fs::exists(dir_ / "twofaced.1.png"));
  EXPECT_FALSE(fs::exists(dir_ / "box.1.png"));
  const ObjectDatabase db = ObjectDatabase::load(dir_);
  ASSERT_EQ(db.names(), (std::vector<std::string>{"twofaced", "box"}));
  const ObjectModel& m = db.get("twofaced");
  EXPECT_EQ(m.width_m, two_->width_m);
  EXPECT_EQ(m.height_m, two_->height_m);
  ASSERT_EQ(m.photo_count(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    expect_same_photo(m.photo(i), two_->photo(i), "photo " + std::to_string(i));
  }
  EXPECT_EQ(db.get("box").photo_count(), 1u);
  // The loaded second photo votes exactly as the trained one.
  const cv::Mat scene = testing::to_camera_size(testing::load_photo("butterfly.jpg"));
  EXPECT_EQ(cv::norm(compute_vote_matrix(scene, m.photo(1).rfch, {}).votes,
                     compute_vote_matrix(scene, two_->photo(1).rfch, {}).votes, cv::NORM_INF),
            0.0);
  // Saved again: the same bytes. A one-photo entry has no more_photos (as every entry written
  // before several photos were trained, which therefore still loads).
  const fs::path again = dir_ / "again";
  db.save(again);
  const std::string text = read_text(entry());
  EXPECT_EQ(read_text(again / "twofaced.yaml"), text);
  EXPECT_EQ(read_text(again / "box.yaml"), read_text(dir_ / "box.yaml"));
  EXPECT_TRUE(Holds(text, "\nmore_photos:\n  - roi: [0, 0, 240, 165]\n"));
  EXPECT_EQ(read_text(dir_ / "box.yaml").find("more_photos"), std::string::npos);
  EXPECT_TRUE(Holds(read_text(dir_ / "objects.yaml"), "version: 3\n"));
}

TEST_F(TwoPhotoDatabase, ErrorsNameTheKeyOfTheirPhoto) {
  // The second photo's centres (the second "centres:" of the entry) of the wrong width.
  const std::string text = read_text(entry());
  const size_t second = text.find("centres: {rows: 80, cols: 10", text.find("more_photos:"));
  ASSERT_NE(second, std::string::npos);
  std::ofstream(entry()) << std::string(text).replace(second, 28, "centres: {rows: 80, cols: 11");
  EXPECT_TRUE(Holds(load_error(), "twofaced.yaml:")) << load_error();
  EXPECT_TRUE(Holds(load_error(), ": more_photos[0].rfch.centres.data: holds 3200 bytes"))
      << load_error();
  std::ofstream(entry()) << text;
  rewrite_entry("\n  - roi: [0, 0, 240, 165]\n", "\n  - roi: [0, 0, 240, 165]\n    extra: 1\n");
  EXPECT_TRUE(Holds(load_error(), "more_photos[0]")) << load_error();
  EXPECT_TRUE(Holds(load_error(), "extra")) << load_error();
  std::ofstream(entry()) << text;
  rewrite_entry("\n  - roi: [0, 0, 240, 165]\n", "\n  - roi: [0, 0, 241, 165]\n");
  EXPECT_TRUE(Holds(load_error(), ": more_photos[0].roi: is not inside the 240x165 training image"))
      << load_error();
  std::ofstream(entry()) << text;
  fs::remove(dir_ / "twofaced.1.png");
  EXPECT_TRUE(Holds(load_error(), ": more_photos[0]: training image ")) << load_error();
  EXPECT_TRUE(Holds(load_error(), "twofaced.1.png is missing or unreadable")) << load_error();
  std::ofstream(entry()) << text.substr(0, text.find("\nmore_photos:")) + "\nmore_photos: []\n";
  EXPECT_TRUE(Holds(load_error(), ": more_photos: needs 1 to 15 photos, got 0")) << load_error();
}

// The message train_object throws with, "" when it trains.
std::string training_error(const ObjectTrainingInput& in) {
  try {
    train_object(in, {});
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Training, RejectsABadFurtherPhotoNamingIt) {
  const VisionOptions o;
  auto in = testing::two_photo_training_input("twofaced", false);
  auto bad = in;
  bad.more_photos[0].roi = cv::Rect(200, 100, 100, 100);
  EXPECT_TRUE(Holds(training_error(bad),
                    "region of interest outside the image for twofaced "
                    "(photo 2)"));
  bad = in;
  bad.more_photos[0].image = cv::Mat(200, 300, CV_8UC3, cv::Scalar(40, 120, 200));
  EXPECT_TRUE(
      Holds(training_error(bad), "no SIFT features in the training region of twofaced (photo 2)"));
  bad = in;
  bad.more_photos.assign(kMaxPhotosPerObject, in.more_photos[0]);
  EXPECT_THROW(train_object(bad, o), std::invalid_argument);
  // A manual threshold is every photo's.
  in.manual_threshold = 0.3;
  const ObjectModel m = train_object(in, o);
  EXPECT_EQ(m.more_photos.at(0).threshold, 0.3);
  EXPECT_EQ(m.more_photos.at(0).threshold_method, "manual");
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
