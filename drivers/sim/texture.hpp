// A texture for the simulator's renderer: a photograph (or a plain colour) with a mipmap pyramid,
// so that a large photo seen small is averaged instead of aliased.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <memory>
#include <vector>

namespace lookout::sim {

// An 8-bit colour as written in world files (red, green, blue).
struct Color {
  std::uint8_t r = 200;
  std::uint8_t g = 200;
  std::uint8_t b = 200;
};

class Texture {
 public:
  // `bgr` is an 8-bit, 3-channel OpenCV image (as cv::imread returns); it is copied.
  static std::shared_ptr<const Texture> from_image(const cv::Mat& bgr);
  static std::shared_ptr<const Texture> solid(Color color);

  int width() const { return levels_.front().cols; }
  int height() const { return levels_.front().rows; }
  // The full-resolution image (8-bit BGR): what a training image of this surface looks like.
  const cv::Mat& image() const { return levels_.front(); }
  // Mean colour, BGR in [0, 255].
  cv::Vec3f average_bgr() const { return average_; }

  // Bilinear sample at texture coordinates (u, v) in [0, 1] (u right, v down), from the mip level
  // that matches `texels_per_pixel` (how many level-0 texels one screen pixel covers).
  // Writes BGR in [0, 255].
  void sample(float u, float v, float texels_per_pixel, float out_bgr[3]) const;

 private:
  Texture() = default;
  std::vector<cv::Mat> levels_;  // CV_8UC3, level i is 2^-i of level 0
  cv::Vec3f average_{0, 0, 0};
};

}  // namespace lookout::sim
