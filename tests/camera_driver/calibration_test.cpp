// The camera driver's calibration (drivers/camera/calibration.hpp): ROS camera_calibration files
// read, checked and written, the field of view from K, and the zoom calibration table.
#include "drivers/camera/calibration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace lookout::drivers::camera {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// What camera_calibration writes (its tutorial's narrow_stereo camera), one key a line.
const std::vector<std::string> kRosFile = {
    "image_width: 640",            // 1
    "image_height: 480",           // 2
    "camera_name: narrow_stereo",  // 3
    "camera_matrix:",              // 4
    "  rows: 3",                   // 5
    "  cols: 3",                   // 6
    "  data: [430.215550, 0.000000, 306.691343, 0.000000, 430.531693, 227.224800, "
    "0.000000, 0.000000, 1.000000]",                                  // 7
    "distortion_model: plumb_bob",                                    // 8
    "distortion_coefficients:",                                       // 9
    "  rows: 1",                                                      // 10
    "  cols: 5",                                                      // 11
    "  data: [-0.337586, 0.111612, -0.000218, -0.000036, 0.000000]",  // 12
    "rectification_matrix:",                                          // 13
    "  rows: 3",                                                      // 14
    "  cols: 3",                                                      // 15
    "  data: [0.999800, -0.008989, 0.017815, 0.008799, 0.999887, 0.010713, -0.017910, "
    "-0.010554, 0.999784]",  // 16
    "projection_matrix:",    // 17
    "  rows: 3",             // 18
    "  cols: 4",             // 19
    "  data: [295.534882, 0.000000, 285.557655, 0.000000, 0.000000, 295.534882, "
    "223.157940, 0.000000, 0.000000, 0.000000, 1.000000, 0.000000]",  // 20
};

std::string join(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

// The ROS file with line `line` (1-based) replaced by `text` (erased when it is empty).
std::string with_line(int line, const std::string& text) {
  auto lines = kRosFile;
  if (text.empty()) {
    lines.erase(lines.begin() + (line - 1));
  } else {
    lines[static_cast<std::size_t>(line - 1)] = text;
  }
  return join(lines);
}

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("lookout_camera_driver_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir / name;
}

// parse_calibration(text) fails with "test.yaml:LINE: KEY: ..." whose message contains `words`.
void expect_error(const std::string& text, int line, const std::string& key,
                  const std::string& words) {
  try {
    parse_calibration(text, "test.yaml");
    ADD_FAILURE() << "no error; expected line " << line << " key " << key;
  } catch (const common::YamlError& e) {
    EXPECT_EQ(e.file(), "test.yaml");
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.key(), key) << e.what();
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("test.yaml:" + std::to_string(line) + ": " + key + ": ", 0), 0u) << what;
    EXPECT_NE(what.find(words), std::string::npos) << what << " (expected '" << words << "')";
  }
}

TEST(Calibration, ReadsARosCameraCalibrationFile) {
  const auto c = parse_calibration(join(kRosFile), "test.yaml");
  EXPECT_EQ(c.image_width, 640);
  EXPECT_EQ(c.image_height, 480);
  EXPECT_EQ(c.camera_name, "narrow_stereo");
  EXPECT_EQ(c.K[0], 430.215550);
  EXPECT_EQ(c.K[2], 306.691343);
  EXPECT_EQ(c.K[4], 430.531693);
  EXPECT_EQ(c.K[5], 227.224800);
  EXPECT_EQ(c.K[8], 1.0);
  EXPECT_EQ(c.distortion_model, "plumb_bob");
  EXPECT_EQ(c.D, (std::vector<double>{-0.337586, 0.111612, -0.000218, -0.000036, 0.0}));
  EXPECT_EQ(c.R[1], -0.008989);
  EXPECT_EQ(c.R[8], 0.999784);
  EXPECT_EQ(c.P[0], 295.534882);
  EXPECT_EQ(c.P[6], 223.157940);
  EXPECT_EQ(c.P[10], 1.0);
  EXPECT_EQ(c.P[11], 0.0);
}

TEST(Calibration, RoundTripsThroughAFileExactly) {
  for (const std::string model : {"plumb_bob", "rational_polynomial", "equidistant"}) {
    CameraCalibration c = ideal_calibration(1280, 720, 61.3, "lab camera: ptz #1");
    c.K[2] = 640.1 / 3.0;
    c.K[1] = 1e-17;
    c.distortion_model = model;
    c.D.clear();
    for (std::size_t i = 0; i < distortion_count(model); ++i) c.D.push_back(0.1 * (i + 1) / 7.0);
    c.R[1] = -1.0 / 3.0;
    c.P[3] = -12345.678901234567;
    const auto path = scratch(model + ".yaml");
    write_calibration(c, path);
    EXPECT_EQ(read_calibration(path), c) << calibration_yaml(c);
  }
}

