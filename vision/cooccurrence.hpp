// Cooccurrence (rfch_notes.md, step 3): for a region of a label image, every pair of labelled
// pixels within a radius of each other, counted in a symmetric K x K histogram of label pairs
// (one distance bin).
#pragma once

#include <utility>
#include <vector>

#include <opencv2/core.hpp>

namespace lookout::vision {

// Cooccurrence histogram over label pairs (a <= b): the upper triangle of the symmetric K x K
// matrix, index tri_index(a, b, K).
using CooccurrenceHistogram = std::vector<double>;
inline int tri_index(int a, int b, int k) {
  if (a > b) std::swap(a, b);
  return a * k - a * (a - 1) / 2 + (b - a);
}
inline int tri_size(int k) {
  return k * (k + 1) / 2;
}

// Pairs (p, q), p labelled inside `region`, q labelled anywhere in the label image, q != p, within
// `radius_px` label steps (Chebyshev distance; on a lattice of stride s the model's radius is
// radius_px / s steps, RfchModel::lattice_radius). Each pair inside the region is thus counted
// from both ends, the same way for training and detection.
CooccurrenceHistogram cooccurrence_histogram(const cv::Mat& labels, const cv::Rect& region,
                                             int clusters, int radius_px);

// The same over the whole label image: what a training image, a background or a frame shows.
CooccurrenceHistogram cooccurrence_histogram(const cv::Mat& labels, int clusters, int radius_px);

}  // namespace lookout::vision
