// The CameraDriver component in one process on opencv-doc's videos: the calibration scaled to a
// zoom; a source that cannot be opened, a malformed calibration file or zoom table fail at start
// naming the parameter, the file and the key; a file ends (the driver stops, still alive) or
// loops.
#include "drivers/camera/components/camera_driver.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "components/runtime/executor.hpp"

using namespace lookout::runtime;
using namespace lookout::drivers::camera;
using namespace std::chrono_literals;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
const std::string kData = "/usr/share/doc/opencv-doc/examples/data/";
const std::string kVideo = kData + "vtest.avi";  // 795 frames

std::filesystem::path temp_file(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() /
                 ("lookout_camera_component_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(p) << text;
  return p;
}

NodeOptions camera_options(const std::shared_ptr<Context>& c,
                           std::map<std::string, std::string> params) {
  NodeOptions o;
  o.context = c;
  o.name = "camera";
  o.class_name = "lookout::drivers::camera::CameraDriver";
  o.where = {"test.launch.yaml", 4};
  for (const auto& [k, v] : params) o.parameters[k] = ParameterOverride{YAML::Load(v), o.where};
  return o;
}

// The ParameterError's message of a driver that must not start.
std::string start_error(std::map<std::string, std::string> params) {
  try {
    CameraDriver camera(camera_options(Context::create(), std::move(params)));
  } catch (const ParameterError& e) {
    return e.what();
  }
  return "(it started)";
}

}  // namespace

TEST(CameraCalibrationAtZoom, ScalesTheFocalLengthsByTheZoomTable) {
  const CameraCalibration c = ideal_calibration(320, 240, 50.0);
  const ZoomTable table({{1, 50.0}, {4, 14.0}, {10, 5.0}});
  const CameraCalibration at4 = calibration_at_zoom(c, 1.0, 4.0, &table);
  EXPECT_NEAR(horizontal_fov_deg(at4), 14.0, 1e-9);
  EXPECT_NEAR(at4.fy() / at4.fx(), c.fy() / c.fx(), 1e-12);
  EXPECT_EQ(at4.cx(), c.cx());
  EXPECT_EQ(at4.cy(), c.cy());
  EXPECT_EQ(at4.P[0], at4.K[0]);
  EXPECT_EQ(at4.P[5], at4.K[4]);
  EXPECT_EQ(at4.D, c.D);
  // Calibrated at 4x: at 4x it is the file's, at 1x the table's widest.
  EXPECT_EQ(calibration_at_zoom(c, 4.0, 4.0, &table), c);
  EXPECT_NEAR(std::tan(horizontal_fov_deg(calibration_at_zoom(c, 4.0, 1.0, &table)) * kDeg / 2),
              std::tan(50.0 * kDeg / 2) * std::tan(50.0 * kDeg / 2) / std::tan(14.0 * kDeg / 2),
              1e-9);
  // Without a table: an ideal lens, the focal length times the magnification.
  EXPECT_NEAR(calibration_at_zoom(c, 1.0, 3.0, nullptr).fx(), 3 * c.fx(), 1e-9);
  EXPECT_THROW(calibration_at_zoom(c, 1.0, 0.0, nullptr), std::invalid_argument);
  EXPECT_THROW(calibration_at_zoom(c, NAN, 1.0, nullptr), std::invalid_argument);
}

TEST(CameraDriverComponent, ASourceThatCannotBeOpenedFailsAtStart) {
  std::string e = start_error({{"source", "/nonexistent/run.avi"}});
  EXPECT_NE(e.find("test.launch.yaml:4"), std::string::npos) << e;
  EXPECT_NE(e.find("'source'"), std::string::npos) << e;
  EXPECT_NE(e.find("video file /nonexistent/run.avi: no such file"), std::string::npos) << e;
  const auto junk = temp_file("junk.avi", "not a video\n");
  e = start_error({{"source", junk.string()}});
  EXPECT_NE(e.find("cannot open video file"), std::string::npos) << e;
  std::filesystem::remove(junk);
  e = start_error({{"source", "ftp://camera.local/stream"}});
  EXPECT_NE(e.find("'source'"), std::string::npos) << e;
}

