#include "vision/rfch_training.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "vision/cooccurrence.hpp"
#include "vision/receptive_fields.hpp"
#include "vision/rfch_labelling.hpp"

namespace lookout::vision {

bool training_scale_learned(cv::Size region, double scale) {
  return std::lround(region.width * scale) >= 2 && std::lround(region.height * scale) >= 2;
}

RfchModel learn_rfch_model(const cv::Mat& image, const cv::Rect& roi, const RfchOptions& options) {
  if (image.empty()) throw std::invalid_argument("RFCH training: empty image");
  const cv::Rect bounds(0, 0, image.cols, image.rows);
  if (roi.area() <= 0 || (roi & bounds) != roi) {
    throw std::invalid_argument("RFCH training: region of interest outside the image");
  }
  if (options.training_scales.empty()) {
    throw std::invalid_argument("RFCH training: no training scales");
  }
  const cv::Mat object = image(roi);
  RfchModel model;
  model.fields = options.fields;
  model.radius_px = options.radius_px;
  model.label_stride = options.label_stride_px;
  if (model.label_stride < 1 || model.label_stride > model.radius_px) {
    throw std::invalid_argument("RFCH training: label stride must be in [1, radius_px]");
  }
  model.normalize_by_smaller_mass = options.normalize_by_smaller_mass;
  model.scale_mass_tolerance = options.scale_mass_tolerance;
  model.frame_background_weight = options.frame_background_weight;
  // The object at each training scale: its receptive fields. A scale below 1 is learned at four
  // sampling phases (half a pixel apart in x and y, by area-averaging a twice-as-large copy), so
  // that a small scale's few pixels do not depend on where the pixel grid happens to fall.
  struct Scaled {
    size_t scale = 0;  // index into options.training_scales
    ReceptiveFields fields;
  };
  std::vector<Scaled> scaled;
  int total = 0;
  auto add = [&](size_t scale, const cv::Mat& img) {
    scaled.push_back({scale, compute_receptive_fields(img, options.fields)});
    total += scaled.back().fields.descriptors.rows;
  };
  for (size_t si = 0; si < options.training_scales.size(); ++si) {
    const double s = options.training_scales[si];
    if (!training_scale_learned(object.size(), s)) continue;
    if (s >= 1.0) {
      cv::Mat img = object;
      if (s > 1.0) cv::resize(object, img, cv::Size(), s, s, cv::INTER_LINEAR);
      add(si, img);
      continue;
    }
    cv::Mat twice;
    cv::resize(object, twice, cv::Size(), 2 * s, 2 * s,
               2 * s < 1.0 ? cv::INTER_AREA : cv::INTER_LINEAR);
    for (int dy = 0; dy < 2; ++dy) {
      for (int dx = 0; dx < 2; ++dx) {
        const cv::Size half((twice.cols - dx) / 2, (twice.rows - dy) / 2);
        if (half.width < 2 || half.height < 2) continue;
        cv::Mat img;
        cv::resize(twice(cv::Rect(dx, dy, 2 * half.width, 2 * half.height)), img, half, 0, 0,
                   cv::INTER_AREA);
        add(si, img);
      }
    }
  }
  if (scaled.empty() || scaled.front().fields.descriptors.rows < options.clusters) {
    throw std::invalid_argument(
        "RFCH training: region has fewer pixels (" +
        std::to_string(scaled.empty() ? 0 : scaled.front().fields.descriptors.rows) +
        ") than clusters (" + std::to_string(options.clusters) + ")");
  }
  // Samples spread evenly over every scale's pixels; deterministic, so that a database is
  // reproducible.
  const int d = scaled.front().fields.descriptors.cols;
  const int wanted = std::min(total, options.max_training_samples);
  cv::Mat samples(wanted, d, CV_32F);
  const double step = static_cast<double>(total) / wanted;
  for (int i = 0; i < wanted; ++i) {
    int idx = static_cast<int>(i * step);
    size_t k = 0;
    while (idx >= scaled[k].fields.descriptors.rows) idx -= scaled[k++].fields.descriptors.rows;
    scaled[k].fields.descriptors.row(idx).copyTo(samples.row(i));
  }
  cv::Mat assignment;
  cv::RNG saved = cv::theRNG();
  cv::theRNG() = cv::RNG(0x5eed);
  cv::kmeans(samples, options.clusters, assignment,
             cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS,
                              options.kmeans_iterations, 1e-5),
             options.kmeans_attempts, cv::KMEANS_PP_CENTERS, model.centres);
  cv::theRNG() = saved;

