// The vote matrix (paper 3.2, Figure 4; rfch_notes.md, step 5): the image divided into cells of
// 15 x 15 pixels, each voting with the similarity of its neighbourhood's cooccurrence histogram
// to the object's training densities (histogram_intersection.hpp). Efficient (per-cell counts
// from histograms slid along the lattice rows) with a naive reference that counts every region
// afresh.
#pragma once

#include <opencv2/core.hpp>

#include "vision/cooccurrence.hpp"
#include "vision/options.hpp"
#include "vision/receptive_fields.hpp"
#include "vision/rfch_model.hpp"

namespace lookout::vision {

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

// The vote of one cell's region scored with the bin weights lowered by the frame's own pairs at
// `frame_weight` (as RfchOptions::frame_background_weight does for a whole matrix, whatever the
// model's). Needs the matrix's labels and frame pairs; throws std::invalid_argument without them.
double frame_weighted_vote(const VoteMatrix& votes, const RfchModel& model, int row, int col,
                           double frame_weight);

// Similarity of a whole image (the recognition step's sanity check, paper 3.5): the image as one
// vote cell, scored with the model's background weights alone (the image is a zoomed view the
// object fills, not a frame whose own pairs are background).
double image_similarity(const cv::Mat& image, const RfchModel& model);

}  // namespace lookout::vision
