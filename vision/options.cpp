#include "vision/options.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>

#include <opencv2/core.hpp>

#include "common/yaml_reader.hpp"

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
  require_range("hypothesis_strongest_fraction", hypothesis_strongest_fraction, 0.0, 1.0);
  require_range("hypothesis_frame_weight", hypothesis_frame_weight, 0.0, 1000.0);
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
  require_range("rfch.fields.intensity_weight", f.intensity_weight, 0.0, 100.0);
  require_range("rfch.clusters", rfch.clusters, 2, 255);
  require_range("rfch.kmeans_attempts", rfch.kmeans_attempts, 1, 20);
  require_range("rfch.kmeans_iterations", rfch.kmeans_iterations, 1, 1000);
  require_range("rfch.max_training_samples", rfch.max_training_samples, 100, 10000000);
  require_range("rfch.rejection_quantile", rfch.rejection_quantile, 0.5, 1.0);
  require_range("rfch.rejection_factor", rfch.rejection_factor, 0.1, 10.0);
  require_range("rfch.radius_px", rfch.radius_px, 1, 64);
  require_range("rfch.label_stride_px", rfch.label_stride_px, 1, std::min(8, rfch.radius_px));
  if (rfch.training_scales.empty() || rfch.training_scales.size() > 8) {
    throw std::invalid_argument("vision option 'rfch.training_scales' must hold 1 to 8 scales");
  }
  for (double s : rfch.training_scales) require_range("rfch.training_scales[]", s, 0.05, 4.0);
  if (rfch.training_gains.empty() || rfch.training_gains.size() > 4) {
    throw std::invalid_argument("vision option 'rfch.training_gains' must hold 1 to 4 gains");
  }
  for (double g : rfch.training_gains) require_range("rfch.training_gains[]", g, 0.3, 2.0);
  if (rfch.scale_mass_tolerance != 0.0) {
    require_range("rfch.scale_mass_tolerance", rfch.scale_mass_tolerance, 1.0, 1000.0);
  }
  require_range("rfch.background_weight", rfch.background_weight, 0.0, 1000.0);
  require_range("rfch.frame_background_weight", rfch.frame_background_weight, 0.0, 1000.0);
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
  require_range("association_peak_fraction", association_peak_fraction, 0.0, 1.0);
  require_range("distance_label_fraction", distance_label_fraction, 0.0, 1.0);
  require_range("distance_vote_mass_cells", distance_vote_mass_cells, 0, 100);
  require_range("distance_vote_mass_max_box_cells", distance_vote_mass_max_box_cells, 0, 1000);
  require_range("distance_vote_mass_full_cell_vote", distance_vote_mass_full_cell_vote, 0.0, 1.0);
  require_range("distance_label_region_margin_cells", distance_label_region_margin_cells, -1, 1000);
  require_range("distance_vote_mass_background_quantile", distance_vote_mass_background_quantile,
                0.0, 0.99);
  require_range("sift_distance_window", sift_distance_window, 0.0, 100.0);
  require_range("sift_adequate_matches", sift_adequate_matches, 1, 10000);
  require_range("sift_rough_matches", sift_rough_matches, 1, sift_adequate_matches);
  require_range("confirm_max_disagreement", confirm_max_disagreement, 0.01, 10.0);
  require_range("sift_distance_below_magnification", sift_distance_below_magnification, 1.0, 100.0);
  require_range("middle_repeat_factor", middle_repeat_factor, 1.0, 10.0);
  require_range("recognition_skip_factor", recognition_skip_factor, 1.0, 10.0);
  require_range("retake_zoom_factor", retake_zoom_factor, 1.0, 100.0);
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
  require_range("recognition_min_matches", recognition_min_matches, 1, 10000);
  require_range("recognition_min_inliers", recognition_min_inliers, 4, 10000);
  require_range("recognition_min_outline_px", recognition_min_outline_px, 0.0, 1e7);
  require_range("recognition_max_outline_image_area", recognition_max_outline_image_area, 0.01,
                1e4);
  require_range("recognition_max_aspect_change", recognition_max_aspect_change, 1.0, 100.0);
  if (planned_reach_factor != 0.0)
    require_range("planned_reach_factor", planned_reach_factor, 1.0, 100.0);
  if (recognition_max_distance_ratio != 0.0) {
    require_range("recognition_max_distance_ratio", recognition_max_distance_ratio, 1.0, 100.0);
  }
  require_range("sift_distance_min_inliers", sift_distance_min_inliers, 1, 10000);
  require_range("floor_max_bottom_m", floor_max_bottom_m, 0.0, 10.0);
  require_range("floor_max_distance_change", floor_max_distance_change, 0.0, 10.0);
}

