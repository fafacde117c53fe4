// Similarity (rfch_notes.md, step 4): the histogram intersection of a region's cooccurrence
// histogram h with the object's training densities, normalized so that a perfect match is 1.
// Every RFCH score is computed here, by one formula (intersection_similarity) from one kind of
// sums: the vote matrix's cells (efficient and naive, one cell or a window of cells), the
// frame-weighted votes of hypotheses, the whole-image sanity check and normalized_intersection.
// What varies between them is explicit: the bin weights (none, the model's background weights,
// those lowered by a frame's own pairs) and whether a region comes as a whole histogram or as its
// nonzero bins.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "vision/cooccurrence.hpp"
#include "vision/rfch_model.hpp"

namespace lookout::vision {

// What a region's score against one training density is computed from; e is the density (pairs
// per labelled lattice pixel) times the region's lattice pixels, w the bin weights (1 without).
struct IntersectionSums {
  double common = 0.0;         // sum w min(h, e): the pairs region and object have in common
  double weighted_mass = 0.0;  // sum w e
  double mass = 0.0;           // sum e: the pairs the object would show in the region
  double region_mass = 0.0;    // sum h
};

// One bin's share of IntersectionSums::common.
inline double common_pairs(double h, double e, double w) {
  return w * std::min(h, e);
}

// The score of a region against the model's density `density` (RfchModel::density):
// sum w min(h, e) / sum w e, times sum e over a divisor that is sum e itself, or, by the model's
// mass rules (unweighted, so that they compare pair counts), the smaller of sum e and sum h with
// normalize_by_smaller_mass, or against a density but the first with a scale_mass_tolerance t the
// larger of sum e and sum h / t (a region denser than a smaller scale expects is no better a
// match for it). 0 when the divisor or the weighted mass is 0.
double intersection_similarity(const IntersectionSums& sums, const RfchModel& model,
                               size_t density);

// Scores regions of one frame against one model: the best intersection_similarity over the
// model's densities, with the model's background weights (RfchModel::bin_weights), lowered by the
// frame's own pairs when a frame weight is given. Not copyable: it points into its own weights.
class RegionSimilarity {
 public:
  explicit RegionSimilarity(const RfchModel& model);
  // With `frame_weight` > 0 (RfchOptions::frame_background_weight, or the hypotheses' own), each
  // bin weight w (1 without background weights) is lowered to e / (e / w + mu f), f the frame's
  // pairs `frame_pairs` and mu = frame_weight / frame_lattice_pixels (Swain and Ballard's ratio
  // histogram); with 0, or a frame without pixels, the model's weights alone.
  RegionSimilarity(const RfchModel& model, const CooccurrenceHistogram& frame_pairs,
                   double frame_lattice_pixels, double frame_weight);
  RegionSimilarity(const RegionSimilarity&) = delete;
  RegionSimilarity& operator=(const RegionSimilarity&) = delete;

  // A region's whole histogram (every bin, in bin order) over `lattice_pixels` labelled-lattice
  // pixels. Count: double, int32_t or int64_t.
  template <typename Count>
  double operator()(const Count* histogram, double lattice_pixels) const;

  // A region given by its nonzero bins alone, as the one-cell vote matrix counts them: begin(),
  // add() for each nonzero bin, similarity(). The bins that are not added add nothing to the
  // intersection, so the masses come from the densities' totals (sum e = pixels * sum density)
  // instead of bin by bin: the same as operator() but for rounding.
  void begin(double lattice_pixels);
  void add(int bin, int32_t count);
  // The same for `n` (bin, count) pairs in a row, as the framed vote matrix keeps a cell's bins.
  void add(const std::pair<int, int32_t>* bins, size_t n);
  double similarity() const;

  // The bin weights regions are scored with, one vector per density; empty: every bin weighs 1.
  const std::vector<CooccurrenceHistogram>& bin_weights() const { return *weights_; }

 private:
  template <typename SumsOf>
  double best_density(SumsOf&& sums_of) const;

  const RfchModel& model_;
  std::vector<CooccurrenceHistogram> lowered_;  // the frame-lowered weights, when any
  const std::vector<CooccurrenceHistogram>* weights_;
  std::vector<const double*> density_, weight_;  // per density; weight_ empty without weights
  // Per density: sum e and sum w e of one lattice pixel (for regions given by nonzero bins).
  std::vector<double> mass_per_pixel_, weighted_mass_per_pixel_;
  // The region being added.
  double pixels_ = 0.0;
  double region_mass_ = 0.0;
  std::vector<double> common_;
};

// Inline: once per nonzero bin of every vote cell. The members are read into locals first: the
// sums' stores could otherwise alias them, and reloading them costs the vote matrix a few percent.
inline void RegionSimilarity::begin(double lattice_pixels) {
  pixels_ = lattice_pixels;
  region_mass_ = 0.0;
  std::fill(common_.begin(), common_.end(), 0.0);
}

inline void RegionSimilarity::add(const std::pair<int, int32_t>* bins, size_t n) {
  const double pixels = pixels_;
  const size_t densities = density_.size();
  const double* const* density = density_.data();
  const double* const* weight = weight_.empty() ? nullptr : weight_.data();
  double* common = common_.data();
  double region_mass = region_mass_;
  for (size_t i = 0; i < n; ++i) {
    const int bin = bins[i].first;
    const double count = bins[i].second;
    for (size_t s = 0; s < densities; ++s) {
      const double w = weight != nullptr ? weight[s][bin] : 1.0;
      common[s] += common_pairs(count, density[s][bin] * pixels, w);
    }
    region_mass += count;
  }
  region_mass_ = region_mass;
}

inline void RegionSimilarity::add(int bin, int32_t count) {
  const std::pair<int, int32_t> one(bin, count);
  add(&one, 1);
}

// Normalized intersection with the training histogram scaled to `region_pixels` pixels of object:
// sum min(h, e) / sum e, so a region that is all object with the training statistics scores 1 and
// rejected (background) pixels lower the score. The best over the model's scale histograms, each
// divided by max(sum e, sum h / scale_mass_tolerance) when the model has a tolerance. With bin
// weights w: sum w min(h, e) / sum w e, times the unweighted sum e over that divisor.
double normalized_intersection(const CooccurrenceHistogram& region, int region_pixels,
                               const RfchModel& model);

}  // namespace lookout::vision
