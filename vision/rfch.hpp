// Receptive field cooccurrence histograms (RFCH, rfch_notes.md) and the per-object vote matrix
// and hypotheses of paper section 3.2: receptive-field descriptors, k-means labelling with
// rejection, cooccurrence counting within a radius, normalized histogram intersection, and an
// efficient vote matrix (per-label box sums, one pass per label) with a naive reference.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/options.hpp"

namespace lookout::vision {

// Receptive-field descriptors on the labelling lattice: every `stride`-th pixel in x and y of an
// image of `size` pixels (stride 1: every pixel). `descriptors` has one row per lattice pixel
// (row-major lattice order) and one CV_32F column per response.
struct ReceptiveFields {
  cv::Size size;  // of the image, pixels
  int stride = 1;
  cv::Mat descriptors;
};

// Lattice of an image labelled on every `stride`-th pixel: ceil(size / stride) in each direction.
cv::Size lattice_size(cv::Size image_size, int stride);

// Number of responses per pixel for these options.
int descriptor_length(const ReceptiveFieldOptions& fields);

// Accepts 8-bit grey (1 channel), BGR (3) or BGRA (4) images. The filters run on the whole image;
// only the lattice of `stride` keeps descriptors. Throws std::invalid_argument on an empty image,
// another type or a stride below 1.
ReceptiveFields compute_receptive_fields(const cv::Mat& image, const ReceptiveFieldOptions& fields,
                                         int stride = 1);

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

// What is learned from one training image of an object.
struct RfchModel {
  ReceptiveFieldOptions fields;
  int radius_px = 10;               // in image pixels, whatever the stride
  int label_stride = 1;             // labels and pairs on every label_stride-th pixel (RfchOptions)
  cv::Mat centres;                  // K x D, CV_32F
  float rejection_distance = 0.0f;  // pixels farther from every centre are unlabelled
  CooccurrenceHistogram histogram;  // training pairs per labelled lattice pixel (density)
  // With RfchOptions::best_training_scale: `histogram` is the first training scale's density and
  // these are the other scales'; a region scores the best of its intersections with them all.
  std::vector<CooccurrenceHistogram> scale_histograms;
  double scale_mass_tolerance = 0.0;  // against scale_histograms; 0: none (RfchOptions)
  // With RfchOptions::background_weight: one weight per bin for `histogram`, then one vector per
  // scale histogram, learned by learn_background_weights; empty: every bin weighs 1.
  std::vector<CooccurrenceHistogram> bin_weights;
  // RfchOptions::frame_background_weight: vote matrices lower the bin weights further by the
  // frame's own pairs; 0: none.
  double frame_background_weight = 0.0;
  bool normalize_by_smaller_mass = false;  // see RfchOptions
  int clusters() const { return centres.rows; }
};

// Whether learn_rfch_model learns a training scale for an object region of `region` pixels: one
// that leaves it under 2 x 2 pixels has nothing to learn.
bool training_scale_learned(cv::Size region, double scale);

// Learns centres, rejection distance and the training histogram from the pixels of `roi` (the
// object). Throws std::invalid_argument on an empty image or ROI outside the image.
RfchModel learn_rfch_model(const cv::Mat& image, const cv::Rect& roi, const RfchOptions& options);

// Beyond the notes: weighs each bin of every training density by how much more often the object
// than background shows its pairs, w = e / (e + weight * b), with e the training density and b the
// pairs per lattice pixel of the background images (each resized to `image_size`), which must not
// contain the object. Bins that background shows as often as the object then count less in the
// intersection. Throws std::invalid_argument on an empty background image.
void learn_background_weights(RfchModel& model, const std::vector<cv::Mat>& backgrounds,
                              double weight, cv::Size image_size);

// Labels (CV_16S, -1 = rejected) by nearest centre (AVX2 when the CPU has it) on the model's
// lattice: one label per lattice pixel, lattice_size(fields.size, model.label_stride). Fields
// computed with stride 1 are sampled on the lattice; another stride that differs from the model's
// throws std::invalid_argument.
cv::Mat label_pixels(const ReceptiveFields& fields, const RfchModel& model);
// The same without AVX2 intrinsics; identical labels (for tests and benchmarks).
cv::Mat label_pixels_portable(const ReceptiveFields& fields, const RfchModel& model);

// Pairs (p, q), p labelled inside `region`, q labelled anywhere in the label image, q != p, within
// `radius_px` label steps (Chebyshev distance; on a lattice of stride s the model's radius is
// radius_px / s steps). Each pair inside the region is thus counted from both ends, the same way
// for training and detection.
CooccurrenceHistogram cooccurrence_histogram(const cv::Mat& labels, const cv::Rect& region,
                                             int clusters, int radius_px);

// Normalized intersection with the training histogram scaled to `region_pixels` pixels of object:
// sum min(h, e) / sum e, so a region that is all object with the training statistics scores 1 and
// rejected (background) pixels lower the score. The best over the model's scale histograms, each
// divided by max(sum e, sum h / scale_mass_tolerance) when the model has a tolerance. With bin
// weights w: sum w min(h, e) / sum w e, times the unweighted sum e over that divisor.
double normalized_intersection(const CooccurrenceHistogram& region, int region_pixels,
                               const RfchModel& model);

// Similarity of a whole image (the recognition step's sanity check, paper 3.5).
double image_similarity(const cv::Mat& image, const RfchModel& model);

// The vote matrix of one object over an image (paper Figure 4).
struct VoteMatrix {
  int cell_px = 15;
  cv::Size image_size;
  cv::Mat votes;   // rows x cols of cells, CV_32F similarities in [0, 1]
  cv::Mat labels;  // the labels the votes came from (CV_16S, on the lattice of label_stride)
  int label_stride = 1;
  int window_cells = 1;  // a cell's region: a square of this many cells centred on it
  // The pairs of the whole label image (the sum of the cells' histograms; empty when the matrix
  // was not computed from labels), for frame weights (frame_weighted_vote).
  CooccurrenceHistogram frame_pairs;
  int rows() const { return votes.rows; }
  int cols() const { return votes.cols; }
  float at(int row, int col) const { return votes.at<float>(row, col); }
  cv::Rect cell_rect(int row, int col) const;  // clipped to the image
  cv::Point2d cell_centre(int row, int col) const;
};

// Efficient: incremental label histograms slid along each lattice row, accumulated into per-cell
// histograms, then summed over the window of cells with a summed-area table over the cell grid.
// `labels` are on the model's lattice; `image_size` (pixels) defaults to the lattice size times
// the stride. Cells are in image pixels; a lattice pixel belongs to the cell of its image pixel.
// With the model's frame_background_weight, every region is scored with the bin weights lowered
// by the pairs of the whole label image (RfchOptions::frame_background_weight).
VoteMatrix compute_vote_matrix(const cv::Mat& labels, const RfchModel& model, int cell_px,
                               int window_cells, cv::Size image_size = {});
VoteMatrix compute_vote_matrix(const ReceptiveFields& fields, const RfchModel& model,
                               const VisionOptions& options);
VoteMatrix compute_vote_matrix(const cv::Mat& image, const RfchModel& model,
                               const VisionOptions& options);
// Reference: a fresh histogram per cell by visiting every neighbour of every pixel.
VoteMatrix compute_vote_matrix_naive(const cv::Mat& labels, const RfchModel& model, int cell_px,
                                     int window_cells, cv::Size image_size = {});

// A vote cell above the object's threshold that beats its 8 neighbours (paper 3.2), and reaches
// `strongest_fraction` of the strongest such cell (VisionOptions::hypothesis_strongest_fraction).
struct Hypothesis {
  int row = 0;
  int col = 0;
  float score = 0.0f;
  cv::Point2d image_point;  // centre of the cell, pixels
};

// Sorted by decreasing score. Ties between neighbours go to the earlier cell in raster order.
std::vector<Hypothesis> find_hypotheses(const VoteMatrix& votes, double threshold,
                                        double strongest_fraction = 0.0);

// The vote of one cell's region scored with the bin weights lowered by the frame's own pairs at
// `frame_weight` (as RfchOptions::frame_background_weight does for a whole matrix, whatever the
// model's). Needs the matrix's labels and frame pairs; throws std::invalid_argument without them.
double frame_weighted_vote(const VoteMatrix& votes, const RfchModel& model, int row, int col,
                           double frame_weight);

// The hypotheses of one object as the search and the tools take them: find_hypotheses with the
// options' strongest fraction, and, with VisionOptions::hypothesis_frame_weight, without the
// hypotheses whose frame-weighted votes stay under that fraction of the largest such vote among
// them. The strongest hypothesis is always kept.
std::vector<Hypothesis> object_hypotheses(const VoteMatrix& votes, const RfchModel& model,
                                          double threshold, const VisionOptions& options);

}  // namespace lookout::vision