TEST(CameraDriverComponent, AMalformedCalibrationFileFailsAtStartNamingFileAndKey) {
  if (!std::filesystem::exists(kVideo)) GTEST_SKIP() << "opencv-doc's " << kVideo << " is absent";
  std::string text = calibration_yaml(ideal_calibration(320, 240, 50.0, "test"));
  const std::string key = "distortion_model: plumb_bob";
  ASSERT_NE(text.find(key), std::string::npos) << text;
  text.replace(text.find(key), key.size(), "distortion_model: fisheye_of_my_own");
  const auto bad = temp_file("bad_calibration.yaml", text);
  const std::string e = start_error({{"source", kVideo}, {"calibration_file", bad.string()}});
  EXPECT_NE(e.find("'calibration_file'"), std::string::npos) << e;
  EXPECT_NE(e.find(bad.string()), std::string::npos) << e;
  EXPECT_NE(e.find("distortion_model"), std::string::npos) << e;
  std::filesystem::remove(bad);

  const std::string missing =
      start_error({{"source", kVideo}, {"calibration_file", "/nonexistent/camera.yaml"}});
  EXPECT_NE(missing.find("/nonexistent/camera.yaml"), std::string::npos) << missing;

  // The zoom table: fields of view that do not narrow as the zoom grows.
  const std::string table = start_error({{"source", kVideo},
                                         {"zoom_table.zoom", "[1.0, 2.0]"},
                                         {"zoom_table.hfov_deg", "[40.0, 45.0]"}});
  EXPECT_NE(table.find("zoom_table"), std::string::npos) << table;
  EXPECT_NE(table.find("decrease"), std::string::npos) << table;
  const std::string counts = start_error(
      {{"source", kVideo}, {"zoom_table.zoom", "[1.0, 2.0]"}, {"zoom_table.hfov_deg", "[40.0]"}});
  EXPECT_NE(counts.find("1 values for 2 zooms"), std::string::npos) << counts;
  const auto table_file = temp_file("zoom.yaml", "zoom_table: [[1, 50], [2]]\n");
  const std::string file =
      start_error({{"source", kVideo}, {"zoom_table_file", table_file.string()}});
  EXPECT_NE(file.find(table_file.string() + ":1"), std::string::npos) << file;
  EXPECT_NE(file.find("zoom_table[1]"), std::string::npos) << file;
  std::filesystem::remove(table_file);
}

TEST(CameraDriverComponent, AFileEndsAndTheDriverStopsOrLoops) {
  if (!std::filesystem::exists(kVideo)) GTEST_SKIP() << "opencv-doc's " << kVideo << " is absent";
  for (const bool loop : {false, true}) {
    SCOPED_TRACE(loop ? "loop" : "no loop");
    auto c = Context::create();
    NodeOptions viewer_options;
    viewer_options.context = c;
    viewer_options.name = "viewer";
    auto viewer = std::make_shared<Node>(viewer_options);
    std::atomic<int> images{0};
    std::atomic<bool> bad{false};
    auto sub = viewer->create_subscription<sensor_msgs::msg::Image>(
        "/camera/image_raw", "sensor_data", [&](std::shared_ptr<const sensor_msgs::msg::Image> m) {
          if (m->encoding != "bgr8" || m->width != 320 || m->height != 240 ||
              m->data.size() != 320u * 240u * 3u) {
            bad = true;
          }
          ++images;
        });
    auto camera = std::make_shared<CameraDriver>(camera_options(
        c, {{"source", kVideo}, {"rate", "1000"}, {"loop", loop ? "true" : "false"}}));
    Executor ex(c);
    ex.add_node(viewer);
    ex.add_node(camera);
    if (loop) {
      ASSERT_TRUE(ex.spin_until([&] { return camera->frames_published() > 900; }, 300s));
      EXPECT_FALSE(camera->finished());
    } else {
      ASSERT_TRUE(ex.spin_until([&] { return camera->finished(); }, 300s));
      EXPECT_EQ(camera->frames_published(), 795u);
    }
    EXPECT_GT(images.load(), 0);
    EXPECT_FALSE(bad.load());
    ex.remove_node(camera);
  }
}

TEST(CameraDriverComponent, ALiveSourceThatIsNotThereIsRetriedNotFatal) {
  // A camera may come after the driver (plugged in, a stream starting): it starts and retries
  // (logged as "cannot open V4L2 device ...; retrying every 0.05 s") until it is destroyed.
  auto c = Context::create();
  auto camera = std::make_shared<CameraDriver>(
      camera_options(c, {{"source", "/dev/video_lookout_none"}, {"reconnect_delay", "0.05"}}));
  Executor ex(c);
  ex.add_node(camera);
  ex.spin_until([] { return false; }, 500ms);  // some attempts
  EXPECT_FALSE(camera->finished());
  EXPECT_EQ(camera->frames_published(), 0u);
  ex.remove_node(camera);
  camera.reset();  // stops the retrying thread
}
