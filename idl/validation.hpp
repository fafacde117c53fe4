// Validation of samples that arrive from outside the process: a sample that breaks a type's
// invariants (an Image whose data is not step x height bytes, an unknown encoding, an
// OccupancyGrid of the wrong size...) is dropped before any callback sees it.
#pragma once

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

// Bytes per pixel of a sensor_msgs/Image encoding; 0 when the encoding is unknown.
int bytes_per_pixel(const std::string& encoding);

}  // namespace lookout::idl