  // Rejection distance from the training pixels' own nearest-centre distances.
  std::vector<float> nearest;
  nearest.reserve(total);
  for (const auto& e : scaled) {
    const std::vector<float> d = nearest_centre_distances(e.fields.descriptors, model.centres);
    nearest.insert(nearest.end(), d.begin(), d.end());
  }
  const auto quantile = [&](std::vector<float>& distances) {
    const size_t q = std::min(distances.size() - 1, static_cast<size_t>(options.rejection_quantile *
                                                                        (distances.size() - 1)));
    std::nth_element(distances.begin(), distances.begin() + q, distances.end());
    return distances[q];
  };
  float rejection = quantile(nearest);
  // The photo at the other brightness gains (saturating, as a camera's pixels do) is labelled
  // as well as the photo itself: its pixels keep their labels (centres and histograms stay the
  // photo's, which learned from the darker copies too would split their pairs over other
  // labels and lose the carton to the book in box_in_scene.png).
  model.training_gains = options.training_gains;
  for (double gain : model.training_gains) {
    if (gain == 1.0) continue;
    cv::Mat lit;
    object.convertTo(lit, -1, gain, 0.0);
    std::vector<float> d = nearest_centre_distances(
        compute_receptive_fields(lit, options.fields).descriptors, model.centres);
    rejection = std::max(rejection, quantile(d));
  }
  model.rejection_distance =
      std::max(1e-4f, rejection * static_cast<float>(options.rejection_factor));

  // The training density: pairs per lattice pixel (averaged over a scale's phases), averaged over
  // the scales or one per scale.
  std::vector<CooccurrenceHistogram> density(options.training_scales.size());
  std::vector<int> phases(options.training_scales.size(), 0);
  for (const auto& e : scaled) {
    const cv::Mat labels = label_pixels(e.fields, model);
    const CooccurrenceHistogram h =
        cooccurrence_histogram(labels, model.clusters(), model.lattice_radius());
    CooccurrenceHistogram& out = density[e.scale];
    out.resize(h.size(), 0.0);
    for (size_t b = 0; b < h.size(); ++b) out[b] += h[b] / static_cast<double>(labels.total());
    ++phases[e.scale];
  }
  const size_t used =
      static_cast<size_t>(std::count_if(phases.begin(), phases.end(), [](int n) { return n > 0; }));
  const bool per_scale = options.best_training_scale && used > 1;
  model.histogram.assign(tri_size(model.clusters()), 0.0);
  bool first = true;
  for (size_t si = 0; si < density.size(); ++si) {
    if (phases[si] == 0) continue;
    const double weight = 1.0 / (phases[si] * (per_scale ? 1.0 : static_cast<double>(used)));
    CooccurrenceHistogram& out = !per_scale || first
                                     ? model.histogram
                                     : model.scale_histograms.emplace_back(density[si].size(), 0.0);
    for (size_t b = 0; b < out.size(); ++b) out[b] += density[si][b] * weight;
    first = false;
  }
  return model;
}

void learn_background_weights(RfchModel& model, const std::vector<cv::Mat>& backgrounds,
                              double weight, cv::Size image_size) {
  model.bin_weights.clear();
  if (weight <= 0.0 || backgrounds.empty()) return;
  // The backgrounds' pairs per lattice pixel, averaged over the images.
  CooccurrenceHistogram background(model.histogram.size(), 0.0);
  for (const cv::Mat& bg : backgrounds) {
    if (bg.empty()) throw std::invalid_argument("RFCH background weights: empty background image");
    cv::Mat resized;
    cv::resize(bg, resized, image_size, 0, 0, cv::INTER_AREA);
    const cv::Mat labels =
        label_pixels(compute_receptive_fields(resized, model.fields, model.label_stride), model);
    const CooccurrenceHistogram h =
        cooccurrence_histogram(labels, model.clusters(), model.lattice_radius());
    const double per_pixel = 1.0 / (static_cast<double>(labels.total()) * backgrounds.size());
    for (size_t b = 0; b < h.size(); ++b) background[b] += h[b] * per_pixel;
  }
  for (size_t s = 0; s < model.densities(); ++s) {
    const CooccurrenceHistogram& e = model.density(s);
    CooccurrenceHistogram& w = model.bin_weights.emplace_back(e.size(), 0.0);
    for (size_t b = 0; b < e.size(); ++b) {
      if (e[b] > 0.0) w[b] = e[b] / (e[b] + weight * background[b]);
    }
  }
}

}  // namespace lookout::vision
