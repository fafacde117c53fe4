// What RFCH learns from one training image of an object (rfch_notes.md, steps 2 to 4): the
// receptive fields it was described with, the k-means centres that label pixels, and the
// training densities (cooccurrence pairs per labelled lattice pixel) regions are scored against.
#pragma once

#include <cstddef>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/cooccurrence.hpp"
#include "vision/options.hpp"

namespace lookout::vision {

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
  std::vector<double> training_gains{1.0};  // the brightness gains learned (RfchOptions)
  bool normalize_by_smaller_mass = false;   // see RfchOptions
  int clusters() const { return centres.rows; }
  // The cooccurrence radius in label steps (pairs are counted on the lattice).
  int lattice_radius() const { return radius_px / label_stride; }
  // The training densities, in the order of bin_weights: `histogram`, then the scale histograms.
  size_t densities() const { return scale_histograms.size() + 1; }
  const CooccurrenceHistogram& density(size_t s) const {
    return s == 0 ? histogram : scale_histograms[s - 1];
  }
};

}  // namespace lookout::vision
