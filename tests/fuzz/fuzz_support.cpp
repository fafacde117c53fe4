#include "tests/fuzz/fuzz_support.hpp"

#include <opencv2/imgcodecs.hpp>

namespace lookout::fuzz {

std::filesystem::path write_fuzz_image(const std::filesystem::path& dir) {
  const auto path = dir / "fuzz.png";
  cv::Mat img(16, 16, CV_8UC3);
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      img.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>(x * 16), static_cast<uchar>(y * 16),
                                          static_cast<uchar>((x ^ y) * 16));
    }
  }
  cv::imwrite(path.string(), img);
  return path;
}

}  // namespace lookout::fuzz
