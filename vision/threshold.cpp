#include "vision/threshold.hpp"

#include <algorithm>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace lookout::vision {
namespace {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

}  // namespace

ThresholdEstimate automatic_threshold(const RfchModel& model, const cv::Mat& object,
                                      const std::vector<cv::Mat>& backgrounds,
                                      const VisionOptions& options) {
  if (object.empty()) throw std::invalid_argument("threshold: empty training image");
  const ThresholdOptions& t = options.threshold;
  std::vector<double> positives, negatives;
  for (double s : t.positive_scales) {
    cv::Mat scaled;
    cv::resize(object, scaled, cv::Size(), s, s, s < 1.0 ? cv::INTER_AREA : cv::INTER_LINEAR);
    if (scaled.cols < options.vote_cell_px || scaled.rows < options.vote_cell_px) continue;
    const VoteMatrix vm = compute_vote_matrix(scaled, model, options);
    for (int r = 0; r < vm.rows(); ++r) {
      for (int c = 0; c < vm.cols(); ++c) {
        if (vm.cell_rect(r, c).area() == options.vote_cell_px * options.vote_cell_px) {
          positives.push_back(vm.at(r, c));
        }
      }
    }
  }
  if (positives.empty()) {
    throw std::invalid_argument("threshold: training object smaller than one vote cell");
  }
  for (const cv::Mat& bg : backgrounds) {
    if (bg.empty()) throw std::invalid_argument("threshold: empty background image");
    cv::Mat resized;
    cv::resize(bg, resized, cv::Size(options.image_width_px, options.image_height_px), 0, 0,
               cv::INTER_AREA);
    const VoteMatrix vm = compute_vote_matrix(resized, model, options);
    for (int r = 0; r < vm.rows(); ++r) {
      for (int c = 0; c < vm.cols(); ++c) negatives.push_back(vm.at(r, c));
    }
  }
  ThresholdEstimate out;
  out.positive_cells = static_cast<int>(positives.size());
  out.negative_cells = static_cast<int>(negatives.size());
  out.positive_quantile = quantile(positives, t.positive_quantile);
  if (negatives.empty()) {
    out.threshold = (1.0 - t.blend) * out.positive_quantile;
    return out;
  }
  out.negative_quantile = quantile(negatives, t.negative_quantile);
  out.threshold =
      out.positive_quantile > out.negative_quantile
          ? out.negative_quantile + t.blend * (out.positive_quantile - out.negative_quantile)
          : out.positive_quantile;
  return out;
}

}  // namespace lookout::vision
