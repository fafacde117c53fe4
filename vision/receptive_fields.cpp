#include "vision/receptive_fields.hpp"

#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "vision/camera_image.hpp"

namespace lookout::vision {
namespace {

cv::Mat to_bgr_float(const cv::Mat& image) {
  const cv::Mat bgr = camera_image_as(image, 3, "RFCH");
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

}  // namespace lookout::vision
