#include "vision/histogram_intersection.hpp"

#include <cstdint>

#include <opencv2/core.hpp>

namespace lookout::vision {
namespace {

// What a region's intersection with a training density is divided by: the expected mass (sum e),
// the smaller of it and the region's mass (sum h) when the model says so, and against a smaller
// training scale's density (not the first) no less than the region's mass over the tolerance.
double mass_divisor(double mass, double region_mass, const RfchModel& model, bool first_density) {
  if (model.normalize_by_smaller_mass) return std::min(mass, region_mass);
  if (!first_density && model.scale_mass_tolerance > 0.0) {
    return std::max(mass, region_mass / model.scale_mass_tolerance);
  }
  return mass;
}

// The model's bin weights (1 without them) lowered by the frame's pairs; empty when no frame
// weight applies (the model's weights are then used as they are).
std::vector<CooccurrenceHistogram> lowered_by_frame(const RfchModel& model,
                                                    const CooccurrenceHistogram& frame,
                                                    double lattice_pixels, double weight) {
  if (!(weight > 0.0) || !(lattice_pixels > 0.0) || frame.empty()) return {};
  std::vector<CooccurrenceHistogram> lowered = model.bin_weights;
  if (lowered.empty()) {
    lowered.assign(model.densities(), CooccurrenceHistogram(model.histogram.size(), 1.0));
  }
  const double mu = weight / lattice_pixels;
  for (size_t s = 0; s < model.densities(); ++s) {
    const CooccurrenceHistogram& e = model.density(s);
    CooccurrenceHistogram& w = lowered[s];
    for (size_t b = 0; b < e.size(); ++b) {
      if (e[b] > 0.0 && w[b] > 0.0) w[b] = e[b] / (e[b] / w[b] + mu * frame[b]);
    }
  }
  return lowered;
}

}  // namespace

double intersection_similarity(const IntersectionSums& sums, const RfchModel& model,
                               size_t density) {
  const double divisor = mass_divisor(sums.mass, sums.region_mass, model, density == 0);
  if (divisor <= 0.0 || sums.weighted_mass <= 0.0) return 0.0;
  return sums.common / sums.weighted_mass * (sums.mass / divisor);
}

RegionSimilarity::RegionSimilarity(const RfchModel& model)
    : RegionSimilarity(model, CooccurrenceHistogram{}, 0.0, 0.0) {}

RegionSimilarity::RegionSimilarity(const RfchModel& model, const CooccurrenceHistogram& frame_pairs,
                                   double frame_lattice_pixels, double frame_weight)
    : model_(model),
      lowered_(lowered_by_frame(model, frame_pairs, frame_lattice_pixels, frame_weight)),
      weights_(lowered_.empty() ? &model.bin_weights : &lowered_),
      mass_per_pixel_(model.densities(), 0.0),
      weighted_mass_per_pixel_(model.densities(), 0.0),
      common_(model.densities(), 0.0) {
  const bool weighted = !weights_->empty();
  for (size_t s = 0; s < model.densities(); ++s) {
    const CooccurrenceHistogram& d = model.density(s);
    density_.push_back(d.data());
    if (weighted) weight_.push_back((*weights_)[s].data());
    for (size_t i = 0; i < d.size(); ++i) {
      mass_per_pixel_[s] += d[i];
      weighted_mass_per_pixel_[s] += weighted ? weight_[s][i] * d[i] : d[i];
    }
  }
}

template <typename SumsOf>
double RegionSimilarity::best_density(SumsOf&& sums_of) const {
  double best = 0.0;
  for (size_t s = 0; s < density_.size(); ++s) {
    best = std::max(best, intersection_similarity(sums_of(s), model_, s));
  }
  return best;
}

template <typename Count>
double RegionSimilarity::operator()(const Count* histogram, double lattice_pixels) const {
  return best_density([&](size_t s) {
    const double* density = density_[s];
    const double* w = weight_.empty() ? nullptr : weight_[s];
    IntersectionSums sums;
    const size_t bins = model_.density(s).size();
    for (size_t i = 0; i < bins; ++i) {
      const double h = static_cast<double>(histogram[i]);
      const double e = density[i] * lattice_pixels;
      const double wi = w != nullptr ? w[i] : 1.0;
      sums.common += common_pairs(h, e, wi);
      sums.weighted_mass += wi * e;
      sums.mass += e;
      sums.region_mass += h;
    }
    return sums;
  });
}

template double RegionSimilarity::operator()(const double*, double) const;
template double RegionSimilarity::operator()(const int32_t*, double) const;
template double RegionSimilarity::operator()(const int64_t*, double) const;

double RegionSimilarity::similarity() const {
  return best_density([&](size_t s) {
    return IntersectionSums{common_[s], weighted_mass_per_pixel_[s] * pixels_,
                            mass_per_pixel_[s] * pixels_, region_mass_};
  });
}

double normalized_intersection(const CooccurrenceHistogram& region, int region_pixels,
                               const RfchModel& model) {
  CV_Assert(region.size() == model.histogram.size());
  return RegionSimilarity(model)(region.data(), region_pixels);
}

}  // namespace lookout::vision
