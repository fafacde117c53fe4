// Validation of samples that arrive from outside the process: a sample that breaks a type's
// invariants (an Image whose data is not step x height bytes, an unknown encoding, an
// OccupancyGrid of the wrong size...) is dropped before any callback sees it.
#pragma once

#include <cstddef>
#include <string>

#include "msg/all_types.hpp"

namespace lookout::idl {

// Returns an empty string when the message is valid, otherwise what is wrong with it.
template <class T>
std::string validate(const T&) {
  return {};
}

template <>
std::string validate(const sensor_msgs::msg::Image& m);
template <>
std::string validate(const sensor_msgs::msg::CameraInfo& m);
template <>
std::string validate(const sensor_msgs::msg::LaserScan& m);
template <>
std::string validate(const nav_msgs::msg::OccupancyGrid& m);
template <>
std::string validate(const lookout_msgs::msg::NavGraph& m);
template <>
std::string validate(const lookout_msgs::msg::PtzCommand& m);
template <>
std::string validate(const lookout_msgs::msg::PtzState& m);
template <>
std::string validate(const lookout_msgs::msg::CameraFrameInfo& m);
template <>
std::string validate(const octomap_msgs::msg::Octomap& m);

// The largest serialized (CDR) sample a subscription takes from another process unless told
// otherwise (SubscriptionOptions::max_sample_bytes): larger ones are refused before they are
// deserialized. It bounds every sequence of the type too. Images: 64 MiB, above a 4K rgb16 frame
// (50 MB); maps (occupancy grids, OctoMaps): 64 MiB, an 8192 x 8192 grid; everything else: 8 MiB,
// far above any plan, graph or scan the search makes.
inline constexpr std::size_t kMiB = std::size_t{1} << 20;
template <class T>
constexpr std::size_t default_max_sample_bytes() {
  return 8 * kMiB;
}
template <>
constexpr std::size_t default_max_sample_bytes<sensor_msgs::msg::Image>() {
  return 64 * kMiB;
}
template <>
constexpr std::size_t default_max_sample_bytes<nav_msgs::msg::OccupancyGrid>() {
  return 64 * kMiB;
}
template <>
constexpr std::size_t default_max_sample_bytes<octomap_msgs::msg::Octomap>() {
  return 64 * kMiB;
}

// Bytes per pixel of a sensor_msgs/Image encoding; 0 when the encoding is unknown.
int bytes_per_pixel(const std::string& encoding);

}  // namespace lookout::idl
