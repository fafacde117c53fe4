#include "vision/sift.hpp"

#include <immintrin.h>

#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "vision/camera_image.hpp"

namespace lookout::vision {

SiftFeatures extract_sift(const cv::Mat& image, const cv::Mat& mask, bool double_image) {
  const cv::Mat grey = camera_image_as(image, 1, "SIFT");
  SiftFeatures out;
  cv::Ptr<cv::SIFT> sift = cv::SIFT::create();
  if (double_image || grey.cols < 2 || grey.rows < 2) {
    sift->detectAndCompute(grey, mask, out.keypoints, out.descriptors);
    return out;
  }
  // cv::SIFT always doubles its input. Halved by area averaging (the blur of 0.5 px that SIFT
  // assumes of any input, at half size) and doubled again, the image gives the scale space of
  // the original starting at its own resolution; the keys are then mapped back to full size.
  cv::Mat half, half_mask;
  cv::resize(grey, half, cv::Size(grey.cols / 2, grey.rows / 2), 0, 0, cv::INTER_AREA);
  if (!mask.empty()) cv::resize(mask, half_mask, half.size(), 0, 0, cv::INTER_NEAREST);
  sift->detectAndCompute(half, half_mask, out.keypoints, out.descriptors);
  const float sx = static_cast<float>(grey.cols) / static_cast<float>(half.cols);
  const float sy = static_cast<float>(grey.rows) / static_cast<float>(half.rows);
  for (auto& k : out.keypoints) {
    k.pt.x *= sx;
    k.pt.y *= sy;
    k.size *= 0.5f * (sx + sy);
  }
  return out;
}

SiftFeatures extract_sift_in(const cv::Mat& image, const cv::Rect& region, bool double_image) {
  if (image.empty()) throw std::invalid_argument("SIFT: empty image");
  const cv::Rect r = region & cv::Rect(0, 0, image.cols, image.rows);
  if (r.area() <= 0) return {};
  SiftFeatures out = extract_sift(image(r), cv::Mat(), double_image);
  for (auto& k : out.keypoints)
    k.pt += cv::Point2f(static_cast<float>(r.x), static_cast<float>(r.y));
  return out;
}

namespace {

// The two nearest training descriptors of one image descriptor, by squared L2 distance.
struct TwoNearest {
  int first = -1;
  float d1 = std::numeric_limits<float>::infinity();
  float d2 = std::numeric_limits<float>::infinity();
  void offer(int index, float d) {
    if (d < d1) {
      d2 = d1;
      d1 = d;
      first = index;
    } else if (d < d2) {
      d2 = d;
    }
  }
};

constexpr int kSiftDims = 128;

// Squared distances of one image descriptor to all training ones.
__attribute__((target("avx2,fma"))) void offer_all_avx2(const float* a, const cv::Mat& training,
                                                        int first_training, TwoNearest& out) {
  for (int t = first_training; t < training.rows; ++t) {
    const float* b = training.ptr<float>(t);
    __m256 acc = _mm256_setzero_ps();
    for (int k = 0; k < kSiftDims; k += 8) {
      const __m256 d = _mm256_sub_ps(_mm256_loadu_ps(a + k), _mm256_loadu_ps(b + k));
      acc = _mm256_fmadd_ps(d, d, acc);
    }
    alignas(32) float lanes[8];
    _mm256_store_ps(lanes, acc);
    float sum = 0.0f;
    for (float v : lanes) sum += v;
    out.offer(t, sum);
  }
}

// Exhaustive, exact nearest-two search in blocks of four image by two training descriptors:
// each row loaded serves several distances and eight independent sums keep the FMA units busy.
// Matching was about half of the visual search's time in cv::BFMatcher (docs/BENCHMARKS.md).
__attribute__((target("avx2,fma"))) void two_nearest_avx2(const cv::Mat& image,
                                                          const cv::Mat& training,
                                                          std::vector<TwoNearest>& out) {
  const int n = image.rows, m = training.rows;
  const int m_pairs = m - m % 2;
  int q = 0;
  for (; q + 4 <= n; q += 4) {
    const float* a[4] = {image.ptr<float>(q), image.ptr<float>(q + 1), image.ptr<float>(q + 2),
                         image.ptr<float>(q + 3)};
    for (int t = 0; t < m_pairs; t += 2) {
      const float* b0 = training.ptr<float>(t);
      const float* b1 = training.ptr<float>(t + 1);
      __m256 acc0[4], acc1[4];
      for (int i = 0; i < 4; ++i) acc0[i] = acc1[i] = _mm256_setzero_ps();
      for (int k = 0; k < kSiftDims; k += 8) {
        const __m256 t0 = _mm256_loadu_ps(b0 + k), t1 = _mm256_loadu_ps(b1 + k);
        for (int i = 0; i < 4; ++i) {
          const __m256 x = _mm256_loadu_ps(a[i] + k);
          const __m256 d0 = _mm256_sub_ps(x, t0), d1 = _mm256_sub_ps(x, t1);
          acc0[i] = _mm256_fmadd_ps(d0, d0, acc0[i]);
          acc1[i] = _mm256_fmadd_ps(d1, d1, acc1[i]);
        }
      }
      // Four horizontal sums at once: [sum acc[0], sum acc[1], sum acc[2], sum acc[3]].
      alignas(16) float s0[4], s1[4];
      const __m256 h0 =
          _mm256_hadd_ps(_mm256_hadd_ps(acc0[0], acc0[1]), _mm256_hadd_ps(acc0[2], acc0[3]));
      const __m256 h1 =
          _mm256_hadd_ps(_mm256_hadd_ps(acc1[0], acc1[1]), _mm256_hadd_ps(acc1[2], acc1[3]));
      _mm_store_ps(s0, _mm_add_ps(_mm256_castps256_ps128(h0), _mm256_extractf128_ps(h0, 1)));
      _mm_store_ps(s1, _mm_add_ps(_mm256_castps256_ps128(h1), _mm256_extractf128_ps(h1, 1)));
      for (int i = 0; i < 4; ++i) {
        out[q + i].offer(t, s0[i]);
        out[q + i].offer(t + 1, s1[i]);
      }
    }
    for (int i = 0; i < 4; ++i) offer_all_avx2(a[i], training, m_pairs, out[q + i]);
  }
  for (; q < n; ++q) offer_all_avx2(image.ptr<float>(q), training, 0, out[q]);
}

std::vector<TwoNearest> two_nearest(const cv::Mat& image, const cv::Mat& training) {
  std::vector<TwoNearest> out(static_cast<size_t>(image.rows));
  if (image.type() == CV_32F && training.type() == CV_32F && image.cols == kSiftDims &&
      training.cols == kSiftDims && __builtin_cpu_supports("avx2") &&
      __builtin_cpu_supports("fma")) {
    two_nearest_avx2(image, training, out);
    return out;
  }
  cv::BFMatcher matcher(cv::NORM_L2SQR);
  std::vector<std::vector<cv::DMatch>> knn;
  matcher.knnMatch(image, training, knn, 2);
  for (const auto& k : knn) {
    for (const auto& d : k) out[static_cast<size_t>(d.queryIdx)].offer(d.trainIdx, d.distance);
  }
  return out;
}

}  // namespace

std::vector<SiftMatch> match_sift(const SiftFeatures& training, const SiftFeatures& image,
                                  double ratio) {
  std::vector<SiftMatch> out;
  if (training.size() < 2 || image.size() == 0) return out;
  const std::vector<TwoNearest> nearest = two_nearest(image.descriptors, training.descriptors);
  std::map<int, SiftMatch> best_per_training;
  for (size_t q = 0; q < nearest.size(); ++q) {
    const TwoNearest& n = nearest[q];
    // Lowe's ratio on distances, not squared distances.
    const float d1 = std::sqrt(n.d1), d2 = std::sqrt(n.d2);
    if (n.first < 0 || !(d1 < ratio * d2)) continue;
    const cv::KeyPoint& t = training.keypoints[static_cast<size_t>(n.first)];
    const cv::KeyPoint& i = image.keypoints[q];
    SiftMatch s{t.pt, i.pt, t.size, i.size, d1};
    auto it = best_per_training.find(n.first);
    if (it == best_per_training.end() || it->second.descriptor_distance > s.descriptor_distance) {
      best_per_training[n.first] = s;
    }
  }
  out.reserve(best_per_training.size());
  for (const auto& [idx, s] : best_per_training) out.push_back(s);
  return out;
}

}  // namespace lookout::vision