namespace {

// The options file through the project's YAML layer (common/yaml_reader.hpp): errors say
// "FILE:LINE: vision option 'KEY' ..." (OpenCV's own parser crashed and hung on malformed files).
class OptionsReader {
 public:
  explicit OptionsReader(const common::YamlReader& yaml) : yaml_(yaml) {}
  [[noreturn]] void fail(const YAML::Node& at, const std::string& key,
                         const std::string& what) const {
    throw std::invalid_argument(yaml_.file() + ":" + std::to_string(common::line_of(at)) +
                                ": vision option '" + key + "' " + what);
  }
  using Setter = std::function<void(const YAML::Node&, const std::string&)>;
  void read_map(const YAML::Node& node, const std::string& prefix,
                const std::map<std::string, Setter>& setters) const {
    if (!node.IsMap()) fail(node, prefix.empty() ? "(root)" : prefix, "must be a map");
    for (const auto& child : node) {
      if (!child.first.IsScalar()) fail(child.first, prefix, "has a key that is not a name");
      const std::string key = prefix + child.first.Scalar();
      const auto it = setters.find(child.first.Scalar());
      if (it == setters.end()) fail(child.first, key, "is not a known option");
      it->second(child.second, key);
    }
  }
  Setter real(double& out) const {
    return [this, &out](const YAML::Node& n, const std::string& key) {
      if (!n.IsScalar() || !YAML::convert<double>::decode(n, out) || !std::isfinite(out)) {
        fail(n, key, "must be a number");
      }
    };
  }
  Setter integer(int& out) const {
    return [this, &out](const YAML::Node& n, const std::string& key) {
      if (!n.IsScalar() || !YAML::convert<int>::decode(n, out)) fail(n, key, "must be an integer");
    };
  }
  // 0 or 1, as OpenCV's files write booleans; true and false too.
  Setter boolean(bool& out) const {
    return [this, &out](const YAML::Node& n, const std::string& key) {
      const std::string v = n.IsScalar() ? n.Scalar() : "";
      if (v == "1" || v == "true") {
        out = true;
      } else if (v == "0" || v == "false") {
        out = false;
      } else {
        fail(n, key, "must be 0 or 1");
      }
    };
  }
  Setter reals(std::vector<double>& out) const {
    return [this, &out](const YAML::Node& n, const std::string& key) {
      if (!n.IsSequence() || n.size() > 64) fail(n, key, "must be a sequence of up to 64 numbers");
      out.clear();
      for (const auto& v : n) {
        double x = 0;
        if (!v.IsScalar() || !YAML::convert<double>::decode(v, x) || !std::isfinite(x)) {
          fail(v, key, "must be a sequence of numbers");
        }
        out.push_back(x);
      }
    };
  }

 private:
  const common::YamlReader& yaml_;
};

}  // namespace

