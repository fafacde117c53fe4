// The map and graph messages as the planner reads them (a robot without a world file).
#include "components/search/conversions.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <utility>

#include "common/yaml_reader.hpp"
#include "planning/octomap_planner.hpp"

namespace lookout::search {
namespace {

// A 2 x 1 m map of 0.1 m cells from (1, 2): a wall cell at x = 1.25, unknown at x = 2.85.
nav_msgs::msg::OccupancyGrid small_map() {
  nav_msgs::msg::OccupancyGrid m;
  m.info.resolution = 0.1f;
  m.info.width = 20;
  m.info.height = 10;
  m.info.origin.position.x = 1.0;
  m.info.origin.position.y = 2.0;
  m.info.origin.orientation.w = 1.0;
  m.data.assign(200, 0);
  m.data[5 * 20 + 2] = 100;
  m.data[5 * 20 + 18] = -1;
  return m;
}

std::string error_of(const nav_msgs::msg::OccupancyGrid& m) {
  try {
    to_planning_grid(m, 0.5);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ConversionsTest, MapCellsFoldIntoPlannerCellsOccupiedFirst) {
  const planning::OccupancyGrid g = to_planning_grid(small_map(), 0.5);
  EXPECT_DOUBLE_EQ(g.resolution(), 0.5);
  const auto wall = g.cell_at({1.25, 2.55});
  ASSERT_TRUE(wall);
  EXPECT_EQ(g.state(*wall), planning::CellState::kOccupied);
  // A cell with one unknown map cell and free ones is free.
  const auto mixed = g.cell_at({2.85, 2.55});
  ASSERT_TRUE(mixed);
  EXPECT_EQ(g.state(*mixed), planning::CellState::kFree);
  // The grid's margin, beyond the map: unknown.
  const auto outside = g.cell_at({0.5, 1.5});
  ASSERT_TRUE(outside);
  EXPECT_EQ(g.state(*outside), planning::CellState::kUnknown);
  EXPECT_EQ(g.occupied_cells().size(), 1u);
}

TEST(ConversionsTest, MalformedMapsAreClearErrors) {
  auto m = small_map();
  m.data.pop_back();
  EXPECT_NE(error_of(m).find("/map: 199 cells for 20 x 10"), std::string::npos) << error_of(m);
  m = small_map();
  m.info.resolution = 0.0f;
  EXPECT_NE(error_of(m).find("resolution"), std::string::npos);
  m = small_map();
  m.info.width = 0;
  EXPECT_NE(error_of(m).find("empty"), std::string::npos);
  m = small_map();
  m.info.origin.orientation.z = 0.7071;
  m.info.origin.orientation.w = 0.7071;
  EXPECT_NE(error_of(m).find("rotated"), std::string::npos);
}

TEST(ConversionsTest, GraphNodesAndEdgesAsTheyAre) {
  lookout_msgs::msg::NavGraph g;
  g.nodes.resize(2);
  g.nodes[0].id = 4;
  g.nodes[0].x = 1.5;
  g.nodes[1].id = 7;
  g.nodes[1].is_door = true;
  g.edges.resize(1);
  g.edges[0].source = 4;
  g.edges[0].target = 7;
  const planning::NavigationGraph p = to_planning_graph(g);
  ASSERT_EQ(p.nodes.size(), 2u);
  EXPECT_EQ(p.nodes[0].id, 4);
  EXPECT_DOUBLE_EQ(p.nodes[0].x, 1.5);
  EXPECT_TRUE(p.nodes[1].is_door);
  ASSERT_EQ(p.edges.size(), 1u);
  EXPECT_EQ(p.edges[0].from, 4);
  EXPECT_EQ(p.edges[0].to, 7);
}

// The OctoMap as octomap_server publishes it on /octomap_binary comes back as the same tree.
TEST(Conversions, OctomapMessageRoundTrips) {
  octomap::OcTree tree(0.1);
  for (double x = 0; x < 1; x += 0.1) tree.updateNode(octomap::point3d(x, 0.5, 0.2), true);
  tree.updateNode(octomap::point3d(2, 2, 2), false);
  octomap_msgs::msg::Octomap m;
  m.binary = true;
  m.id = "OcTree";
  m.resolution = 0.1;
  const std::string data = planning::binary_data(tree);
  m.data.assign(data.begin(), data.end());
  const auto back = to_octree(m);
  EXPECT_EQ(back->size(), tree.size());
  EXPECT_DOUBLE_EQ(back->getResolution(), 0.1);
  const auto* hit = back->search(octomap::point3d(0.55, 0.5, 0.2));
  ASSERT_NE(hit, nullptr);
  EXPECT_TRUE(back->isNodeOccupied(hit));

  auto error = [](octomap_msgs::msg::Octomap bad) {
    try {
      to_octree(bad);
    } catch (const planning::OctoMapError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  ASSERT_GE(m.data.size(), 4u);
  auto bad = m;
  bad.data.pop_back();  // one node's two bytes short
  bad.data.pop_back();
  EXPECT_NE(error(bad).find("/octomap_binary: corrupt data"), std::string::npos) << error(bad);
  bad = m;
  bad.data.push_back(0);
  bad.data.push_back(0);
  EXPECT_NE(error(bad).find("runs on"), std::string::npos) << error(bad);
  bad = m;
  bad.id = "ColorOcTree";
  EXPECT_NE(error(bad).find("holds a 'ColorOcTree'"), std::string::npos);
  bad = m;
  bad.resolution = 1e-300;
  EXPECT_NE(error(bad).find("is not a voxel size"), std::string::npos);
  bad = m;
  bad.binary = false;
  EXPECT_NE(error(bad).find("full (probabilities) map"), std::string::npos);
}

// The camera as the planner takes it: size and field of view from the camera info, scaled back
// to the widest zoom; the head's limits and the camera's height from the frame's PTZ state.
TEST(Conversions, CameraFromCameraInfoAndPtzState) {
  sensor_msgs::msg::CameraInfo c;
  c.width = 320;
  c.height = 240;
  const double f1 = 160.0 / std::tan(47.5 / 2 * std::numbers::pi / 180);
  c.k = {2 * f1, 0, 159.5, 0, 2 * f1, 119.5, 0, 0, 1};  // taken at 2x
  lookout_msgs::msg::CameraFrameInfo f;
  f.camera_height = 1.2;
  f.ptz.zoom = 2.0;
  f.ptz.zoom_min = 1.0;
  f.ptz.zoom_max = 13.0;
  f.ptz.tilt_min = -0.5;
  f.ptz.tilt_max = 2.0;  // beyond straight up: clamped
  const auto o = with_camera({}, c, f);
  EXPECT_EQ(o.image_width, 320);
  EXPECT_EQ(o.image_height, 240);
  EXPECT_NEAR(o.horizontal_fov * 180 / std::numbers::pi, 47.5, 1e-9);
  EXPECT_DOUBLE_EQ(o.camera_height, 1.2);
  EXPECT_DOUBLE_EQ(o.zoom_max, 13.0);
  EXPECT_DOUBLE_EQ(o.tilt_min, -0.5);
  EXPECT_DOUBLE_EQ(o.tilt_max, std::numbers::pi / 2);
  auto bad = f;
  bad.ptz.zoom_min = std::nan("");
  EXPECT_THROW(with_camera({}, c, bad), std::invalid_argument);
  auto no_focal = c;
  no_focal.k[0] = 0;
  EXPECT_THROW(with_camera({}, no_focal, f), std::invalid_argument);

  // The same camera as a description (common/camera.hpp), as vision takes it: at 1x.
  f.ptz.pan_min = -1.5;
  f.ptz.pan_max = 1.5;
  const CameraDescription d = camera_description(c, f);
  EXPECT_EQ(d.width_px, 320);
  EXPECT_EQ(d.height_px, 240);
  EXPECT_NEAR(d.hfov_deg, 47.5, 1e-9);
  EXPECT_NEAR(d.focal_length_px(2.0), 2 * f1, 1e-9);
  EXPECT_DOUBLE_EQ(d.mount_height_m, 1.2);
  EXPECT_DOUBLE_EQ(d.pan_min_rad(), -1.5);
  EXPECT_DOUBLE_EQ(d.pan_max_rad(), 1.5);
  EXPECT_DOUBLE_EQ(d.tilt_min_rad(), -0.5);
  EXPECT_DOUBLE_EQ(d.tilt_max_rad(), 2.0);  // the head's as it is; the planner clamps it
  EXPECT_DOUBLE_EQ(d.zoom_max, 13.0);
  auto reversed = f;
  std::swap(reversed.ptz.pan_min, reversed.ptz.pan_max);
  EXPECT_THROW(camera_description(c, reversed), std::invalid_argument);
}

// A map_server map: the image's top row is the map's last; dark is occupied, light free, grey
// unknown (trinary, negate 0).
TEST(Conversions, MapServerFile) {
  const auto dir = std::filesystem::temp_directory_path() / "lookout-map-file-test";
  std::filesystem::create_directories(dir);
  cv::Mat img(2, 3, CV_8UC1, cv::Scalar(254));
  img.at<uint8_t>(0, 0) = 0;    // top left: occupied, the map's row 1
  img.at<uint8_t>(1, 2) = 205;  // bottom right: unknown, the map's row 0
  ASSERT_TRUE(cv::imwrite((dir / "map.pgm").string(), img));
  std::ofstream(dir / "map.yaml") << "image: map.pgm\nresolution: 0.05\norigin: [-1.0, 2.0, 0.0]\n"
                                     "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  const auto m = load_map_file(dir / "map.yaml");
  EXPECT_EQ(m.info.width, 3u);
  EXPECT_EQ(m.info.height, 2u);
  EXPECT_FLOAT_EQ(m.info.resolution, 0.05f);
  EXPECT_DOUBLE_EQ(m.info.origin.position.x, -1.0);
  EXPECT_EQ(m.data, (std::vector<int8_t>{0, 0, -1, 100, 0, 0}));

  std::ofstream(dir / "bad.yaml") << "image: map.pgm\nresolution: 0.05\norigin: [0, 0, 0.5]\n"
                                     "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  try {
    load_map_file(dir / "bad.yaml");
    ADD_FAILURE() << "a rotated map loaded";
  } catch (const common::YamlError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml:3: origin: a rotated map"), std::string::npos)
        << e.what();
  }
  std::ofstream(dir / "missing.yaml") << "image: none.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n"
                                         "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  EXPECT_THROW(load_map_file(dir / "missing.yaml"), common::YamlError);
  std::filesystem::remove_all(dir);
}

// map_server's other modes: scale puts a grey between the thresholds in proportion (1..99), raw
// takes the pixel as the value (above 100: unknown); another mode names the key.
TEST(Conversions, MapServerModes) {
  const auto dir = std::filesystem::temp_directory_path() / "lookout-map-mode-test";
  std::filesystem::create_directories(dir);
  cv::Mat img(1, 4, CV_8UC1);
  img.at<uint8_t>(0, 0) = 0;
  img.at<uint8_t>(0, 1) = 128;  // p = 0.498: between 0.196 and 0.65
  img.at<uint8_t>(0, 2) = 254;
  img.at<uint8_t>(0, 3) = 50;
  ASSERT_TRUE(cv::imwrite((dir / "map.pgm").string(), img));
  auto with_mode = [&](const std::string& mode) {
    std::ofstream(dir / "map.yaml") << "image: map.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n"
                                       "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: "
                                    << mode << "\n";
    return load_map_file(dir / "map.yaml").data;
  };
  EXPECT_EQ(with_mode("trinary"), (std::vector<int8_t>{100, -1, 0, 100}));
  const auto scale = with_mode("scale");
  EXPECT_EQ(scale[0], 100);
  EXPECT_EQ(scale[1], 1 + std::lround(98 * (127.0 / 255 - 0.196) / (0.65 - 0.196)));
  EXPECT_EQ(scale[2], 0);
  EXPECT_EQ(with_mode("raw"), (std::vector<int8_t>{0, -1, -1, 50}));
  try {
    with_mode("fancy");
    ADD_FAILURE() << "mode fancy read";
  } catch (const common::YamlError& e) {
    EXPECT_NE(std::string(e.what()).find("map.yaml:6: mode: 'fancy' is not trinary, scale or raw"),
              std::string::npos)
        << e.what();
  }
  std::filesystem::remove_all(dir);
}

// The map on its own raster: the same cells, corner and resolution.
TEST(Conversions, NativeGrid) {
  nav_msgs::msg::OccupancyGrid m;
  m.info.resolution = 0.05f;
  m.info.width = 3;
  m.info.height = 2;
  m.info.origin.position.x = -1.0;
  m.info.origin.position.y = 2.0;
  m.info.origin.orientation.w = 1.0;
  m.data = {0, 100, -1, 49, 50, 0};
  const planning::OccupancyGrid g = to_native_grid(m);
  ASSERT_EQ(g.width(), 3);
  ASSERT_EQ(g.height(), 2);
  EXPECT_DOUBLE_EQ(g.origin().x(), -1.0);
  EXPECT_NEAR(g.centre(g.index(2, 1)).y(), 2.075, 1e-6);
  using planning::CellState;
  const std::vector<CellState> want = {CellState::kFree, CellState::kOccupied, CellState::kUnknown,
                                       CellState::kFree, CellState::kOccupied, CellState::kFree};
  for (std::size_t c = 0; c < g.size(); ++c) EXPECT_EQ(g.state(c), want[c]) << c;
  m.data.pop_back();
  EXPECT_THROW(to_native_grid(m), std::invalid_argument);
}

}  // namespace
// Frames as vision reads them: bgr8 shared, the other encodings converted, and a frame that
// breaks the rules a remote one is held to refused with the reason.
TEST(Conversions, ImagesToBgr) {
  sensor_msgs::msg::Image img;
  img.width = 2;
  img.height = 1;
  img.encoding = "bgr8";
  img.step = 6;
  img.data = {1, 2, 3, 4, 5, 6};
  const cv::Mat bgr = to_bgr(img);
  EXPECT_EQ(bgr.data, img.data.data()) << "bgr8 is wrapped, not copied";
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 1), cv::Vec3b(4, 5, 6));

