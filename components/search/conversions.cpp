#include "components/search/conversions.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>

#include "common/yaml_reader.hpp"
#include "idl/validation.hpp"
#include "planning/octomap_planner.hpp"

namespace lookout::search {

namespace {

// Throws std::invalid_argument on a map neither the planner nor scan matching can use.
void check_map(const nav_msgs::msg::OccupancyGrid& m) {
  const auto& info = m.info;
  const double res = info.resolution;
  const auto& q = info.origin.orientation;
  if (!(std::isfinite(res) && res > 0.0) || info.width == 0 || info.height == 0) {
    throw std::invalid_argument("/map: empty, or its resolution is not positive");
  }
  if (m.data.size() != static_cast<std::size_t>(info.width) * info.height) {
    throw std::invalid_argument("/map: " + std::to_string(m.data.size()) + " cells for " +
                                std::to_string(info.width) + " x " + std::to_string(info.height));
  }
  if (std::abs(q.x) > 1e-6 || std::abs(q.y) > 1e-6 || std::abs(q.z) > 1e-6) {
    throw std::invalid_argument("/map: a rotated origin is not supported");
  }
}

// ROS's trinary reading of a cell: at least 50 is occupied.
bool occupied(int8_t v) {
  return v >= 50;
}

}  // namespace

planning::OccupancyGrid to_planning_grid(const nav_msgs::msg::OccupancyGrid& m, double cell_size) {
  check_map(m);
  const auto& info = m.info;
  const double res = info.resolution;
  const Eigen::Vector2d origin(info.origin.position.x, info.origin.position.y);
  planning::BoundingBox box{origin, origin + Eigen::Vector2d(info.width * res, info.height * res)};
  planning::OccupancyGrid grid(box, cell_size, planning::CellState::kUnknown);
  for (uint32_t j = 0; j < info.height; ++j) {
    for (uint32_t i = 0; i < info.width; ++i) {
      const int8_t v = m.data[static_cast<std::size_t>(j) * info.width + i];
      if (v < 0) continue;
      const auto c = grid.cell_at(origin + Eigen::Vector2d((i + 0.5) * res, (j + 0.5) * res));
      if (!c) continue;
      if (occupied(v)) {
        grid.set_state(*c, planning::CellState::kOccupied);
      } else if (grid.state(*c) == planning::CellState::kUnknown) {
        grid.set_state(*c, planning::CellState::kFree);
      }
    }
  }
  return grid;
}

planning::OccupancyGrid to_native_grid(const nav_msgs::msg::OccupancyGrid& m) {
  check_map(m);
  const auto& info = m.info;
  planning::OccupancyGrid grid({info.origin.position.x, info.origin.position.y}, info.resolution,
                               static_cast<int>(info.width), static_cast<int>(info.height),
                               planning::CellState::kUnknown);
  for (std::size_t c = 0; c < grid.size(); ++c) {
    const int8_t v = m.data[c];
    if (v >= 0)
      grid.set_state(c, occupied(v) ? planning::CellState::kOccupied : planning::CellState::kFree);
  }
  return grid;
}

localization::OccupiedCells to_occupied_cells(const nav_msgs::msg::OccupancyGrid& m) {
  check_map(m);
  localization::OccupiedCells c;
  c.resolution = m.info.resolution;
  c.width = static_cast<int>(m.info.width);
  c.height = static_cast<int>(m.info.height);
  c.first_centre = {m.info.origin.position.x + c.resolution / 2,
                    m.info.origin.position.y + c.resolution / 2};
  c.occupied.reserve(m.data.size());
  for (int8_t v : m.data) c.occupied.push_back(occupied(v));
  return c;
}

planning::NavigationGraph to_planning_graph(const lookout_msgs::msg::NavGraph& g) {
  planning::NavigationGraph graph;
  for (const auto& n : g.nodes) graph.nodes.push_back({n.id, n.x, n.y, n.is_door});
  for (const auto& e : g.edges) graph.edges.push_back({e.source, e.target});
  return graph;
}

std::unique_ptr<octomap::OcTree> to_octree(const octomap_msgs::msg::Octomap& map) {
  if (!map.binary) {
    throw planning::OctoMapError(
        "/octomap_binary: a full (probabilities) map; the planner reads "
        "binary ones, as octomap_server publishes on octomap_binary");
  }
  return planning::octree_from_binary_data(
      map.id, map.resolution, std::string(map.data.begin(), map.data.end()), "/octomap_binary");
}

CameraDescription with_head(CameraDescription camera, const lookout_msgs::msg::PtzState& head) {
  auto finite = [](std::initializer_list<double> v) {
    return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
  };
  if (!finite({head.zoom, head.zoom_min, head.zoom_max, head.pan_min, head.pan_max, head.tilt_min,
               head.tilt_max}) ||
      head.zoom_min <= 0 || head.zoom_max < head.zoom_min || head.zoom <= 0 ||
      head.pan_max < head.pan_min || head.tilt_max < head.tilt_min) {
    throw std::invalid_argument(
        "PTZ state: zoom " + std::to_string(head.zoom) + " in [" + std::to_string(head.zoom_min) +
        ", " + std::to_string(head.zoom_max) + "], pan limits [" + std::to_string(head.pan_min) +
        ", " + std::to_string(head.pan_max) + "], tilt limits [" + std::to_string(head.tilt_min) +
        ", " + std::to_string(head.tilt_max) + "] are not a head's");
  }
  constexpr double deg = 180.0 / std::numbers::pi;
  camera.zoom_min = head.zoom_min;
  camera.zoom_max = head.zoom_max;
  camera.pan_min_deg = head.pan_min * deg;
  camera.pan_max_deg = head.pan_max * deg;
  camera.tilt_min_deg = head.tilt_min * deg;
  camera.tilt_max_deg = head.tilt_max * deg;
  return camera;
}

CameraDescription camera_description(const sensor_msgs::msg::CameraInfo& camera,
                                     const lookout_msgs::msg::CameraFrameInfo& frame) {
  const double fx = camera.k[0];
  if (camera.width == 0 || camera.height == 0 || camera.width > 100000 || camera.height > 100000) {
    throw std::invalid_argument("camera info: image size " + std::to_string(camera.width) + "x" +
                                std::to_string(camera.height) + " is not a camera's");
  }
  if (!std::isfinite(fx) || fx <= 0) {
    throw std::invalid_argument("camera info: focal length k[0] <= 0");
  }
  CameraDescription c = with_head(CameraDescription{}, frame.ptz);
  if (!std::isfinite(frame.camera_height) || frame.camera_height <= 0) {
    throw std::invalid_argument("frame info: camera height <= 0");
  }
  c.width_px = static_cast<int>(camera.width);
  c.height_px = static_cast<int>(camera.height);
  // The focal length grows with zoom: at 1x it is fx scaled back from the zoom now.
  c.hfov_deg = pinhole::fov_of(camera.width, fx / frame.ptz.zoom) * 180.0 / std::numbers::pi;
  c.mount_height_m = frame.camera_height;
  c.mount_forward_m = 0.0;  // the frame info does not say: over the base's centre
  return c;
}

planning::PlannerOptions with_camera(planning::PlannerOptions base,
                                     const sensor_msgs::msg::CameraInfo& camera,
                                     const lookout_msgs::msg::CameraFrameInfo& frame) {
  return planning::with_camera(base, camera_description(camera, frame));
}

nav_msgs::msg::OccupancyGrid load_map_file(const std::filesystem::path& map_yaml) {
  const common::YamlReader r(map_yaml.string());
  const YAML::Node root = common::YamlReader::load_file(map_yaml, r);
  r.allow_keys(
      root, "",
      {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh", "mode"});
  const std::string mode = root["mode"] ? r.text(root["mode"], "mode") : "trinary";
  if (mode != "trinary" && mode != "scale" && mode != "raw")
    r.fail(root["mode"], "mode", "'" + mode + "' is not trinary, scale or raw");
  std::filesystem::path image = r.text(r.require(root, "image", ""), "image");
  if (image.is_relative()) image = map_yaml.parent_path() / image;
  const double resolution = r.positive(r.require(root, "resolution", ""), "resolution");
  const auto origin = r.numbers(r.require(root, "origin", ""), "origin", 3, 3);
  if (std::abs(origin[2]) > 1e-9)
    r.fail(root["origin"], "origin", "a rotated map (yaw != 0) is not supported");
  const bool negate = root["negate"] && r.integer(root["negate"], "negate") != 0;
  const double occupied = r.number(r.require(root, "occupied_thresh", ""), "occupied_thresh");
  const double free = r.number(r.require(root, "free_thresh", ""), "free_thresh");
  if (occupied < 0 || occupied > 1 || free < 0 || free > 1 || free >= occupied) {
    r.fail(root, "free_thresh", "thresholds must satisfy 0 <= free_thresh < occupied_thresh <= 1");
  }
  const cv::Mat img = cv::imread(image.string(), cv::IMREAD_GRAYSCALE);
  if (img.empty())
    r.fail(root["image"], "image", "'" + image.string() + "' is not a readable image");
  nav_msgs::msg::OccupancyGrid m;
  m.header.frame_id = "map";
  m.info.resolution = static_cast<float>(resolution);
  m.info.width = static_cast<uint32_t>(img.cols);
  m.info.height = static_cast<uint32_t>(img.rows);
  m.info.origin.position.x = origin[0];
  m.info.origin.position.y = origin[1];
  m.info.origin.orientation.w = 1.0;
  m.data.resize(static_cast<std::size_t>(img.cols) * img.rows);
  for (int row = 0; row < img.rows; ++row) {
    const uint8_t* px = img.ptr<uint8_t>(row);
    // The image's top row is the map's last (map_server's convention).
    int8_t* cell = m.data.data() + static_cast<std::size_t>(img.rows - 1 - row) * img.cols;
    for (int col = 0; col < img.cols; ++col) {
      if (mode == "raw") {
        cell[col] = px[col] <= 100 ? static_cast<int8_t>(px[col]) : int8_t{-1};
        continue;
      }
      const double p = negate ? px[col] / 255.0 : (255 - px[col]) / 255.0;
      if (p > occupied || p < free || mode == "trinary") {
        cell[col] = p > occupied ? 100 : p < free ? 0 : -1;
      } else {  // scale: in between, in proportion
        cell[col] = static_cast<int8_t>(1 + std::lround(98 * (p - free) / (occupied - free)));
      }
    }
  }
  return m;
}

cv::Mat to_bgr(const sensor_msgs::msg::Image& image) {
  if (const std::string problem = idl::validate(image); !problem.empty()) {
    throw std::invalid_argument(problem);
  }
  // The OpenCV type of each encoding read, and its conversion to BGR (-1: none).
  static const std::map<std::string, std::pair<int, int>> kEncodings = {
      {"bgr8", {CV_8UC3, -1}},
      {"rgb8", {CV_8UC3, cv::COLOR_RGB2BGR}},
      {"mono8", {CV_8UC1, cv::COLOR_GRAY2BGR}},
      {"bgra8", {CV_8UC4, cv::COLOR_BGRA2BGR}},
      {"rgba8", {CV_8UC4, cv::COLOR_RGBA2BGR}}};
  const auto encoding = kEncodings.find(image.encoding);
  if (encoding == kEncodings.end()) {
    throw std::invalid_argument("unsupported image encoding " + image.encoding +
                                " (bgr8, rgb8, mono8, bgra8 and rgba8 are read)");
  }
  // Vision only reads the buffer: the const_cast does not let anything write it.
  const cv::Mat view(static_cast<int>(image.height), static_cast<int>(image.width),
                     encoding->second.first, const_cast<uint8_t*>(image.data.data()), image.step);
  if (encoding->second.second < 0) return view;
  cv::Mat bgr;
  cv::cvtColor(view, bgr, encoding->second.second);
  return bgr;
}

}  // namespace lookout::search
