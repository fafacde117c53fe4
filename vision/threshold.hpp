// The automatic, object-specific detection threshold (beyond the paper: its 5.1 asks for one).
//
// Method: positives are the vote cells lying wholly inside the training object, computed on the
// training crop rescaled by each of ThresholdOptions::positive_scales (the object seen nearer
// and farther); negatives are every vote cell of the background images (resized to the camera's
// image size), which must not contain the object. With P the positive_quantile of the positive
// cells and N the negative_quantile of the negative cells:
//   threshold = N + blend * (P - N)  when P > N (a cut between them, nearer the negatives so that
//                                     true hypotheses are rarely neglected),
//   threshold = P                    otherwise (the object does not separate; stay sensitive),
//   threshold = (1 - blend) * P      when there are no background images.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "vision/options.hpp"
#include "vision/rfch.hpp"

namespace lookout::vision {

struct ThresholdEstimate {
  double threshold = 0.0;
  double positive_quantile = 0.0;  // P
  double negative_quantile = 0.0;  // N (0 without backgrounds)
  int positive_cells = 0;
  int negative_cells = 0;
};

// `object` is the training crop (the region of interest only).
ThresholdEstimate automatic_threshold(const RfchModel& model, const cv::Mat& object,
                                      const std::vector<cv::Mat>& backgrounds,
                                      const VisionOptions& options);

}  // namespace lookout::vision
