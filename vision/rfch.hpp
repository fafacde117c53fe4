// Receptive field cooccurrence histograms (RFCH, rfch_notes.md) and the per-object vote matrix
// and hypotheses of paper section 3.2: receptive-field descriptors, k-means labelling with
// rejection, cooccurrence counting within a radius, normalized histogram intersection, and an
// efficient vote matrix (per-label box sums, one pass per label) with a naive reference.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "vision/cooccurrence.hpp"
#include "vision/histogram_intersection.hpp"
#include "vision/options.hpp"
#include "vision/receptive_fields.hpp"
#include "vision/rfch_labelling.hpp"
#include "vision/rfch_model.hpp"
#include "vision/rfch_training.hpp"

namespace lookout::vision {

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
