#include "vision/camera_image.hpp"

#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace lookout::vision {

cv::Mat camera_image_as(const cv::Mat& image, int channels, const std::string& who) {
  CV_Assert(channels == 1 || channels == 3);
  if (image.empty()) throw std::invalid_argument(who + ": empty image");
  if (image.depth() != CV_8U) {
    throw std::invalid_argument(who + ": image must be 8-bit, got depth " +
                                std::to_string(image.depth()));
  }
  const bool grey = channels == 1;
  cv::Mat out;
  switch (image.channels()) {
    case 1:
      if (grey) return image;
      cv::cvtColor(image, out, cv::COLOR_GRAY2BGR);
      return out;
    case 3:
      if (!grey) return image;
      cv::cvtColor(image, out, cv::COLOR_BGR2GRAY);
      return out;
    case 4:
      cv::cvtColor(image, out, grey ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGRA2BGR);
      return out;
    default:
      throw std::invalid_argument(who + ": image must have 1, 3 or 4 channels, got " +
                                  std::to_string(image.channels()));
  }
}

}  // namespace lookout::vision