TEST(Calibration, TheRosFileRoundTrips) {
  const auto c = parse_calibration(join(kRosFile), "test.yaml");
  EXPECT_EQ(parse_calibration(calibration_yaml(c), "again.yaml"), c);
}

TEST(Calibration, AMissingKeyIsNamed) {
  expect_error(with_line(3, ""), 1, "camera_name", "is required");
  expect_error(with_line(1, ""), 1, "image_width", "is required");
  // Without the whole projection matrix (its last four lines).
  auto lines = kRosFile;
  lines.resize(16);
  expect_error(join(lines), 1, "projection_matrix", "is required");
  // Inside a matrix: the matrix's mapping starts on line 5.
  expect_error(with_line(6, ""), 5, "camera_matrix.cols", "is required");
  expect_error(with_line(12, ""), 10, "distortion_coefficients.data", "is required");
}

TEST(Calibration, AWrongShapeIsNamed) {
  expect_error(with_line(5, "  rows: 2"), 5, "camera_matrix.rows", "must be 3");
  expect_error(with_line(15, "  cols: 4"), 15, "rectification_matrix.cols", "must be 3");
  expect_error(with_line(19, "  cols: 3"), 19, "projection_matrix.cols", "must be 4");
  expect_error(with_line(10, "  rows: 5"), 10, "distortion_coefficients.rows", "must be 1");
  // rows x cols right, the data's length not.
  expect_error(with_line(7, "  data: [430.2, 0, 306.7, 0, 430.5, 227.2, 0, 0]"), 7,
               "camera_matrix.data", "must be a list of 9 numbers (3x3, row-major), got 8");
  expect_error(with_line(16, "  data: 1.0"), 16, "rectification_matrix.data", "got no list");
  auto flat = kRosFile;  // the matrix as a plain list
  flat[3] = "camera_matrix: [430.2, 0, 306.7, 0, 430.5, 227.2, 0, 0, 1]";
  flat.erase(flat.begin() + 4, flat.begin() + 7);
  expect_error(join(flat), 4, "camera_matrix", "must be a mapping");
}

TEST(Calibration, AWrongDistortionCountIsNamed) {
  // plumb_bob has five coefficients.
  expect_error(join([] {
                 auto l = kRosFile;
                 l[10] = "  cols: 4";
                 l[11] = "  data: [-0.337586, 0.111612, -0.000218, -0.000036]";
                 return l;
               }()),
               11, "distortion_coefficients.cols", "must be 5 (5 coefficients for plumb_bob)");
  expect_error(with_line(8, "distortion_model: rational_polynomial"), 11,
               "distortion_coefficients.cols",
               "must be 8 (8 coefficients for rational_polynomial)");
  expect_error(with_line(8, "distortion_model: equidistant"), 11, "distortion_coefficients.cols",
               "must be 4 (4 coefficients for equidistant)");
  expect_error(with_line(12, "  data: [-0.337586, 0.111612, -0.000218, -0.000036]"), 12,
               "distortion_coefficients.data", "got 4");
  expect_error(with_line(8, "distortion_model: fisheye"), 8, "distortion_model",
               "unknown model 'fisheye'");
}

TEST(Calibration, ANonPositiveFocalLengthIsNamed) {
  expect_error(with_line(7, "  data: [-430.2, 0, 306.7, 0, 430.5, 227.2, 0, 0, 1]"), 7,
               "camera_matrix.data[0]", "fx must be positive, got -430.2");
  expect_error(with_line(7, "  data: [430.2, 0, 306.7, 0, 0, 227.2, 0, 0, 1]"), 7,
               "camera_matrix.data[4]", "fy must be positive");
  expect_error(with_line(20, "  data: [295.5, 0, 285.6, 0, 0, -295.5, 223.2, 0, 0, 0, 1, 0]"), 20,
               "projection_matrix.data[5]", "fy must be positive");
  expect_error(with_line(7, "  data: [430.2, 0, 306.7, 0, 430.5, 227.2, 0, 0, 2]"), 7,
               "camera_matrix.data", "the last row must be [0, 0, 1]");
}

