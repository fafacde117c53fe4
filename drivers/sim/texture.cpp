#include "drivers/sim/texture.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lookout::sim {

std::shared_ptr<const Texture> Texture::from_image(const cv::Mat& bgr) {
  if (bgr.empty() || bgr.type() != CV_8UC3) {
    throw std::invalid_argument("Texture::from_image needs a non-empty 8-bit 3-channel image");
  }
  std::shared_ptr<Texture> t(new Texture());
  t->levels_.push_back(bgr.clone());
  while (t->levels_.back().cols > 1 || t->levels_.back().rows > 1) {
    const cv::Mat& prev = t->levels_.back();
    cv::Mat next;
    // INTER_AREA averages each 2x2 block: a box-filtered pyramid.
    cv::resize(prev, next, cv::Size(std::max(1, prev.cols / 2), std::max(1, prev.rows / 2)), 0, 0,
               cv::INTER_AREA);
    t->levels_.push_back(next);
  }
  const cv::Scalar mean = cv::mean(bgr);
  t->average_ = cv::Vec3f(static_cast<float>(mean[0]), static_cast<float>(mean[1]),
                          static_cast<float>(mean[2]));
  return t;
}

std::shared_ptr<const Texture> Texture::solid(Color color) {
  cv::Mat pixel(1, 1, CV_8UC3, cv::Scalar(color.b, color.g, color.r));
  return from_image(pixel);
}

void Texture::sample(float u, float v, float texels_per_pixel, float out_bgr[3]) const {
  int level = 0;
  if (texels_per_pixel > 1.0f) {
    level = std::min(static_cast<int>(levels_.size()) - 1,
                     static_cast<int>(std::log2(texels_per_pixel) + 0.5f));
  }
  const cv::Mat& img = levels_[static_cast<std::size_t>(level)];
  const float x = std::clamp(u, 0.0f, 1.0f) * static_cast<float>(img.cols) - 0.5f;
  const float y = std::clamp(v, 0.0f, 1.0f) * static_cast<float>(img.rows) - 0.5f;
  const int x0 = std::clamp(static_cast<int>(std::floor(x)), 0, img.cols - 1);
  const int y0 = std::clamp(static_cast<int>(std::floor(y)), 0, img.rows - 1);
  const int x1 = std::min(x0 + 1, img.cols - 1);
  const int y1 = std::min(y0 + 1, img.rows - 1);
  const float fx = std::clamp(x - static_cast<float>(x0), 0.0f, 1.0f);
  const float fy = std::clamp(y - static_cast<float>(y0), 0.0f, 1.0f);
  const auto* r0 = img.ptr<std::uint8_t>(y0);
  const auto* r1 = img.ptr<std::uint8_t>(y1);
  for (int c = 0; c < 3; ++c) {
    const float top = r0[x0 * 3 + c] + (r0[x1 * 3 + c] - r0[x0 * 3 + c]) * fx;
    const float bottom = r1[x0 * 3 + c] + (r1[x1 * 3 + c] - r1[x0 * 3 + c]) * fx;
    out_bgr[c] = top + (bottom - top) * fy;
  }
}

}  // namespace lookout::sim
