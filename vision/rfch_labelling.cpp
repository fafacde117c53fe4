#include "vision/rfch_labelling.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include <immintrin.h>

namespace lookout::vision {
namespace {

// Nearest centre, exact. Dimensions are visited in decreasing order of the centres' spread; the
// first few are summed for every centre in a contiguous, vectorizable loop over a transposed copy
// of the centres. A centre whose partial sum already exceeds the rejection distance cannot label
// the pixel, so only the survivors are finished, each stopping early once it is beaten.
class NearestCentre {
 public:
  NearestCentre(const cv::Mat& centres, float rejection_distance)
      : k_(centres.rows), d_(centres.cols), dist_(centres.rows) {
    const float r = rejection_distance;
    reject_sq_ = std::isinf(r) ? r : r * r;
    std::vector<std::pair<double, int>> spread;
    for (int i = 0; i < d_; ++i) {
      cv::Scalar mean, stddev;
      cv::meanStdDev(centres.col(i), mean, stddev);
      spread.push_back({-stddev[0], i});
    }
    std::sort(spread.begin(), spread.end());
    for (const auto& [s, i] : spread) order_.push_back(i);
    first_ = std::min(d_, 3);
    transposed_.resize(static_cast<size_t>(k_) * d_);
    for (int c = 0; c < k_; ++c) {
      for (int j = 0; j < d_; ++j) transposed_[j * k_ + c] = centres.at<float>(c, order_[j]);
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

// Labels every lattice pixel: eight centres at a time with AVX2 when allowed and the CPU has it,
// otherwise one pixel at a time with NearestCentre (the same labels either way).
cv::Mat label_lattice(const ReceptiveFields& fields, const RfchModel& model, bool allow_avx2) {
  const std::vector<const float*> rows = lattice_descriptors(fields, model);
  cv::Mat labels(lattice_size(fields.size, model.label_stride), CV_16S);
  NearestCentre nearest(model.centres, model.rejection_distance);
  auto* out = labels.ptr<int16_t>();
  if (allow_avx2 && model.centres.cols <= kMaxAvx2Dims && __builtin_cpu_supports("avx2")) {
    label_pixels_avx2(rows, model, nearest.order(), out);
    return labels;
  }
  for (size_t i = 0; i < rows.size(); ++i) out[i] = static_cast<int16_t>(nearest(rows[i]));
  return labels;
}

}  // namespace

cv::Mat label_pixels(const ReceptiveFields& fields, const RfchModel& model) {
  return label_lattice(fields, model, true);
}

cv::Mat label_pixels_portable(const ReceptiveFields& fields, const RfchModel& model) {
  return label_lattice(fields, model, false);
}

std::vector<float> nearest_centre_distances(const cv::Mat& descriptors, const cv::Mat& centres) {
  NearestCentre nearest(centres, std::numeric_limits<float>::infinity());
  std::vector<float> out(static_cast<size_t>(descriptors.rows));
  for (int i = 0; i < descriptors.rows; ++i) {
    float d2 = 0.0f;
    nearest(descriptors.ptr<float>(i), &d2);
    out[i] = std::sqrt(d2);
  }
  return out;
}

}  // namespace lookout::vision
