#include "vision/distance.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <stdexcept>

#include <opencv2/calib3d.hpp>

#include "common/camera.hpp"

namespace lookout::vision {

double distance_from_apparent_width(double width_m, double apparent_width_px, int image_width_px,
                                    double hfov_rad) {
  if (!(apparent_width_px > 0.0) || !(width_m > 0.0) || image_width_px <= 0 || !(hfov_rad > 0.0)) {
    throw std::invalid_argument("distance: widths and field of view must be positive");
  }
  // Similar triangles: the object spans apparent_width_px at the focal length in pixels.
  return width_m * pinhole::focal_length_px(image_width_px, hfov_rad) / apparent_width_px;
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

cv::Rect snap_box_to_labels(const VoteMatrix& votes, const cv::Rect& box, double min_fraction) {
  const cv::Mat& labels = votes.labels;
  if (labels.empty() || box.area() <= 0) return box;
  CV_Assert(labels.type() == CV_16S);
  const int s = votes.label_stride;
  // Lattice bounds [x0, x1) x [y0, y1) of the box.
  int x0 = std::min(labels.cols - 1, (box.x + s - 1) / s);
  int y0 = std::min(labels.rows - 1, (box.y + s - 1) / s);
  int x1 = std::max(x0 + 1, std::min(labels.cols, (box.x + box.width + s - 1) / s));
  int y1 = std::max(y0 + 1, std::min(labels.rows, (box.y + box.height + s - 1) / s));
  auto column = [&](int x) {
    int n = 0;
    for (int y = y0; y < y1; ++y) n += labels.at<int16_t>(y, x) >= 0;
    return n >= min_fraction * (y1 - y0);
  };
  auto row = [&](int y) {
    const auto* r = labels.ptr<int16_t>(y);
    int n = 0;
    for (int x = x0; x < x1; ++x) n += r[x] >= 0;
    return n >= min_fraction * (x1 - x0);
  };
  // Grow one lattice step at a time on every side that qualifies, until none does (a grown row
  // changes the columns' fractions and the other way round).
  for (bool grown = true; grown;) {
    const int before = (x1 - x0) + (y1 - y0);
    if (x0 > 0 && column(x0 - 1)) --x0;
    if (x1 < labels.cols && column(x1)) ++x1;
    if (y0 > 0 && row(y0 - 1)) --y0;
    if (y1 < labels.rows && row(y1)) ++y1;
    grown = (x1 - x0) + (y1 - y0) > before;
  }
  while (x1 - x0 > 1 && !column(x0)) ++x0;
  while (x1 - x0 > 1 && !column(x1 - 1)) --x1;
  while (y1 - y0 > 1 && !row(y0)) ++y0;
  while (y1 - y0 > 1 && !row(y1 - 1)) --y1;
  return cv::Rect(x0 * s, y0 * s, (x1 - x0) * s, (y1 - y0) * s) &
         cv::Rect(0, 0, votes.image_size.width, votes.image_size.height);
}

std::optional<double> vote_mass_width(const VoteMatrix& votes, const std::vector<cv::Point>& cells,
                                      double peak, double aspect, int max_cells,
                                      double background_quantile, double full_cell_vote) {
  if (cells.empty() || !(aspect > 0.0)) return std::nullopt;
  int c0 = cells.front().x, c1 = c0, r0 = cells.front().y, r1 = r0;
  for (const cv::Point& c : cells) {
    c0 = std::min(c0, c.x), c1 = std::max(c1, c.x), r0 = std::min(r0, c.y), r1 = std::max(r1, c.y);
  }
  // The background's level: a quantile of the frame's votes (most cells are not the object).
  std::vector<float> all(votes.votes.begin<float>(), votes.votes.end<float>());
  const size_t k = std::min(all.size() - 1, static_cast<size_t>(background_quantile * all.size()));
  std::nth_element(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(k), all.end());
  const double background = all[k];
  if (!(peak > background)) return std::nullopt;
  // A cell partly on the object votes about in proportion to the part (rejected background pixels
  // add nothing), so its share of a wholly covered cell's vote above the background is its covered
  // fraction; the peak's cell is taken as wholly covered unless it votes under full_cell_vote.
  const double full = std::max(peak, full_cell_vote);
  auto covered_px = [&](int r, int c) {
    if (r < 0 || c < 0 || r >= votes.rows() || c >= votes.cols()) return 0.0;
    const double f = std::clamp((votes.at(r, c) - background) / (full - background), 0.0, 1.0);
    return f * votes.cell_rect(r, c).area();
  };
  if (full > peak) {
    // An object under one cell lies within 2 x 2 cells, and the ring beyond adds only background
    // (the office's cells around a far cup vote half as much as it).
    const cv::Point p = cells.front();
    double block = 0.0;
    for (int r = p.y - 1; r <= p.y; ++r) {
      for (int c = p.x - 1; c <= p.x; ++c) {
        block = std::max(block, covered_px(r, c) + covered_px(r, c + 1) + covered_px(r + 1, c) +
                                    covered_px(r + 1, c + 1));
      }
    }
    if (block > 0.0 && block < votes.cell_px * votes.cell_px) return std::sqrt(block * aspect);
  }
  if (c1 - c0 + 1 > max_cells || r1 - r0 + 1 > max_cells) return std::nullopt;
  double area = 0.0;
  for (int r = r0 - 1; r <= r1 + 1; ++r) {
    for (int c = c0 - 1; c <= c1 + 1; ++c) area += covered_px(r, c);
  }
  if (!(area > 0.0)) return std::nullopt;
  return std::sqrt(area * aspect);
}

DistanceEstimate estimate_distance_from_votes(const VoteMatrix& votes, const Hypothesis& strongest,
                                              double threshold, double width_m, double height_m,
                                              double hfov_rad, const VisionOptions& options) {
  const double label_fraction = options.distance_label_fraction;
  const auto cells = associated_cells(
      votes, strongest, std::max(threshold, options.association_peak_fraction * strongest.score),
      options.association_tolerance);
  DistanceEstimate d;
  d.method = DistanceEstimate::Method::VoteMatrix;
  d.quality = DistanceEstimate::Quality::Rough;
  d.bounding_box_px = cells_bounding_box(votes, cells);
  if (label_fraction > 0.0) {
    d.bounding_box_px = snap_box_to_labels(votes, d.bounding_box_px, label_fraction);
    if (options.distance_label_region_margin_cells >= 0) {
      // Labelled background (the office table, labelled by the cup's orange) can run across the
      // frame; the object is where the votes are.
      const auto region =
          associated_cells(votes, strongest, threshold, std::numeric_limits<double>::infinity());
      const int g = options.distance_label_region_margin_cells * votes.cell_px;
      cv::Rect near = cells_bounding_box(votes, region);
      near = cv::Rect(near.x - g, near.y - g, near.width + 2 * g, near.height + 2 * g) &
             cv::Rect(0, 0, votes.image_size.width, votes.image_size.height);
      d.bounding_box_px &= near;
    }
  }
  d.apparent_width_px = d.bounding_box_px.width;
  // A snapped box that grew along labelled background (a table edge, a wall of the object's
  // colour) grows in one direction: the side that fits the object's aspect less gives the width.
  if (label_fraction > 0.0 && height_m > 0.0) {
    d.apparent_width_px =
        std::min<double>(d.apparent_width_px, d.bounding_box_px.height * width_m / height_m);
  }
  const int max_box_cells = options.distance_vote_mass_max_box_cells;
  const bool small_box = max_box_cells <= 0 || d.apparent_width_px <= max_box_cells * votes.cell_px;
  if (options.distance_vote_mass_cells > 0 && height_m > 0.0 && small_box) {
    if (const auto w = vote_mass_width(votes, cells, strongest.score, width_m / height_m,
                                       options.distance_vote_mass_cells,
                                       options.distance_vote_mass_background_quantile,
                                       options.distance_vote_mass_full_cell_vote)) {
      d.apparent_width_px = *w;
    }
  }
  d.distance_m =
      distance_from_apparent_width(width_m, d.apparent_width_px, votes.image_size.width, hfov_rad);
  return d;
}

std::optional<DistanceEstimate> estimate_distance_from_sift(const std::vector<SiftMatch>& matches,
                                                            double width_m, int training_width_px,
                                                            int image_width_px, double hfov_rad,
                                                            const VisionOptions& options) {
  if (training_width_px <= 0) throw std::invalid_argument("distance: training width must be > 0");
  std::vector<SiftMatch> inliers;
  if (options.sift_distance_inliers && matches.size() >= 4) {
    std::vector<cv::Point2f> src, dst;
    for (const auto& m : matches) {
      src.push_back(m.training_point);
      dst.push_back(m.image_point);
    }
    std::vector<uint8_t> keep;
    if (!cv::findHomography(src, dst, cv::RANSAC, options.ransac_reprojection_px, keep).empty()) {
      for (size_t i = 0; i < matches.size(); ++i) {
        if (keep[i]) inliers.push_back(matches[i]);
      }
    }
  }
  const std::vector<SiftMatch>& used = options.sift_distance_inliers ? inliers : matches;
  const int n = static_cast<int>(used.size());
  if (n < options.sift_rough_matches) return std::nullopt;
  std::vector<double> distances;
  distances.reserve(n);
  for (const SiftMatch& m : used) {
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
