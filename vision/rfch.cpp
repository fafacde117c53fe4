#include "vision/rfch.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include <immintrin.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace lookout::vision {
namespace {

cv::Mat to_bgr_float(const cv::Mat& image) {
  if (image.empty()) throw std::invalid_argument("RFCH: empty image");
  if (image.depth() != CV_8U) {
    throw std::invalid_argument("RFCH: image must be 8-bit, got depth " +
                                std::to_string(image.depth()));
  }
  cv::Mat bgr;
  switch (image.channels()) {
    case 1:
      cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
      break;
    case 3:
      bgr = image;
      break;
    case 4:
      cv::cvtColor(image, bgr, cv::COLOR_BGRA2BGR);
      break;
    default:
      throw std::invalid_argument("RFCH: image must have 1, 3 or 4 channels, got " +
                                  std::to_string(image.channels()));
  }
  cv::Mat f;
  bgr.convertTo(f, CV_32F, 1.0 / 255.0);
  return f;
}

}  // namespace

cv::Size lattice_size(cv::Size image_size, int stride) {
  return {(image_size.width + stride - 1) / stride, (image_size.height + stride - 1) / stride};
}

int descriptor_length(const ReceptiveFieldOptions& fields) {
  int per_scale = (fields.normalized_colour ? 2 : 0) + (fields.intensity ? 1 : 0) +
                  (fields.gradient_magnitude ? 1 : 0) + (fields.laplacian ? 1 : 0);
  return per_scale * static_cast<int>(fields.scales_px.size());
}

ReceptiveFields compute_receptive_fields(const cv::Mat& image, const ReceptiveFieldOptions& fields,
                                         int stride) {
  if (stride < 1) throw std::invalid_argument("RFCH: stride must be at least 1");
  cv::Mat f = to_bgr_float(image);
  const int d = descriptor_length(fields);
  if (d == 0 || d > CV_CN_MAX) throw std::invalid_argument("RFCH: no receptive field enabled");
  ReceptiveFields out;
  out.size = f.size();
  out.stride = stride;
  const cv::Size lattice = lattice_size(out.size, stride);
  out.descriptors.create(lattice.area(), d, CV_32F);
  const int w = f.cols, h = f.rows;
  // The smoothing sees every pixel (so responses do not depend on the stride); the responses are
  // evaluated only on the lattice, written straight into each pixel's descriptor.
  cv::Mat smooth, intensity(f.size(), CV_32F);
  const auto intensity_weight = static_cast<float>(fields.intensity_weight);
  int column = 0;
  for (double sigma : fields.scales_px) {
    cv::GaussianBlur(f, smooth, cv::Size(), sigma, sigma, cv::BORDER_REFLECT);
    for (int y = 0; y < h; ++y) {
      const float* bgr = smooth.ptr<float>(y);
      float* i = intensity.ptr<float>(y);
      for (int x = 0; x < w; ++x) i[x] = (bgr[3 * x] + bgr[3 * x + 1] + bgr[3 * x + 2]) / 3.0f;
    }
    // Scale-normalized derivatives (sigma * |grad|, sigma^2 * Laplacian) keep the responses
    // comparable across scales; Sobel's 1/8 makes them per-pixel differences.
    const float grad_weight = static_cast<float>(sigma * fields.derivative_weight);
    const float lap_weight = static_cast<float>(sigma * sigma * fields.derivative_weight / 4.0);
    for (int ly = 0; ly < lattice.height; ++ly) {
      const int y = ly * stride;
      // Reflected borders (cv::BORDER_REFLECT: -1 -> 0, h -> h - 1).
      const float* up = intensity.ptr<float>(y > 0 ? y - 1 : 0);
      const float* mid = intensity.ptr<float>(y);
      const float* down = intensity.ptr<float>(y + 1 < h ? y + 1 : h - 1);
      const float* bgr = smooth.ptr<float>(y);
      for (int lx = 0; lx < lattice.width; ++lx) {
        const int x = lx * stride;
        const int xl = x > 0 ? x - 1 : 0, xr = x + 1 < w ? x + 1 : w - 1;
        float* o = out.descriptors.ptr<float>(ly * lattice.width + lx) + column;
        const float sum = bgr[3 * x] + bgr[3 * x + 1] + bgr[3 * x + 2];
        if (fields.normalized_colour) {
          const float denom = sum + 1e-3f;
          *o++ = bgr[3 * x + 2] / denom;  // r
          *o++ = bgr[3 * x + 1] / denom;  // g
        }
        if (fields.intensity) *o++ = mid[x] * intensity_weight;
        if (fields.gradient_magnitude) {
          const float dx =
              ((up[xr] - up[xl]) + 2.0f * (mid[xr] - mid[xl]) + (down[xr] - down[xl])) / 8.0f;
          const float dy =
              ((down[xl] - up[xl]) + 2.0f * (down[x] - up[x]) + (down[xr] - up[xr])) / 8.0f;
          *o++ = std::sqrt(dx * dx + dy * dy) * grad_weight;
        }
        if (fields.laplacian) {
          *o++ = (up[x] + down[x] + mid[xl] + mid[xr] - 4.0f * mid[x]) * lap_weight;
        }
      }
    }
    column += d / static_cast<int>(fields.scales_px.size());
  }
  return out;
}