TEST(Calibration, ANonFiniteNumberIsNamed) {
  expect_error(with_line(7, "  data: [430.2, 0, 306.7, 0, .nan, 227.2, 0, 0, 1]"), 7,
               "camera_matrix.data[4]", "must be a finite number, got '.nan'");
  expect_error(with_line(12, "  data: [-0.3, 0.1, .inf, 0, 0]"), 12,
               "distortion_coefficients.data[2]", "must be a finite number");
  expect_error(with_line(16, "  data: [1, 0, 0, 0, one, 0, 0, 0, 1]"), 16,
               "rectification_matrix.data[4]", "must be a finite number, got 'one'");
}

TEST(Calibration, AnUnknownOrRepeatedKeyIsRefused) {
  expect_error(with_line(3, "camera_nam: narrow_stereo"), 3, "camera_nam", "unknown key");
  expect_error(with_line(6, "  cols: 3\n  step: 3"), 7, "camera_matrix.step", "unknown key");
  expect_error(join(kRosFile) + "image_width: 320\n", 21, "image_width", "given twice");
}

TEST(Calibration, OtherBadValuesAreNamed) {
  expect_error(with_line(1, "image_width: 0"), 1, "image_width", "must be a positive number");
  expect_error(with_line(2, "image_height: 480.5"), 2, "image_height", "must be an integer");
  expect_error(with_line(3, "camera_name: ''"), 3, "camera_name", "must be a non-empty string");
  expect_error("- 1\n- 2\n", 1, "(root)", "must be a mapping");
  expect_error("image_width: [1\n", 2, "(syntax)", "");
}

TEST(Calibration, AFileThatCannotBeReadIsNamed) {
  const auto path = scratch("missing.yaml");
  std::filesystem::remove(path);
  try {
    read_calibration(path);
    ADD_FAILURE() << "no error";
  } catch (const common::YamlError& e) {
    EXPECT_EQ(e.file(), path.string());
    EXPECT_EQ(e.line(), 0);
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos) << e.what();
  }
  // An error in a file on disk names the file.
  const auto bad = scratch("bad.yaml");
  std::ofstream(bad) << with_line(11, "  cols: 4");
  try {
    read_calibration(bad);
    ADD_FAILURE() << "no error";
  } catch (const common::YamlError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(bad.string() + ":11: distortion_coefficients.cols: ", 0),
              0u)
        << e.what();
  }
}

TEST(Calibration, FieldOfViewFromK) {
  const auto c = parse_calibration(join(kRosFile), "test.yaml");
  // 2 atan(640 / 2 / 430.21555), by hand: 73.2847 degrees.
  EXPECT_NEAR(horizontal_fov_deg(c), 73.28471415843198, 1e-9);
  EXPECT_NEAR(horizontal_fov_deg(ideal_calibration(320, 240, 47.5)), 47.5, 1e-12);

  CameraDescription base = kPaperCamera;
  base.zoom_max = 20;
  base.pan_min_deg = -170;
  const auto d = camera_description(c, base);
  EXPECT_EQ(d.width_px, 640);
  EXPECT_EQ(d.height_px, 480);
  EXPECT_NEAR(d.hfov_deg, 73.28471415843198, 1e-9);
  EXPECT_NEAR(d.focal_length_px(), 430.215550, 1e-6);
  EXPECT_EQ(d.zoom_max, 20);
  EXPECT_EQ(d.pan_min_deg, -170);
  EXPECT_EQ(d.mount_height_m, kPaperCamera.mount_height_m);
}

// ---- the zoom table ----

TEST(ZoomTable, InterpolatesTheFocalLength) {
  const double wide = 47.5;
  const double tele = pinhole::fov_at_zoom(wide * kDeg, 13) / kDeg;
  const ZoomTable table({{1, wide}, {13, tele}});
  // An ideal lens whose zoom is its magnification: exact between the two ends.
  for (double zoom : {1.0, 2.0, 4.5, 8.0, 13.0}) {
    EXPECT_NEAR(table.hfov_deg(zoom), pinhole::fov_at_zoom(wide * kDeg, zoom) / kDeg, 1e-9) << zoom;
    EXPECT_NEAR(table.zoom_for_hfov(table.hfov_deg(zoom)), zoom, 1e-9) << zoom;
  }
  // Clamped to the table's ends.
  EXPECT_EQ(table.hfov_deg(0.5), wide);
  EXPECT_EQ(table.hfov_deg(20), tele);
  EXPECT_EQ(table.zoom_for_hfov(60), 1);
  EXPECT_EQ(table.zoom_for_hfov(1), 13);
  EXPECT_EQ(table.zoom_min(), 1);
  EXPECT_EQ(table.zoom_max(), 13);
}

