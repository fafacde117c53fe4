// An OpenCV image into a sensor_msgs/Image, as every camera driver fills one: size, step and the
// pixel rows packed (a cv::Mat's rows may be padded or a view into a larger image).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

#include "msg/sensor_msgs.hpp"

namespace lookout::drivers {

inline void fill_image(const cv::Mat& pixels, const std::string& encoding,
                       sensor_msgs::msg::Image& image) {
  image.width = static_cast<uint32_t>(pixels.cols);
  image.height = static_cast<uint32_t>(pixels.rows);
  image.encoding = encoding;
  image.step = static_cast<uint32_t>(pixels.cols * pixels.elemSize());
  image.data.resize(static_cast<std::size_t>(image.step) * image.height);
  for (int r = 0; r < pixels.rows; ++r) {
    const uint8_t* src = pixels.ptr<uint8_t>(r);
    std::copy(src, src + image.step, image.data.data() + static_cast<std::size_t>(r) * image.step);
  }
}

}  // namespace lookout::drivers