VisionOptions load_vision_options(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(file + ": cannot open vision options");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  // OpenCV's FileStorage writes a "%YAML:1.0" line that is not YAML: read it as a comment (the
  // line numbers stay those of the file).
  if (yaml.rfind("%YAML:", 0) == 0) yaml.insert(0, "#");
  const common::YamlReader yaml_reader(file);
  YAML::Node root;
  try {
    root = common::YamlReader::parse(yaml, yaml_reader);
  } catch (const common::YamlError& e) {
    throw std::invalid_argument(std::string(e.what()) + " (vision options)");
  }
  VisionOptions o;
  const OptionsReader r(yaml_reader);
  auto& f = o.rfch.fields;
  const std::map<std::string, OptionsReader::Setter> fields{
      {"normalized_colour", r.boolean(f.normalized_colour)},
      {"intensity", r.boolean(f.intensity)},
      {"intensity_weight", r.real(f.intensity_weight)},
      {"gradient_magnitude", r.boolean(f.gradient_magnitude)},
      {"laplacian", r.boolean(f.laplacian)},
      {"scales_px", r.reals(f.scales_px)},
      {"derivative_weight", r.real(f.derivative_weight)}};
  const std::map<std::string, OptionsReader::Setter> rfch{
      {"fields",
       [&](const YAML::Node& n, const std::string& key) { r.read_map(n, key + ".", fields); }},
      {"clusters", r.integer(o.rfch.clusters)},
      {"kmeans_attempts", r.integer(o.rfch.kmeans_attempts)},
      {"kmeans_iterations", r.integer(o.rfch.kmeans_iterations)},
      {"max_training_samples", r.integer(o.rfch.max_training_samples)},
      {"rejection_quantile", r.real(o.rfch.rejection_quantile)},
      {"rejection_factor", r.real(o.rfch.rejection_factor)},
      {"training_scales", r.reals(o.rfch.training_scales)},
      {"training_gains", r.reals(o.rfch.training_gains)},
      {"best_training_scale", r.boolean(o.rfch.best_training_scale)},
      {"scale_mass_tolerance", r.real(o.rfch.scale_mass_tolerance)},
      {"background_weight", r.real(o.rfch.background_weight)},
      {"frame_background_weight", r.real(o.rfch.frame_background_weight)},
      {"radius_px", r.integer(o.rfch.radius_px)},
      {"label_stride_px", r.integer(o.rfch.label_stride_px)},
      {"normalize_by_smaller_mass", r.boolean(o.rfch.normalize_by_smaller_mass)}};
  const std::map<std::string, OptionsReader::Setter> threshold{
      {"positive_scales", r.reals(o.threshold.positive_scales)},
      {"positive_quantile", r.real(o.threshold.positive_quantile)},
      {"negative_quantile", r.real(o.threshold.negative_quantile)},
      {"blend", r.real(o.threshold.blend)}};
  const std::map<std::string, OptionsReader::Setter> top{
      {"image_width_px", r.integer(o.image_width_px)},
      {"image_height_px", r.integer(o.image_height_px)},
      {"hfov_at_1x_deg", r.real(o.hfov_at_1x_deg)},
      {"min_zoom", r.real(o.min_zoom)},
      {"max_zoom", r.real(o.max_zoom)},
      {"vote_cell_px", r.integer(o.vote_cell_px)},
      {"vote_window_cells", r.integer(o.vote_window_cells)},
      {"hypothesis_strongest_fraction", r.real(o.hypothesis_strongest_fraction)},
      {"hypothesis_frame_weight", r.real(o.hypothesis_frame_weight)},
      {"rfch",
       [&](const YAML::Node& n, const std::string& key) { r.read_map(n, key + ".", rfch); }},
      {"threshold",
       [&](const YAML::Node& n, const std::string& key) { r.read_map(n, key + ".", threshold); }},
      {"association_tolerance", r.real(o.association_tolerance)},
      {"association_peak_fraction", r.real(o.association_peak_fraction)},
      {"distance_label_fraction", r.real(o.distance_label_fraction)},
      {"distance_vote_mass_cells", r.integer(o.distance_vote_mass_cells)},
      {"distance_vote_mass_max_box_cells", r.integer(o.distance_vote_mass_max_box_cells)},
      {"distance_vote_mass_full_cell_vote", r.real(o.distance_vote_mass_full_cell_vote)},
      {"distance_label_region_margin_cells", r.integer(o.distance_label_region_margin_cells)},
      {"distance_vote_mass_background_quantile", r.real(o.distance_vote_mass_background_quantile)},
      {"sift_adequate_matches", r.integer(o.sift_adequate_matches)},
      {"sift_rough_matches", r.integer(o.sift_rough_matches)},
      {"confirm_rough_recognitions", r.boolean(o.confirm_rough_recognitions)},
      {"confirm_max_disagreement", r.real(o.confirm_max_disagreement)},
      {"sift_distance_inliers", r.boolean(o.sift_distance_inliers)},
      {"sift_distance_window", r.real(o.sift_distance_window)},
      {"sift_distance_below_magnification", r.real(o.sift_distance_below_magnification)},
      {"middle_repeat_factor", r.real(o.middle_repeat_factor)},
      {"recognition_skip_factor", r.real(o.recognition_skip_factor)},
      {"retake_zoom_factor", r.real(o.retake_zoom_factor)},
      {"max_middle_repeats", r.integer(o.max_middle_repeats)},
      {"window_removal_overlap", r.real(o.window_removal_overlap)},
      {"window_removal_hypothesis_ratio", r.real(o.window_removal_hypothesis_ratio)},
      {"middle_magnification_min", r.real(o.middle_magnification_min)},
      {"middle_magnification_max", r.real(o.middle_magnification_max)},
      {"training_fit_camera_image", r.boolean(o.training_fit_camera_image)},
      {"recognition_fraction", r.real(o.recognition_fraction)},
      {"sift_ratio", r.real(o.sift_ratio)},
      {"sift_coarse_frames", r.boolean(o.sift_coarse_frames)},
      {"sanity_check_factor", r.real(o.sanity_check_factor)},
      {"geometric_check", r.boolean(o.geometric_check)},
      {"ransac_reprojection_px", r.real(o.ransac_reprojection_px)},
      {"recognition_min_matches", r.integer(o.recognition_min_matches)},
      {"recognition_min_inliers", r.integer(o.recognition_min_inliers)},
      {"recognition_min_outline_px", r.real(o.recognition_min_outline_px)},
      {"recognition_max_outline_image_area", r.real(o.recognition_max_outline_image_area)},
      {"recognition_max_aspect_change", r.real(o.recognition_max_aspect_change)},
      {"recognition_max_distance_ratio", r.real(o.recognition_max_distance_ratio)},
      {"planned_reach_factor", r.real(o.planned_reach_factor)},
      {"sift_distance_min_inliers", r.integer(o.sift_distance_min_inliers)},
      {"floor_max_bottom_m", r.real(o.floor_max_bottom_m)},
      {"floor_max_distance_change", r.real(o.floor_max_distance_change)}};
  try {
    r.read_map(root, "", top);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(file + ": " + e.what() + " (vision options)");
  }
  try {
    o.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(file + ": " + e.what());
  }
  return o;
}

}  // namespace lookout::vision