namespace {

// Nearest centre, exact. Dimensions are visited in decreasing order of the centres' spread; the
// first few are summed for every centre in a contiguous, vectorizable loop over a transposed copy
// of the centres. A centre whose partial sum already exceeds the rejection distance cannot label
// the pixel, so only the survivors are finished, each stopping early once it is beaten.
class NearestCentre {
 public:
  explicit NearestCentre(const RfchModel& model)
      : k_(model.centres.rows), d_(model.centres.cols), dist_(model.centres.rows) {
    const float r = model.rejection_distance;
    reject_sq_ = std::isinf(r) ? r : r * r;
    std::vector<std::pair<double, int>> spread;
    for (int i = 0; i < d_; ++i) {
      cv::Scalar mean, stddev;
      cv::meanStdDev(model.centres.col(i), mean, stddev);
      spread.push_back({-stddev[0], i});
    }
    std::sort(spread.begin(), spread.end());
    for (const auto& [s, i] : spread) order_.push_back(i);
    first_ = std::min(d_, 3);
    transposed_.resize(static_cast<size_t>(k_) * d_);
    for (int c = 0; c < k_; ++c) {
      for (int j = 0; j < d_; ++j) transposed_[j * k_ + c] = model.centres.at<float>(c, order_[j]);
    }
  }

  const int* order() const { return order_.data(); }

  // Returns the label, or -1 when even the nearest centre is beyond the rejection distance.
  int operator()(const float* x, float* distance_sq = nullptr) {
    return nearest(x, transposed_.data(), order_.data(), k_, d_, first_, reject_sq_, dist_.data(),
                   distance_sq);
  }

 private:
  // Cloned for AVX2 where the CPU has it (the loop over centres vectorizes 8 wide).
  __attribute__((target_clones("avx2", "default"))) static int nearest(
      const float* x, const float* transposed, const int* order, int k_, int d_, int first_,
      float reject_sq_, float* __restrict dist, float* distance_sq) {
    for (int k = 0; k < k_; ++k) dist[k] = 0.0f;
    for (int j = 0; j < first_; ++j) {
      const float xj = x[order[j]];
      const float* __restrict c = &transposed[static_cast<size_t>(j) * k_];
      for (int k = 0; k < k_; ++k) {
        const float t = xj - c[k];
        dist[k] += t * t;
      }
    }
    int best = -1;
    float best_sq = std::numeric_limits<float>::infinity();
    for (int k = 0; k < k_; ++k) {
      float s = dist[k];
      if (s > reject_sq_ || s >= best_sq) continue;
      for (int j = first_; j < d_ && s < best_sq; ++j) {
        const float t = x[order[j]] - transposed[static_cast<size_t>(j) * k_ + k];
        s += t * t;
      }
      if (s < best_sq) {
        best_sq = s;
        best = k;
      }
    }
    if (distance_sq != nullptr) *distance_sq = best_sq;
    return best_sq <= reject_sq_ ? best : -1;
  }

  int k_;
  int d_;
  int first_ = 0;
  float reject_sq_ = 0.0f;
  std::vector<int> order_;
  std::vector<float> transposed_;
  std::vector<float> dist_;
};

}  // namespace

namespace {

constexpr int kMaxAvx2Dims = 32;  // descriptor_length() is at most 20 (5 responses x 4 scales)

// Keeps, per lane, the smaller of the running best and the block's distances (strictly smaller:
// blocks come in increasing index, so ties keep the lowest index).
__attribute__((target("avx2"), always_inline)) inline void keep(__m256 acc, int block, __m256i lane,
                                                                __m256& best, __m256i& best_index) {
  const __m256 better = _mm256_cmp_ps(acc, best, _CMP_LT_OQ);
  best = _mm256_blendv_ps(best, acc, better);
  best_index = _mm256_blendv_epi8(best_index, _mm256_add_epi32(_mm256_set1_epi32(block * 8), lane),
                                  _mm256_castps_si256(better));
}

// AVX2 labelling: eight centres per vector, the same dimension order and the same separate
// multiply and add as NearestCentre, so the distances are bit-identical and so are the labels
// (ties keep the lowest centre index).
__attribute__((target("avx2"))) void label_pixels_avx2(const std::vector<const float*>& rows,
                                                       const RfchModel& model, const int* order,
                                                       int16_t* out) {
  const int n = static_cast<int>(rows.size()), d = model.centres.cols, k = model.centres.rows;
  const int blocks = (k + 7) / 8, kpad = blocks * 8;
  // Dimension-major centres, padded with far-away centres that never win.
  std::vector<float> ct(static_cast<size_t>(d) * kpad, 1e18f);
  for (int c = 0; c < k; ++c) {
    for (int j = 0; j < d; ++j)
      ct[static_cast<size_t>(j) * kpad + c] = model.centres.at<float>(c, order[j]);
  }
  const float r = model.rejection_distance;
  const float reject_sq = std::isinf(r) ? r : r * r;
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  __m256 xb[kMaxAvx2Dims];
  for (int i = 0; i < n; ++i) {
    const float* x = rows[i];
    for (int j = 0; j < d; ++j) xb[j] = _mm256_set1_ps(x[order[j]]);
    __m256 best = _mm256_set1_ps(std::numeric_limits<float>::infinity());
    __m256i best_index = _mm256_set1_epi32(-1);
    // Four blocks at a time: independent addition chains instead of one latency-bound chain.
    int b = 0;
    for (; b + 4 <= blocks; b += 4) {
      __m256 a0 = _mm256_setzero_ps(), a1 = a0, a2 = a0, a3 = a0;
      for (int j = 0; j < d; ++j) {
        const float* c = &ct[static_cast<size_t>(j) * kpad + b * 8];
        const __m256 t0 = _mm256_sub_ps(xb[j], _mm256_loadu_ps(c));
        const __m256 t1 = _mm256_sub_ps(xb[j], _mm256_loadu_ps(c + 8));
        const __m256 t2 = _mm256_sub_ps(xb[j], _mm256_loadu_ps(c + 16));
        const __m256 t3 = _mm256_sub_ps(xb[j], _mm256_loadu_ps(c + 24));
        a0 = _mm256_add_ps(a0, _mm256_mul_ps(t0, t0));
        a1 = _mm256_add_ps(a1, _mm256_mul_ps(t1, t1));
        a2 = _mm256_add_ps(a2, _mm256_mul_ps(t2, t2));
        a3 = _mm256_add_ps(a3, _mm256_mul_ps(t3, t3));
      }
      keep(a0, b, lane, best, best_index);  // in block order, so ties keep the lowest index
      keep(a1, b + 1, lane, best, best_index);
      keep(a2, b + 2, lane, best, best_index);
      keep(a3, b + 3, lane, best, best_index);
    }
    for (; b < blocks; ++b) {
      __m256 acc = _mm256_setzero_ps();
      for (int j = 0; j < d; ++j) {
        const __m256 t =
            _mm256_sub_ps(xb[j], _mm256_loadu_ps(&ct[static_cast<size_t>(j) * kpad + b * 8]));
        acc = _mm256_add_ps(acc, _mm256_mul_ps(t, t));
      }
      keep(acc, b, lane, best, best_index);
    }
    alignas(32) float bv[8];
    alignas(32) int32_t bi[8];
    _mm256_store_ps(bv, best);
    _mm256_store_si256(reinterpret_cast<__m256i*>(bi), best_index);
    float v = bv[0];
    int idx = bi[0];
    for (int l = 1; l < 8; ++l) {
      if (bv[l] < v || (bv[l] == v && bi[l] < idx)) {
        v = bv[l];
        idx = bi[l];
      }
    }
    out[i] = v <= reject_sq ? static_cast<int16_t>(idx) : int16_t{-1};
  }
}

}  // namespace

