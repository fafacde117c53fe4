#include "vision/options.hpp"

#include <sstream>
#include <stdexcept>

namespace lookout::vision {
namespace {

template <typename T>
void require_range(const char* key, T value, T lo, T hi) {
  if (!(value >= lo && value <= hi)) {
    std::ostringstream msg;
    msg << "vision option '" << key << "' = " << value << " is out of range [" << lo << ", " << hi
        << "]";
    throw std::invalid_argument(msg.str());
  }
}

}  // namespace

void VisionOptions::validate() const {
  require_range("image_width_px", image_width_px, 16, 8192);
  require_range("image_height_px", image_height_px, 16, 8192);
  require_range("hfov_at_1x_deg", hfov_at_1x_deg, 1.0, 170.0);
  require_range("min_zoom", min_zoom, 1.0, 100.0);
  require_range("max_zoom", max_zoom, min_zoom, 100.0);
  require_range("vote_cell_px", vote_cell_px, 2, 200);
  require_range("vote_window_cells", vote_window_cells, 1, 15);
  if (vote_window_cells % 2 == 0) {
    throw std::invalid_argument("vision option 'vote_window_cells' must be odd, in [1, 15]");
  }
  const auto& f = rfch.fields;
  if (!f.normalized_colour && !f.intensity && !f.gradient_magnitude && !f.laplacian) {
    throw std::invalid_argument(
        "vision option 'rfch.fields' must enable at least one of normalized_colour, intensity, "
        "gradient_magnitude, laplacian");
  }
  if (f.scales_px.empty() || f.scales_px.size() > 4) {
    throw std::invalid_argument("vision option 'rfch.fields.scales_px' must hold 1 to 4 scales");
  }
  for (double s : f.scales_px) require_range("rfch.fields.scales_px[]", s, 0.3, 16.0);
  require_range("rfch.fields.derivative_weight", f.derivative_weight, 0.0, 100.0);
  require_range("rfch.clusters", rfch.clusters, 2, 255);
  require_range("rfch.kmeans_attempts", rfch.kmeans_attempts, 1, 20);
  require_range("rfch.kmeans_iterations", rfch.kmeans_iterations, 1, 1000);
  require_range("rfch.max_training_samples", rfch.max_training_samples, 100, 10000000);
  require_range("rfch.rejection_quantile", rfch.rejection_quantile, 0.5, 1.0);
  require_range("rfch.rejection_factor", rfch.rejection_factor, 0.1, 10.0);
  require_range("rfch.radius_px", rfch.radius_px, 1, 64);
  if (rfch.training_scales.empty() || rfch.training_scales.size() > 8) {
    throw std::invalid_argument("vision option 'rfch.training_scales' must hold 1 to 8 scales");
  }
  for (double s : rfch.training_scales) require_range("rfch.training_scales[]", s, 0.05, 4.0);
  if (threshold.positive_scales.empty()) {
    throw std::invalid_argument("vision option 'threshold.positive_scales' must not be empty");
  }
  for (double s : threshold.positive_scales) {
    require_range("threshold.positive_scales[]", s, 0.05, 4.0);
  }
  require_range("threshold.positive_quantile", threshold.positive_quantile, 0.0, 1.0);
  require_range("threshold.negative_quantile", threshold.negative_quantile, 0.0, 1.0);
  require_range("threshold.blend", threshold.blend, 0.0, 1.0);
  require_range("association_tolerance", association_tolerance, 0.0, 1.0);
  require_range("sift_adequate_matches", sift_adequate_matches, 1, 10000);
  require_range("sift_rough_matches", sift_rough_matches, 1, sift_adequate_matches);
  require_range("sift_distance_below_magnification", sift_distance_below_magnification, 1.0, 100.0);
  require_range("middle_repeat_factor", middle_repeat_factor, 1.0, 10.0);
  require_range("recognition_skip_factor", recognition_skip_factor, 1.0, 10.0);
  require_range("max_middle_repeats", max_middle_repeats, 0, 10);
  require_range("window_removal_overlap", window_removal_overlap, 0.0, 1.0);
  require_range("window_removal_hypothesis_ratio", window_removal_hypothesis_ratio, 1.0, 1000.0);
  require_range("middle_magnification_min", middle_magnification_min, 0.05, 1.0);
  require_range("middle_magnification_max", middle_magnification_max, middle_magnification_min,
                1.0);
  require_range("recognition_fraction", recognition_fraction, 0.0, 1.0);
  require_range("sift_ratio", sift_ratio, 0.1, 1.0);
  require_range("sanity_check_factor", sanity_check_factor, 0.0, 10.0);
  require_range("ransac_reprojection_px", ransac_reprojection_px, 0.1, 100.0);
}

}  // namespace lookout::vision