  img.encoding = "rgb8";
  EXPECT_EQ(to_bgr(img).at<cv::Vec3b>(0, 0), cv::Vec3b(3, 2, 1));
  img.encoding = "rgba8";
  img.step = 8;
  img.data = {1, 2, 3, 255, 4, 5, 6, 255};
  EXPECT_EQ(to_bgr(img).at<cv::Vec3b>(0, 1), cv::Vec3b(6, 5, 4));
  img.encoding = "bgra8";
  EXPECT_EQ(to_bgr(img).at<cv::Vec3b>(0, 1), cv::Vec3b(4, 5, 6));
  img.encoding = "mono8";
  img.step = 2;
  img.data = {7, 9};
  EXPECT_EQ(to_bgr(img).at<cv::Vec3b>(0, 1), cv::Vec3b(9, 9, 9));
  // Padded rows: step beyond width x pixel size is honoured.
  img.encoding = "bgr8";
  img.height = 2;
  img.step = 8;
  img.data = {1, 2, 3, 4, 5, 6, 0, 0, 7, 8, 9, 10, 11, 12, 0, 0};
  EXPECT_EQ(to_bgr(img).at<cv::Vec3b>(1, 1), cv::Vec3b(10, 11, 12));

  auto error_of = [](const sensor_msgs::msg::Image& m) {
    try {
      to_bgr(m);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  sensor_msgs::msg::Image bad = img;
  bad.data.resize(15);  // one byte short of step x height
  EXPECT_NE(error_of(bad), "no error");
  bad = img;
  bad.step = 5;  // less than a row of pixels
  EXPECT_NE(error_of(bad), "no error");
  bad = img;
  bad.encoding = "yuv422";
  EXPECT_NE(error_of(bad).find("yuv422"), std::string::npos) << error_of(bad);
  bad = img;
  bad.encoding = "32FC1";  // a known encoding vision does not read
  bad.width = 1;
  bad.step = 4;
  bad.data.resize(8);
  EXPECT_NE(error_of(bad).find("unsupported image encoding 32FC1"), std::string::npos)
      << error_of(bad);
}

}  // namespace lookout::search