namespace {

// The descriptor of every pixel of the model's lattice, in lattice order.
std::vector<const float*> lattice_descriptors(const ReceptiveFields& fields,
                                              const RfchModel& model) {
  if (model.centres.empty()) throw std::invalid_argument("RFCH: model has no centres");
  if (fields.descriptors.cols != model.centres.cols) {
    throw std::invalid_argument("RFCH: descriptor length " +
                                std::to_string(fields.descriptors.cols) + " does not match model " +
                                std::to_string(model.centres.cols));
  }
  const int s = model.label_stride;
  if (fields.stride != s && fields.stride != 1) {
    throw std::invalid_argument("RFCH: fields on a stride-" + std::to_string(fields.stride) +
                                " lattice, the model labels every " + std::to_string(s) +
                                " pixels");
  }
  const cv::Size lattice = lattice_size(fields.size, s);
  std::vector<const float*> rows(static_cast<size_t>(lattice.area()));
  if (fields.stride == s) {
    for (int i = 0; i < lattice.area(); ++i) rows[i] = fields.descriptors.ptr<float>(i);
    return rows;
  }
  for (int y = 0; y < lattice.height; ++y) {
    for (int x = 0; x < lattice.width; ++x) {
      rows[static_cast<size_t>(y) * lattice.width + x] =
          fields.descriptors.ptr<float>(y * s * fields.size.width + x * s);
    }
  }
  return rows;
}

}  // namespace

cv::Mat label_pixels(const ReceptiveFields& fields, const RfchModel& model) {
  const std::vector<const float*> rows = lattice_descriptors(fields, model);
  cv::Mat labels(lattice_size(fields.size, model.label_stride), CV_16S);
  NearestCentre nearest(model);
  auto* out = labels.ptr<int16_t>();
  if (model.centres.cols <= kMaxAvx2Dims && __builtin_cpu_supports("avx2")) {
    label_pixels_avx2(rows, model, nearest.order(), out);
    return labels;
  }
  for (size_t i = 0; i < rows.size(); ++i) out[i] = static_cast<int16_t>(nearest(rows[i]));
  return labels;
}

cv::Mat label_pixels_portable(const ReceptiveFields& fields, const RfchModel& model) {
  const std::vector<const float*> rows = lattice_descriptors(fields, model);
  cv::Mat labels(lattice_size(fields.size, model.label_stride), CV_16S);
  NearestCentre nearest(model);
  auto* out = labels.ptr<int16_t>();
  for (size_t i = 0; i < rows.size(); ++i) out[i] = static_cast<int16_t>(nearest(rows[i]));
  return labels;
}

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
  {
    model.rejection_distance = std::numeric_limits<float>::infinity();
    NearestCentre nc(model);
    for (const auto& e : scaled) {
      for (int i = 0; i < e.fields.descriptors.rows; ++i) {
        float d2 = 0.0f;
        nc(e.fields.descriptors.ptr<float>(i), &d2);
        nearest.push_back(std::sqrt(d2));
      }
    }
  }
  const size_t q = std::min(nearest.size() - 1,
                            static_cast<size_t>(options.rejection_quantile * (nearest.size() - 1)));
  std::nth_element(nearest.begin(), nearest.begin() + q, nearest.end());
  model.rejection_distance =
      std::max(1e-4f, nearest[q] * static_cast<float>(options.rejection_factor));

  // The training density: pairs per lattice pixel (averaged over a scale's phases), averaged over
  // the scales or one per scale.
  std::vector<CooccurrenceHistogram> density(options.training_scales.size());
  std::vector<int> phases(options.training_scales.size(), 0);
  for (const auto& e : scaled) {
    const cv::Mat labels = label_pixels(e.fields, model);
    const CooccurrenceHistogram h =
        cooccurrence_histogram(labels, cv::Rect(0, 0, labels.cols, labels.rows), model.clusters(),
                               model.radius_px / model.label_stride);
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

namespace {

// Density `s` of the model: 0 the histogram, then the scale histograms.
const CooccurrenceHistogram& density_of(const RfchModel& model, size_t s) {
  return s == 0 ? model.histogram : model.scale_histograms[s - 1];
}

}  // namespace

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
        cooccurrence_histogram(labels, cv::Rect(0, 0, labels.cols, labels.rows), model.clusters(),
                               model.radius_px / model.label_stride);
    const double per_pixel = 1.0 / (static_cast<double>(labels.total()) * backgrounds.size());
    for (size_t b = 0; b < h.size(); ++b) background[b] += h[b] * per_pixel;
  }
  for (size_t s = 0; s <= model.scale_histograms.size(); ++s) {
    const CooccurrenceHistogram& e = density_of(model, s);
    CooccurrenceHistogram& w = model.bin_weights.emplace_back(e.size(), 0.0);
    for (size_t b = 0; b < e.size(); ++b) {
      if (e[b] > 0.0) w[b] = e[b] / (e[b] + weight * background[b]);
    }
  }
}

