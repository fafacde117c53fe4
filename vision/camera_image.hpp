// The images the vision library takes from a camera or a file: 8-bit grey (1 channel), BGR (3)
// or BGRA (4), checked and converted in one place for the receptive fields and SIFT.
#pragma once

#include <string>

#include <opencv2/core.hpp>

namespace lookout::vision {

// `image` with `channels` channels (1: grey, 3: BGR), without a copy when it has them already.
// Throws std::invalid_argument, the message starting with `who`, on an empty image or one that
// is not 8-bit with 1, 3 or 4 channels.
cv::Mat camera_image_as(const cv::Mat& image, int channels, const std::string& who);

}  // namespace lookout::vision
