#include "vision/distance.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <stdexcept>

namespace lookout::vision {

double distance_from_apparent_width(double width_m, double apparent_width_px, int image_width_px,
                                    double hfov_rad) {
  if (!(apparent_width_px > 0.0) || !(width_m > 0.0) || image_width_px <= 0 || !(hfov_rad > 0.0)) {
    throw std::invalid_argument("distance: widths and field of view must be positive");
  }
  return width_m * (image_width_px / (2.0 * apparent_width_px)) / std::tan(hfov_rad / 2.0);
}

std::vector<cv::Point> associated_cells(const VoteMatrix& votes, const Hypothesis& hypothesis,
                                        double threshold, double tolerance) {
  std::vector<cv::Point> out;
  if (hypothesis.row < 0 || hypothesis.col < 0 || hypothesis.row >= votes.rows() ||
      hypothesis.col >= votes.cols()) {
    throw std::invalid_argument("distance: hypothesis outside the vote matrix");
  }
  cv::Mat seen = cv::Mat::zeros(votes.rows(), votes.cols(), CV_8U);
  const float slack = static_cast<float>(tolerance) * votes.at(hypothesis.row, hypothesis.col);
  std::deque<cv::Point> queue{{hypothesis.col, hypothesis.row}};
  seen.at<uint8_t>(hypothesis.row, hypothesis.col) = 1;
  while (!queue.empty()) {
    const cv::Point p = queue.front();
    queue.pop_front();
    out.push_back(p);
    const float v = votes.at(p.y, p.x);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const cv::Point q(p.x + dx, p.y + dy);
        if (q.x < 0 || q.y < 0 || q.x >= votes.cols() || q.y >= votes.rows()) continue;
        if (seen.at<uint8_t>(q.y, q.x)) continue;
        const float w = votes.at(q.y, q.x);
        if (w <= threshold || w > v + slack) continue;
        seen.at<uint8_t>(q.y, q.x) = 1;
        queue.push_back(q);
      }
    }
  }
  return out;
}

cv::Rect cells_bounding_box(const VoteMatrix& votes, const std::vector<cv::Point>& cells) {
  cv::Rect box;
  for (const cv::Point& c : cells) box |= votes.cell_rect(c.y, c.x);
  return box;
}

DistanceEstimate estimate_distance_from_votes(const VoteMatrix& votes, const Hypothesis& strongest,
                                              double threshold, double width_m, double hfov_rad,
                                              double tolerance) {
  const auto cells = associated_cells(votes, strongest, threshold, tolerance);
  DistanceEstimate d;
  d.method = DistanceEstimate::Method::VoteMatrix;
  d.quality = DistanceEstimate::Quality::Rough;
  d.bounding_box_px = cells_bounding_box(votes, cells);
  d.apparent_width_px = d.bounding_box_px.width;
  d.distance_m =
      distance_from_apparent_width(width_m, d.apparent_width_px, votes.image_size.width, hfov_rad);
  return d;
}

std::optional<DistanceEstimate> estimate_distance_from_sift(const std::vector<SiftMatch>& matches,
                                                            double width_m, int training_width_px,
                                                            int image_width_px, double hfov_rad,
                                                            const VisionOptions& options) {
  const int n = static_cast<int>(matches.size());
  if (n < options.sift_rough_matches) return std::nullopt;
  if (training_width_px <= 0) throw std::invalid_argument("distance: training width must be > 0");
  std::vector<double> distances;
  distances.reserve(n);
  for (const SiftMatch& m : matches) {
    if (m.training_scale <= 0.0f || m.image_scale <= 0.0f) continue;
    const double w = training_width_px * static_cast<double>(m.image_scale) / m.training_scale;
    distances.push_back(distance_from_apparent_width(width_m, w, image_width_px, hfov_rad));
  }
  if (static_cast<int>(distances.size()) < options.sift_rough_matches) return std::nullopt;
  std::sort(distances.begin(), distances.end());
  const size_t k = distances.size();
  DistanceEstimate d;
  d.method = DistanceEstimate::Method::Sift;
  d.matches = static_cast<int>(k);
  d.quality = d.matches >= options.sift_adequate_matches ? DistanceEstimate::Quality::Adequate
                                                         : DistanceEstimate::Quality::Rough;
  d.distance_m = k % 2 == 1 ? distances[k / 2] : 0.5 * (distances[k / 2 - 1] + distances[k / 2]);
  d.apparent_width_px = width_m * image_width_px / (2.0 * d.distance_m * std::tan(hfov_rad / 2.0));
  return d;
}

}  // namespace lookout::vision