CooccurrenceHistogram cooccurrence_histogram(const cv::Mat& labels, const cv::Rect& region,
                                             int clusters, int radius_px) {
  CV_Assert(labels.type() == CV_16S);
  CooccurrenceHistogram h(tri_size(clusters), 0.0);
  const cv::Rect r = region & cv::Rect(0, 0, labels.cols, labels.rows);
  for (int y = r.y; y < r.y + r.height; ++y) {
    const auto* row = labels.ptr<int16_t>(y);
    for (int x = r.x; x < r.x + r.width; ++x) {
      const int a = row[x];
      if (a < 0) continue;
      const int y0 = std::max(0, y - radius_px), y1 = std::min(labels.rows - 1, y + radius_px);
      const int x0 = std::max(0, x - radius_px), x1 = std::min(labels.cols - 1, x + radius_px);
      for (int yy = y0; yy <= y1; ++yy) {
        const auto* nrow = labels.ptr<int16_t>(yy);
        for (int xx = x0; xx <= x1; ++xx) {
          const int b = nrow[xx];
          if (b < 0 || (yy == y && xx == x)) continue;
          h[tri_index(a, b, clusters)] += 1.0;
        }
      }
    }
  }
  return h;
}

namespace {

// What a region's intersection with a training density is divided by: the expected mass (sum e),
// the smaller of it and the region's mass (sum h) when the model says so, and against a smaller
// training scale's density (not the first) no less than the region's mass over the tolerance.
double intersection_denominator(double mass, double region_mass, const RfchModel& model,
                                bool first_scale) {
  if (model.normalize_by_smaller_mass) return std::min(mass, region_mass);
  if (!first_scale && model.scale_mass_tolerance > 0.0) {
    return std::max(mass, region_mass / model.scale_mass_tolerance);
  }
  return mass;
}

// The score from a region's (weighted) intersection with one training density and its sums:
// sum w min(h, e) / sum w e, times sum e over intersection_denominator (unweighted, so that the
// mass rules compare pair counts); without weights, sum min(h, e) / intersection_denominator.
double weighted_score(double inter, double weighted_mass, double mass, double region_mass,
                      const RfchModel& model, bool first_scale) {
  const double denom = intersection_denominator(mass, region_mass, model, first_scale);
  if (denom <= 0.0 || weighted_mass <= 0.0) return 0.0;
  return inter / weighted_mass * (mass / denom);
}

// The bin weights a frame is scored with: the model's background weights (none: empty), each
// lowered with a frame background weight (the model's unless given) to e / (e / w + mu * f), f the
// frame's pairs per lattice pixel (`frame`, summed over `lattice_pixels`). Without frame weights
// the model's own; with them, `storage` filled.
const std::vector<CooccurrenceHistogram>& frame_bin_weights(
    const RfchModel& model, const CooccurrenceHistogram& frame, double lattice_pixels,
    std::vector<CooccurrenceHistogram>& storage, std::optional<double> frame_weight = {}) {
  const double weight = frame_weight.value_or(model.frame_background_weight);
  if (!(weight > 0.0) || !(lattice_pixels > 0.0) || frame.empty()) return model.bin_weights;
  const size_t n = model.scale_histograms.size() + 1;
  storage = model.bin_weights;
  if (storage.empty()) storage.assign(n, CooccurrenceHistogram(model.histogram.size(), 1.0));
  const double mu = weight / lattice_pixels;
  for (size_t s = 0; s < n; ++s) {
    const CooccurrenceHistogram& e = density_of(model, s);
    CooccurrenceHistogram& w = storage[s];
    for (size_t b = 0; b < e.size(); ++b) {
      if (e[b] > 0.0 && w[b] > 0.0) w[b] = e[b] / (e[b] / w[b] + mu * frame[b]);
    }
  }
  return storage;
}

template <typename T>
double intersection_score(const T* h, double pixels, const RfchModel& model,
                          const std::vector<CooccurrenceHistogram>& weights, size_t s) {
  const CooccurrenceHistogram& density = density_of(model, s);
  const double* w = weights.empty() ? nullptr : weights[s].data();
  double inter = 0.0, weighted_mass = 0.0, mass = 0.0, region_mass = 0.0;
  const size_t n = density.size();
  for (size_t i = 0; i < n; ++i) {
    const double v = static_cast<double>(h[i]);
    const double e = density[i] * pixels;
    const double wi = w != nullptr ? w[i] : 1.0;
    inter += wi * std::min(v, e);
    weighted_mass += wi * e;
    mass += e;
    region_mass += v;
  }
  return weighted_score(inter, weighted_mass, mass, region_mass, model, s == 0);
}

template <typename T>
double intersection_score(const T* h, double pixels, const RfchModel& model,
                          const std::vector<CooccurrenceHistogram>& weights) {
  double best = 0.0;
  for (size_t s = 0; s <= model.scale_histograms.size(); ++s) {
    best = std::max(best, intersection_score(h, pixels, model, weights, s));
  }
  return best;
}

}  // namespace

double normalized_intersection(const CooccurrenceHistogram& region, int region_pixels,
                               const RfchModel& model) {
  CV_Assert(region.size() == model.histogram.size());
  return intersection_score(region.data(), region_pixels, model, model.bin_weights);
}

