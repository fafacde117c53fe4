// SIFT features (OpenCV's cv::SIFT) and their matching with Lowe's ratio test, shared by
// recognition (paper 3.5) and SIFT distance estimation (paper 3.3.2).
#pragma once

#include <vector>

#include <opencv2/core.hpp>

namespace lookout::vision {

struct SiftFeatures {
  std::vector<cv::KeyPoint> keypoints;  // size = diameter of the key's neighbourhood (its scale)
  cv::Mat descriptors;                  // CV_32F, one row per key point
  size_t size() const { return keypoints.size(); }
};

// Throws std::invalid_argument on an empty image or one that is not 8-bit with 1, 3 or 4 channels.
// With `double_image` (Lowe's, and OpenCV's only choice) the scale space starts from the image
// doubled in size; without it from the image's own resolution (Lowe's first octave 0): a quarter
// of the pixels to blur and search, without the finest-scale keys.
SiftFeatures extract_sift(const cv::Mat& image, const cv::Mat& mask = cv::Mat(),
                          bool double_image = true);
// SIFT of the part of `image` inside `region` (clipped to the image), key points in image
// coordinates: the scale space is built for the region only, so a small region costs little.
SiftFeatures extract_sift_in(const cv::Mat& image, const cv::Rect& region,
                             bool double_image = true);

struct SiftMatch {
  cv::Point2f training_point;
  cv::Point2f image_point;
  float training_scale = 0.0f;  // S_tr
  float image_scale = 0.0f;     // S_real
  float descriptor_distance = 0.0f;
};

// Nearest training key for every image key, kept when it is closer than `ratio` times the second
// nearest; at most one match per training key (the closest).
std::vector<SiftMatch> match_sift(const SiftFeatures& training, const SiftFeatures& image,
                                  double ratio);

}  // namespace lookout::vision
