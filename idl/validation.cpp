#include "idl/validation.hpp"

#include <cmath>
#include <map>
#include <set>

namespace lookout::idl {

int bytes_per_pixel(const std::string& encoding) {
  static const std::map<std::string, int> kBytes = {
      {"mono8", 1},       {"8UC1", 1},        {"mono16", 2}, {"16UC1", 2},       {"rgb8", 3},
      {"bgr8", 3},        {"8UC3", 3},        {"rgba8", 4},  {"bgra8", 4},       {"8UC4", 4},
      {"32FC1", 4},       {"rgb16", 6},       {"bgr16", 6},  {"rgba16", 8},      {"bgra16", 8},
      {"16UC3", 6},       {"32FC3", 12},      {"64FC1", 8},  {"bayer_rggb8", 1}, {"bayer_bggr8", 1},
      {"bayer_gbrg8", 1}, {"bayer_grbg8", 1}, {"yuv422", 2}};
  auto it = kBytes.find(encoding);
  return it == kBytes.end() ? 0 : it->second;
}

template <>
std::string validate(const sensor_msgs::msg::Image& m) {
  const int bpp = bytes_per_pixel(m.encoding);
  if (bpp == 0) return "unknown image encoding '" + m.encoding + "'";
  if (static_cast<uint64_t>(m.step) < static_cast<uint64_t>(m.width) * bpp) {
    return "step " + std::to_string(m.step) + " is less than width " + std::to_string(m.width) +
           " x " + std::to_string(bpp) + " bytes per pixel";
  }
  const uint64_t expected = static_cast<uint64_t>(m.step) * m.height;
  if (m.data.size() != expected) {
    return "data has " + std::to_string(m.data.size()) + " bytes, step x height is " +
           std::to_string(expected);
  }
  return {};
}

template <>
std::string validate(const sensor_msgs::msg::CameraInfo& m) {
  for (double v : m.k) {
    if (!std::isfinite(v)) return "camera matrix k has a non-finite value";
  }
  return {};
}

template <>
std::string validate(const sensor_msgs::msg::LaserScan& m) {
  if (!std::isfinite(m.angle_min) || !std::isfinite(m.angle_max) ||
      !std::isfinite(m.angle_increment) || m.angle_increment == 0.0f) {
    return "angle_min, angle_max and a non-zero angle_increment must be finite";
  }
  if (!m.intensities.empty() && m.intensities.size() != m.ranges.size()) {
    return "intensities has " + std::to_string(m.intensities.size()) + " values, ranges " +
           std::to_string(m.ranges.size());
  }
  const double span = (m.angle_max - m.angle_min) / m.angle_increment;
  if (span < 0 || std::fabs(span + 1 - static_cast<double>(m.ranges.size())) > 1.5) {
    return "ranges has " + std::to_string(m.ranges.size()) + " values, the angles give " +
           std::to_string(static_cast<long>(std::lround(span + 1)));
  }
  return {};
}

template <>
std::string validate(const nav_msgs::msg::OccupancyGrid& m) {
  const uint64_t expected = static_cast<uint64_t>(m.info.width) * m.info.height;
  if (m.data.size() != expected) {
    return "data has " + std::to_string(m.data.size()) + " cells, width x height is " +
           std::to_string(expected);
  }
  if (!(m.info.resolution > 0.0f) || !std::isfinite(m.info.resolution)) {
    return "resolution must be positive";
  }
  return {};
}

template <>
std::string validate(const lookout_msgs::msg::NavGraph& m) {
  std::set<int32_t> ids;
  for (const auto& n : m.nodes) {
    if (!std::isfinite(n.x) || !std::isfinite(n.y)) {
      return "node " + std::to_string(n.id) + " has a non-finite position";
    }
    if (!ids.insert(n.id).second) return "node id " + std::to_string(n.id) + " is used twice";
  }
  for (const auto& e : m.edges) {
    if (!ids.count(e.source) || !ids.count(e.target)) {
      return "edge " + std::to_string(e.source) + " -> " + std::to_string(e.target) +
             " names a node that does not exist";
    }
  }
  return {};
}

template <>
std::string validate(const lookout_msgs::msg::PtzCommand& m) {
  if (!std::isfinite(m.pan) || !std::isfinite(m.tilt) || !std::isfinite(m.zoom)) {
    return "pan, tilt and zoom must be finite";
  }
  if (m.zoom <= 0.0) return "zoom must be positive";
  return {};
}

template <>
std::string validate(const lookout_msgs::msg::PtzState& m) {
  for (double v : {m.pan, m.tilt, m.zoom, m.horizontal_fov, m.vertical_fov, m.pan_min, m.pan_max,
                   m.tilt_min, m.tilt_max, m.zoom_min, m.zoom_max}) {
    if (!std::isfinite(v)) return "a pose, field of view or limit is not finite";
  }
  if (m.pan_min > m.pan_max || m.tilt_min > m.tilt_max || m.zoom_min > m.zoom_max) {
    return "a limit's minimum exceeds its maximum";
  }
  return {};
}

template <>
std::string validate(const lookout_msgs::msg::CameraFrameInfo& m) {
  if (auto ptz = validate(m.ptz); !ptz.empty()) return "ptz: " + ptz;
  for (double v : {m.base_pose.x, m.base_pose.y, m.base_pose.theta, m.camera_height}) {
    if (!std::isfinite(v)) return "the base pose or camera height is not finite";
  }
  return {};
}

template <>
std::string validate(const octomap_msgs::msg::Octomap& m) {
  if (!std::isfinite(m.resolution) || m.resolution <= 0) return "resolution must be positive";
  if (m.id.empty()) return "id (the tree's type) is empty";
  return {};
}

}  // namespace lookout::idl