cv::Rect VoteMatrix::cell_rect(int row, int col) const {
  return cv::Rect(col * cell_px, row * cell_px, cell_px, cell_px) &
         cv::Rect(0, 0, image_size.width, image_size.height);
}

cv::Point2d VoteMatrix::cell_centre(int row, int col) const {
  const cv::Rect r = cell_rect(row, col);
  return {r.x + r.width / 2.0, r.y + r.height / 2.0};
}

namespace {

VoteMatrix empty_vote_matrix(cv::Size image_size, int cell_px) {
  if (cell_px <= 0) throw std::invalid_argument("vote matrix: cell size must be positive");
  VoteMatrix vm;
  vm.cell_px = cell_px;
  vm.image_size = image_size;
  const int rows = (image_size.height + cell_px - 1) / cell_px;
  const int cols = (image_size.width + cell_px - 1) / cell_px;
  vm.votes = cv::Mat::zeros(rows, cols, CV_32F);
  return vm;
}

// The image size of a label image on the model's lattice, checked against the given one.
cv::Size labelled_image_size(const cv::Mat& labels, const RfchModel& model, cv::Size image_size) {
  CV_Assert(labels.type() == CV_16S);
  const int s = model.label_stride;
  if (image_size.empty()) return {labels.cols * s, labels.rows * s};
  if (lattice_size(image_size, s) != labels.size()) {
    throw std::invalid_argument("vote matrix: labels are not the stride-" + std::to_string(s) +
                                " lattice of the image size");
  }
  return image_size;
}

// The lattice pixels (x = i * stride) inside the image rectangle `r`.
cv::Rect lattice_rect(const cv::Rect& r, int stride) {
  auto first = [&](int v) { return (v + stride - 1) / stride; };  // smallest i with i*s >= v
  const int x0 = first(r.x), y0 = first(r.y);
  return {x0, y0, first(r.x + r.width) - x0, first(r.y + r.height) - y0};
}

// Histograms of windows of several cells from the per-cell histograms (summed-area table over
// the cell grid), then their intersections.
void score_windows(VoteMatrix& vm, const std::vector<int32_t>& cells, const RfchModel& model,
                   int window_cells) {
  const int bins = tri_size(model.clusters());
  const int rows = vm.rows(), cols = vm.cols();
  CooccurrenceHistogram& frame = vm.frame_pairs;
  frame.assign(bins, 0.0);
  for (size_t i = 0; i < cells.size(); ++i) frame[i % bins] += cells[i];
  std::vector<CooccurrenceHistogram> storage;
  const auto& weights =
      frame_bin_weights(model, frame, static_cast<double>(vm.labels.total()), storage);
  // The training density is per labelled lattice pixel.
  auto cell_pixels = [&](int r, int c) {
    return lattice_rect(vm.cell_rect(r, c), model.label_stride).area();
  };
  // sat[(r+1)*(cols+1)+(c+1)] = sum of cells [0..r] x [0..c].
  const size_t stride = static_cast<size_t>(cols + 1);
  std::vector<int64_t> sat((rows + 1) * stride * bins, 0);
  std::vector<int64_t> sat_px((rows + 1) * stride, 0);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const int32_t* h = &cells[(static_cast<size_t>(r) * cols + c) * bins];
      int64_t* o = &sat[((r + 1) * stride + (c + 1)) * bins];
      const int64_t* up = &sat[(r * stride + (c + 1)) * bins];
      const int64_t* left = &sat[((r + 1) * stride + c) * bins];
      const int64_t* diag = &sat[(r * stride + c) * bins];
      for (int i = 0; i < bins; ++i) o[i] = h[i] + up[i] + left[i] - diag[i];
      sat_px[(r + 1) * stride + (c + 1)] = cell_pixels(r, c) + sat_px[r * stride + (c + 1)] +
                                           sat_px[(r + 1) * stride + c] - sat_px[r * stride + c];
    }
  }
  const int half = window_cells / 2;
  std::vector<int64_t> window(bins);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const int r0 = std::max(0, r - half), r1 = std::min(rows, r + half + 1);
      const int c0 = std::max(0, c - half), c1 = std::min(cols, c + half + 1);
      const int64_t* a = &sat[(r1 * stride + c1) * bins];
      const int64_t* b = &sat[(r0 * stride + c1) * bins];
      const int64_t* d = &sat[(r1 * stride + c0) * bins];
      const int64_t* e0 = &sat[(r0 * stride + c0) * bins];
      const double px = static_cast<double>(sat_px[r1 * stride + c1] - sat_px[r0 * stride + c1] -
                                            sat_px[r1 * stride + c0] + sat_px[r0 * stride + c0]);
      for (int i = 0; i < bins; ++i) window[i] = a[i] - b[i] - d[i] + e0[i];
      vm.votes.at<float>(r, c) =
          static_cast<float>(intersection_score(window.data(), px, model, weights));
    }
  }
}

}  // namespace