TEST(ZoomTable, InterpolatesBetweenMeasuredSteps) {
  // A head's zoom steps (VISCA's 0..0x4000), measured fields of view.
  const ZoomTable table({{0, 60}, {4000, 30}, {16384, 5}});
  EXPECT_EQ(table.hfov_deg(0), 60);
  EXPECT_NEAR(table.hfov_deg(4000), 30, 1e-12);
  EXPECT_NEAR(table.hfov_deg(16384), 5, 1e-12);
  // Half-way between two steps the focal length is the mean of theirs.
  const double f = (1 / std::tan(30 * kDeg) + 1 / std::tan(15 * kDeg)) / 2;
  EXPECT_NEAR(table.hfov_deg(2000), 2 * std::atan(1 / f) / kDeg, 1e-9);
  EXPECT_GT(table.hfov_deg(2000), 30);
  EXPECT_LT(table.hfov_deg(2000), 60);
  // Monotone everywhere.
  double last = 180;
  for (double z = 0; z <= 16384; z += 64) {
    EXPECT_LT(table.hfov_deg(z), last) << z;
    last = table.hfov_deg(z);
    EXPECT_NEAR(table.zoom_for_hfov(last), z, 1e-6) << z;
  }
}

TEST(ZoomTable, RejectsTablesThatAreNotMonotone) {
  const auto rejects = [](std::vector<ZoomTable::Point> points, const std::string& words) {
    try {
      ZoomTable table(std::move(points));
      ADD_FAILURE() << "accepted; expected '" << words << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  rejects({{1, 47.5}, {2, 30}, {2, 20}}, "point 2: zooms must increase strictly");
  rejects({{1, 47.5}, {3, 30}, {2, 20}}, "point 2: zooms must increase strictly");
  rejects({{1, 47.5}, {2, 30}, {3, 35}}, "point 2: fields of view must decrease strictly");
  rejects({{1, 47.5}, {2, 47.5}}, "point 1: fields of view must decrease strictly");
  rejects({{1, 47.5}}, "at least two points");
  rejects({}, "at least two points");
  rejects({{1, 47.5}, {2, std::nan("")}}, "point 1: zoom and field of view must be finite");
  rejects({{1, 180}, {2, 30}}, "point 0: the field of view must be in (0, 180)");
  rejects({{1, 30}, {2, -3}}, "point 1: the field of view must be in (0, 180)");
}

TEST(ZoomTable, ReadsFromYamlWithLinesAndKeys) {
  const common::YamlReader reader("head.yaml");
  const auto root = common::YamlReader::parse(
      "zoom_fov:\n"
      "  - [0, 60]\n"
      "  - [4000, 30]\n"
      "  - [16384, 5]\n",
      reader);
  const auto table = ZoomTable::from_yaml(root["zoom_fov"], reader, "zoom_fov");
  EXPECT_EQ(table.points(), (std::vector<ZoomTable::Point>{{0, 60}, {4000, 30}, {16384, 5}}));

  const auto fails = [&](const std::string& text, int line, const std::string& key,
                         const std::string& words) {
    const auto r = common::YamlReader::parse(text, reader);
    try {
      ZoomTable::from_yaml(r["zoom_fov"], reader, "zoom_fov");
      ADD_FAILURE() << "accepted " << text;
    } catch (const common::YamlError& e) {
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_EQ(e.key(), key) << e.what();
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  fails("zoom_fov:\n  - [0, 60]\n  - [4000, 30]\n  - [3000, 5]\n", 4, "zoom_fov[2]",
        "zooms must increase strictly");
  fails("zoom_fov:\n  - [0, 60]\n  - [4000, 65]\n", 3, "zoom_fov[1]",
        "fields of view must decrease strictly");
  fails("zoom_fov:\n  - [0, 60]\n  - [4000]\n", 3, "zoom_fov[1]", "must be a list of 2 numbers");
  fails("zoom_fov:\n  - [0, 60]\n  - [4000, .nan]\n", 3, "zoom_fov[1][1]", "finite");
  fails("zoom_fov:\n  - [0, 60]\n", 2, "zoom_fov", "at least two points");
  fails("zoom_fov: 3\n", 1, "zoom_fov", "must be a list of [zoom, hfov_deg] pairs");
}

}  // namespace
}  // namespace lookout::drivers::camera