namespace {

// The labels present in one cell and its full K x K pair counts (row a: pairs from pixels
// labelled a). Rows of absent labels are zero, so a cell's nonzero bins are all in present rows.
struct CellCounts {
  const int32_t* full;
  const std::vector<int>& present;
  const uint8_t* is_present;  // K flags
};

// Calls `visit(bin, count)` once for every nonzero bin {a, b} of the folded (a <= b) histogram.
template <typename Visit>
void for_each_bin(const CellCounts& cell, int k, Visit&& visit) {
  for (const int a : cell.present) {
    const int32_t* row = &cell.full[static_cast<size_t>(a) * k];
    for (int b = 0; b < k; ++b) {
      if (b < a && cell.is_present[b]) continue;  // bin {b, a} was visited from row b
      const int32_t v = b == a ? row[a] : row[b] + cell.full[static_cast<size_t>(b) * k + a];
      if (v != 0) visit(tri_index(a, b, k), v);
    }
  }
}

// Per-cell cooccurrence counts of a label image on the model's lattice, cells of `cell_px` image
// pixels over an image of `image_size`: `on_cell(row, col, counts)` for every cell, row by row.
template <typename OnCell>
void accumulate_cells(const cv::Mat& labels, const RfchModel& model, int cell_px,
                      cv::Size image_size, int rows, int cols, OnCell&& on_cell) {
  CV_Assert(labels.type() == CV_16S);
  const int k = model.clusters();
  const int s = model.label_stride;
  const int w = labels.cols, h = labels.rows, r = model.radius_px / s;
  // Incremental histograms: `strip` holds, per lattice column, the label counts of the lattice
  // rows [y - r, y + r]; sliding along the row, `window` holds the counts of the (2r+1)^2 square
  // around (x, y). Every labelled pixel adds its window to row a_p of its cell's full K x K
  // histogram. Cost per pixel: O(K) contiguous additions, independent of the radius.
  std::vector<int32_t> strip(static_cast<size_t>(w) * k, 0);
  std::vector<int32_t> window(k);
  std::vector<int32_t> cell_row(static_cast<size_t>(cols) * k * k, 0);
  std::vector<std::vector<int>> present(cols);
  std::vector<uint8_t> is_present(static_cast<size_t>(cols) * k, 0);
  std::vector<int> cell_col(w);
  for (int x = 0; x < w; ++x) cell_col[x] = std::min(cols - 1, x * s / cell_px);
  auto strip_add = [&](int y, int delta) {
    if (y < 0 || y >= h) return;
    const auto* row = labels.ptr<int16_t>(y);
    for (int x = 0; x < w; ++x) {
      if (row[x] >= 0) strip[static_cast<size_t>(x) * k + row[x]] += delta;
    }
  };
  for (int y = 0; y < std::min(r, h); ++y) strip_add(y, +1);
  for (int cr = 0; cr < rows; ++cr) {
    const cv::Rect band = lattice_rect(cv::Rect(0, cr * cell_px, image_size.width, cell_px) &
                                           cv::Rect(0, 0, image_size.width, image_size.height),
                                       s);
    for (int y = band.y; y < std::min(h, band.y + band.height); ++y) {
      strip_add(y + r, +1);
      strip_add(y - r - 1, -1);
      std::fill(window.begin(), window.end(), 0);
      for (int x = 0; x < std::min(r, w); ++x) {
        const int32_t* src = &strip[static_cast<size_t>(x) * k];
        for (int b = 0; b < k; ++b) window[b] += src[b];
      }
      const auto* row = labels.ptr<int16_t>(y);
      for (int x = 0; x < w; ++x) {
        if (x + r < w) {
          const int32_t* __restrict src = &strip[static_cast<size_t>(x + r) * k];
          for (int b = 0; b < k; ++b) window[b] += src[b];
        }
        if (x - r - 1 >= 0) {
          const int32_t* __restrict src = &strip[static_cast<size_t>(x - r - 1) * k];
          for (int b = 0; b < k; ++b) window[b] -= src[b];
        }
        const int a = row[x];
        if (a < 0) continue;
        const int c = cell_col[x];
        if (!is_present[static_cast<size_t>(c) * k + a]) {
          is_present[static_cast<size_t>(c) * k + a] = 1;
          present[c].push_back(a);
        }
        int32_t* __restrict hist = &cell_row[(static_cast<size_t>(c) * k + a) * k];
        const int32_t* __restrict win = window.data();
        for (int b = 0; b < k; ++b) hist[b] += win[b];
        hist[a] -= 1;  // the pixel is not its own neighbour
      }
    }
    for (int c = 0; c < cols; ++c) {
      int32_t* full = &cell_row[static_cast<size_t>(c) * k * k];
      uint8_t* flags = &is_present[static_cast<size_t>(c) * k];
      on_cell(cr, c, CellCounts{full, present[c], flags});
      // Only present rows were written: clear them for the next row of cells.
      for (const int a : present[c]) {
        std::fill(full + static_cast<size_t>(a) * k, full + static_cast<size_t>(a + 1) * k, 0);
        flags[a] = 0;
      }
      present[c].clear();
    }
  }
}

// Folded upper-triangle histograms, cell-major.
std::vector<int32_t> cell_histograms(const cv::Mat& labels, const RfchModel& model, int cell_px,
                                     cv::Size image_size, int rows, int cols) {
  const int k = model.clusters(), bins = tri_size(k);
  std::vector<int32_t> folded(static_cast<size_t>(rows) * cols * bins, 0);
  accumulate_cells(labels, model, cell_px, image_size, rows, cols,
                   [&](int r, int c, const CellCounts& cell) {
                     int32_t* out = &folded[(static_cast<size_t>(r) * cols + c) * bins];
                     for_each_bin(cell, k, [&](int bin, int32_t v) { out[bin] = v; });
                   });
  return folded;
}

// The per-scale sums of one cell (its weighted intersections `inter` and pair mass) scored: the
// best scale's weighted_score.
double best_scale_score(const std::vector<double>& inter, const std::vector<double>& weighted_mass,
                        const std::vector<double>& density_mass, double pixels, double region_mass,
                        const RfchModel& model) {
  double best = 0.0;
  for (size_t s = 0; s < inter.size(); ++s) {
    best = std::max(best, weighted_score(inter[s], weighted_mass[s] * pixels,
                                         density_mass[s] * pixels, region_mass, model, s == 0));
  }
  return best;
}

// One-cell regions scored straight from the counts: only nonzero bins add to the intersection, and
// the expected mass is the cell's lattice pixels times the training density's mass.
void score_cells(VoteMatrix& vm, const cv::Mat& labels, const RfchModel& model) {
  const int k = model.clusters();
  const size_t n = model.scale_histograms.size() + 1;
  // With frame weights the frame's pairs must be known before any cell is scored: the cells'
  // nonzero bins are kept (row-major) and scored afterwards.
  const bool framed = model.frame_background_weight > 0.0;
  std::vector<std::pair<int, int32_t>> counts;
  std::vector<size_t> starts{0};
  CooccurrenceHistogram& frame = vm.frame_pairs;
  frame.assign(model.histogram.size(), 0.0);
  if (framed) {
    accumulate_cells(labels, model, vm.cell_px, vm.image_size, vm.rows(), vm.cols(),
                     [&](int, int, const CellCounts& cell) {
                       for_each_bin(cell, k, [&](int bin, int32_t v) {
                         counts.emplace_back(bin, v);
                         frame[bin] += v;
                       });
                       starts.push_back(counts.size());
                     });
    CV_Assert(starts.size() == static_cast<size_t>(vm.rows()) * vm.cols() + 1);
  }
  std::vector<CooccurrenceHistogram> storage;
  const auto& weights =
      frame_bin_weights(model, frame, static_cast<double>(labels.total()), storage);
  const bool weighted = !weights.empty();
  std::vector<double> density_mass(n, 0.0), weighted_mass(n, 0.0), inter(n);
  for (size_t s = 0; s < n; ++s) {
    const CooccurrenceHistogram& d = density_of(model, s);
    for (size_t i = 0; i < d.size(); ++i) {
      density_mass[s] += d[i];
      weighted_mass[s] += weighted ? weights[s][i] * d[i] : d[i];
    }
  }
  std::vector<int32_t> frame_full(framed ? 0 : static_cast<size_t>(k) * k, 0);  // K x K pairs
  // One bin of a cell into the sums. Written out in each loop below rather than passed as a
  // visitor: the nested lambdas cost the default path 8% (docs/BENCHMARKS.md, "Frame weights").
  if (framed) {
    size_t cell = 0;
    for (int r = 0; r < vm.rows(); ++r) {
      for (int c = 0; c < vm.cols(); ++c, ++cell) {
        const double pixels = lattice_rect(vm.cell_rect(r, c), model.label_stride).area();
        double region_mass = 0.0;
        std::fill(inter.begin(), inter.end(), 0.0);
        for (size_t i = starts[cell]; i < starts[cell + 1]; ++i) {
          const auto [bin, v] = counts[i];
          for (size_t s = 0; s < n; ++s) {
            const double m = std::min<double>(v, density_of(model, s)[bin] * pixels);
            inter[s] += weights[s][bin] * m;
          }
          region_mass += v;
        }
        vm.votes.at<float>(r, c) = static_cast<float>(
            best_scale_score(inter, weighted_mass, density_mass, pixels, region_mass, model));
      }
    }
    return;
  }
  accumulate_cells(labels, model, vm.cell_px, vm.image_size, vm.rows(), vm.cols(),
                   [&](int r, int c, const CellCounts& cell) {
                     const double pixels =
                         lattice_rect(vm.cell_rect(r, c), model.label_stride).area();
                     double region_mass = 0.0;
                     std::fill(inter.begin(), inter.end(), 0.0);
                     for_each_bin(cell, k, [&](int bin, int32_t v) {
                       for (size_t s = 0; s < n; ++s) {
                         const double m = std::min<double>(v, density_of(model, s)[bin] * pixels);
                         inter[s] += weighted ? model.bin_weights[s][bin] * m : m;
                       }
                       region_mass += v;
                     });
                     vm.votes.at<float>(r, c) = static_cast<float>(best_scale_score(
                         inter, weighted_mass, density_mass, pixels, region_mass, model));
                     // The frame's pairs, row by row of present labels: a bin-by-bin sum in the
                     // loop above costs the vote matrix a tenth more.
                     for (const int a : cell.present) {
                       const int32_t* row = &cell.full[static_cast<size_t>(a) * k];
                       int32_t* out = &frame_full[static_cast<size_t>(a) * k];
                       for (int b = 0; b < k; ++b) out[b] += row[b];
                     }
                   });
  for (int a = 0; a < k; ++a) {
    for (int b = a; b < k; ++b) {
      frame[tri_index(a, b, k)] = b == a ? frame_full[static_cast<size_t>(a) * k + a]
                                         : frame_full[static_cast<size_t>(a) * k + b] +
                                               frame_full[static_cast<size_t>(b) * k + a];
    }
  }
}

}  // namespace

VoteMatrix compute_vote_matrix(const cv::Mat& labels, const RfchModel& model, int cell_px,
                               int window_cells, cv::Size image_size) {
  VoteMatrix vm = empty_vote_matrix(labelled_image_size(labels, model, image_size), cell_px);
  vm.labels = labels;
  vm.label_stride = model.label_stride;
  vm.window_cells = window_cells;
  if (window_cells == 1) {
    score_cells(vm, labels, model);
    return vm;
  }
  score_windows(vm, cell_histograms(labels, model, cell_px, vm.image_size, vm.rows(), vm.cols()),
                model, window_cells);
  return vm;
}

VoteMatrix compute_vote_matrix_naive(const cv::Mat& labels, const RfchModel& model, int cell_px,
                                     int window_cells, cv::Size image_size) {
  VoteMatrix vm = empty_vote_matrix(labelled_image_size(labels, model, image_size), cell_px);
  const int half = window_cells / 2;
  const cv::Rect image(0, 0, vm.image_size.width, vm.image_size.height);
  // The frame's pairs, counted directly.
  const CooccurrenceHistogram frame =
      model.frame_background_weight > 0.0
          ? cooccurrence_histogram(labels, cv::Rect(0, 0, labels.cols, labels.rows),
                                   model.clusters(), model.radius_px / model.label_stride)
          : CooccurrenceHistogram(model.histogram.size(), 0.0);
  std::vector<CooccurrenceHistogram> storage;
  const auto& weights =
      frame_bin_weights(model, frame, static_cast<double>(labels.total()), storage);
  for (int r = 0; r < vm.rows(); ++r) {
    for (int c = 0; c < vm.cols(); ++c) {
      const cv::Rect region = cv::Rect((c - half) * cell_px, (r - half) * cell_px,
                                       window_cells * cell_px, window_cells * cell_px) &
                              image;
      const cv::Rect lattice = lattice_rect(region, model.label_stride);
      const auto h = cooccurrence_histogram(labels, lattice, model.clusters(),
                                            model.radius_px / model.label_stride);
      vm.votes.at<float>(r, c) =
          static_cast<float>(intersection_score(h.data(), lattice.area(), model, weights));
    }
  }
  return vm;
}

VoteMatrix compute_vote_matrix(const ReceptiveFields& fields, const RfchModel& model,
                               const VisionOptions& options) {
  return compute_vote_matrix(label_pixels(fields, model), model, options.vote_cell_px,
                             options.vote_window_cells, fields.size);
}

VoteMatrix compute_vote_matrix(const cv::Mat& image, const RfchModel& model,
                               const VisionOptions& options) {
  return compute_vote_matrix(compute_receptive_fields(image, model.fields, model.label_stride),
                             model, options);
}

std::vector<Hypothesis> find_hypotheses(const VoteMatrix& vm, double threshold,
                                        double strongest_fraction) {
  std::vector<Hypothesis> out;
  for (int r = 0; r < vm.rows(); ++r) {
    for (int c = 0; c < vm.cols(); ++c) {
      const float v = vm.at(r, c);
      if (v <= threshold) continue;
      bool peak = true;
      for (int dr = -1; dr <= 1 && peak; ++dr) {
        for (int dc = -1; dc <= 1; ++dc) {
          if (dr == 0 && dc == 0) continue;
          const int rr = r + dr, cc = c + dc;
          if (rr < 0 || cc < 0 || rr >= vm.rows() || cc >= vm.cols()) continue;
          const float n = vm.at(rr, cc);
          const bool earlier = dr < 0 || (dr == 0 && dc < 0);
          // Strictly above earlier neighbours, at least equal to later ones: one peak per plateau.
          if (n > v || (n == v && earlier)) {
            peak = false;
            break;
          }
        }
      }
      if (peak) out.push_back({r, c, v, vm.cell_centre(r, c)});
    }
  }
  std::sort(out.begin(), out.end(),
            [](const Hypothesis& a, const Hypothesis& b) { return a.score > b.score; });
  if (!out.empty()) {
    const float weakest = static_cast<float>(strongest_fraction) * out.front().score;
    std::erase_if(out, [&](const Hypothesis& h) { return h.score < weakest; });
  }
  return out;
}

double frame_weighted_vote(const VoteMatrix& vm, const RfchModel& model, int row, int col,
                           double frame_weight) {
  if (vm.labels.empty() || vm.frame_pairs.size() != model.histogram.size()) {
    throw std::invalid_argument(
        "frame-weighted vote: the vote matrix has no labels or frame pairs");
  }
  if (row < 0 || col < 0 || row >= vm.rows() || col >= vm.cols()) {
    throw std::invalid_argument("frame-weighted vote: no cell (" + std::to_string(row) + ", " +
                                std::to_string(col) + ")");
  }
  const int half = vm.window_cells / 2;
  const cv::Rect region = cv::Rect((col - half) * vm.cell_px, (row - half) * vm.cell_px,
                                   vm.window_cells * vm.cell_px, vm.window_cells * vm.cell_px) &
                          cv::Rect(0, 0, vm.image_size.width, vm.image_size.height);
  const cv::Rect lattice = lattice_rect(region, model.label_stride);
  const auto h = cooccurrence_histogram(vm.labels, lattice, model.clusters(),
                                        model.radius_px / model.label_stride);
  std::vector<CooccurrenceHistogram> storage;
  const auto& weights = frame_bin_weights(
      model, vm.frame_pairs, static_cast<double>(vm.labels.total()), storage, frame_weight);
  return intersection_score(h.data(), lattice.area(), model, weights);
}

std::vector<Hypothesis> object_hypotheses(const VoteMatrix& vm, const RfchModel& model,
                                          double threshold, const VisionOptions& options) {
  auto hyps = find_hypotheses(vm, threshold, options.hypothesis_strongest_fraction);
  if (!(options.hypothesis_frame_weight > 0.0) || hyps.size() < 2 || vm.frame_pairs.empty()) {
    return hyps;
  }
  std::vector<double> framed(hyps.size());
  for (size_t i = 0; i < hyps.size(); ++i) {
    framed[i] =
        frame_weighted_vote(vm, model, hyps[i].row, hyps[i].col, options.hypothesis_frame_weight);
  }
  const double weakest =
      options.hypothesis_strongest_fraction * *std::max_element(framed.begin(), framed.end());
  std::vector<Hypothesis> kept{hyps.front()};
  for (size_t i = 1; i < hyps.size(); ++i) {
    if (framed[i] >= weakest) kept.push_back(hyps[i]);
  }
  return kept;
}

double image_similarity(const cv::Mat& image, const RfchModel& model) {
  const ReceptiveFields rf = compute_receptive_fields(image, model.fields, model.label_stride);
  const cv::Mat labels = label_pixels(rf, model);
  // The whole image as a single cell of the efficient vote matrix.
  const int side = std::max(rf.size.width, rf.size.height);
  const std::vector<int32_t> h = cell_histograms(labels, model, side, rf.size, 1, 1);
  // The background weights alone: a zoomed object fills the frame (frame_background_weight).
  return intersection_score(h.data(), static_cast<double>(labels.total()), model,
                            model.bin_weights);
}

}  // namespace lookout::vision
