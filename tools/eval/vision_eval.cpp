#include "tools/eval/vision_eval.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "drivers/sim/camera.hpp"
#include "drivers/sim/ground_truth.hpp"
#include "drivers/sim/world.hpp"
#include "vision/distance.hpp"
#include "vision/object_database.hpp"
#include "vision/recognition.hpp"
#include "vision/rfch.hpp"
#include "vision/sift.hpp"
#include "vision/visual_search.hpp"

namespace lookout::tools {
namespace {

using namespace lookout::vision;
using cv::format;

struct Stats {
  std::vector<double> v;
  void add(double x) { v.push_back(x); }
  double mean() const {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? NAN : s / v.size();
  }
  double sd() const {
    if (v.size() < 2) return NAN;
    const double m = mean();
    double s = 0;
    for (double x : v) s += (x - m) * (x - m);
    return std::sqrt(s / (v.size() - 1));
  }
  double min() const { return v.empty() ? NAN : *std::min_element(v.begin(), v.end()); }
  double max() const { return v.empty() ? NAN : *std::max_element(v.begin(), v.end()); }
  double median() const {
    if (v.empty()) return NAN;
    auto c = v;
    std::sort(c.begin(), c.end());
    return c.size() % 2 ? c[c.size() / 2] : 0.5 * (c[c.size() / 2 - 1] + c[c.size() / 2]);
  }
  void merge(const Stats& o) { v.insert(v.end(), o.v.begin(), o.v.end()); }
};

// The simulator's PTZ camera behind the vision library's Camera interface.
class SimCamera : public Camera {
 public:
  SimCamera(const sim::CameraRenderer& r, sim::Pose2D robot, uint64_t seed)
      : renderer_(r), robot_(robot), seed_(seed) {}
  Frame capture(const CameraState& s) override {
    ++frames;
    sim::PtzPose ptz{s.pan_rad, s.tilt_rad, std::clamp(s.zoom, 1.0, 13.0)};
    return {renderer_.render(robot_, ptz, seed_ + frames), {ptz.pan, ptz.tilt, ptz.zoom}};
  }
  int frames = 0;

 private:
  const sim::CameraRenderer& renderer_;
  sim::Pose2D robot_;
  uint64_t seed_;
};

struct SearchRow {
  int searches = 0, found = 0, frames = 0;
  Stats position_error, distance_error;
};

// One object at one position (automatic threshold).
struct ObjectRow {
  int images = 0, strongest_on = 0;
  Stats rfch_err;  // over all its images
  void merge(const ObjectRow& o) {
    images += o.images;
    strongest_on += o.strongest_on;
    rfch_err.merge(o.rfch_err);
  }
};

struct Row {
  int images = 0;
  std::map<std::string, ObjectRow> by_object;
  // Per threshold variant (0 automatic, 1 hand-set).
  int hyps[2] = {0, 0}, false_hyps[2] = {0, 0}, detected[2] = {0, 0}, strongest_on[2] = {0, 0};
  Stats rfch, sift, rfch_err, sift_err;
  Stats rfch_err_on_object;              // images whose strongest hypothesis is on the object
  Stats sift_inliers, sift_inliers_err;  // median over homography inliers
  int both = 0, rfch_closer = 0;
  int recognized = 0, recognized_geo = 0;
  int false_recognitions = 0, false_recognitions_geo = 0, wrong_object_trials = 0;
  // Another world's images at the same distance, as the paper's figures count its whole set.
  void merge(const Row& o) {
    images += o.images;
    for (const auto& [name, b] : o.by_object) by_object[name].merge(b);
    for (int t = 0; t < 2; ++t) {
      hyps[t] += o.hyps[t];
      false_hyps[t] += o.false_hyps[t];
      detected[t] += o.detected[t];
      strongest_on[t] += o.strongest_on[t];
    }
    for (auto [a, b] : {std::pair{&rfch, &o.rfch},
                        {&sift, &o.sift},
                        {&rfch_err, &o.rfch_err},
                        {&sift_err, &o.sift_err},
                        {&rfch_err_on_object, &o.rfch_err_on_object},
                        {&sift_inliers, &o.sift_inliers},
                        {&sift_inliers_err, &o.sift_inliers_err}}) {
      a->merge(*b);
    }
    both += o.both;
    rfch_closer += o.rfch_closer;
    recognized += o.recognized;
    recognized_geo += o.recognized_geo;
    false_recognitions += o.false_recognitions;
    false_recognitions_geo += o.false_recognitions_geo;
    wrong_object_trials += o.wrong_object_trials;
  }
};

// A small line chart: x = distance 0.5..4 m, y in [0, y_max]; each series (colour, values,
// optional +- band) drawn as a polyline with markers, the legend in the top left.
struct Series {
  std::string name;
  cv::Scalar colour;
  std::vector<double> y, band;
};

// Points at distances `xs` (metres, one per value of each series).
void plot(const std::string& path, const std::string& title, const std::string& y_label,
          double y_max, const std::vector<double>& xs, const std::vector<Series>& series,
          bool diagonal = false) {
  const int w = 640, h = 420, left = 60, right = 20, top = 40, bottom = 50;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar::all(255));
  auto px = [&](double x, double y) {
    return cv::Point(
        static_cast<int>(left + (x - 0.5) / 3.5 * (w - left - right)),
        static_cast<int>(h - bottom - std::clamp(y / y_max, 0.0, 1.0) * (h - top - bottom)));
  };
  cv::rectangle(img, px(0.5, y_max), px(4.0, 0), cv::Scalar::all(0));
  for (int i = 1; i <= 8; ++i) {
    const double x = 0.5 * i;
    cv::line(img, px(x, 0), px(x, 0) + cv::Point(0, 5), cv::Scalar::all(0));
    cv::putText(img, cv::format("%.1f", x), px(x, 0) + cv::Point(-10, 20), cv::FONT_HERSHEY_SIMPLEX,
                0.4, cv::Scalar::all(0));
  }
  for (int i = 0; i <= 4; ++i) {
    const double y = y_max * i / 4;
    cv::putText(img, cv::format(y_max >= 10 ? "%.0f" : "%.1f", y), px(0.5, y) + cv::Point(-45, 4),
                cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar::all(0));
  }
  cv::putText(img, title, {left, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar::all(0));
  cv::putText(img, "distance (m); y: " + y_label, {left, h - 12}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
              cv::Scalar::all(0));
  if (diagonal) cv::line(img, px(0.5, 0.5), px(4.0, 4.0), cv::Scalar::all(160), 1, cv::LINE_AA);
  for (size_t k = 0; k < series.size(); ++k) {
    const Series& sr = series[k];
    std::vector<cv::Point> pts;
    for (size_t i = 0; i < sr.y.size(); ++i) {
      if (!std::isfinite(sr.y[i])) continue;
      const double x = xs[i] + 0.04 * (static_cast<double>(k) - 0.5);
      pts.push_back(px(x, sr.y[i]));
      cv::circle(img, pts.back(), 3, sr.colour, cv::FILLED, cv::LINE_AA);
      if (i < sr.band.size() && std::isfinite(sr.band[i])) {
        cv::line(img, px(x, sr.y[i] - sr.band[i]), px(x, sr.y[i] + sr.band[i]), sr.colour, 1);
      }
    }
    cv::polylines(img, pts, false, sr.colour, 2, cv::LINE_AA);
    cv::putText(img, sr.name, {left + 10, top + 18 + 18 * static_cast<int>(k)},
                cv::FONT_HERSHEY_SIMPLEX, 0.45, sr.colour, 1, cv::LINE_AA);
  }
  if (!cv::imwrite(path, img))
    throw std::runtime_error("lookout eval vision: cannot write " + path);
}

// Backgrounds for the automatic threshold that appear in neither eval world.
const char* const kBackgrounds[] = {"graf1.png", "leuvenA.jpg",   "messi5.jpg",
                                    "stuff.jpg", "HappyFish.jpg", "butterfly.jpg"};

// NaN (no value) as JSON null.
nlohmann::json number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json stats_json(const Stats& s) {
  return {{"n", s.v.size()},        {"mean", number(s.mean())}, {"sd", number(s.sd())},
          {"min", number(s.min())}, {"max", number(s.max())},   {"median", number(s.median())}};
}

double percent(int part, int whole) {
  return whole > 0 ? 100.0 * part / whole : NAN;
}

void validate(const VisionEvalConfig& c) {
  if (c.worlds.empty()) throw std::invalid_argument("lookout eval vision: no world to evaluate");
  if (c.nodes.empty()) throw std::invalid_argument("lookout eval vision: no node (distance)");
  for (int n : c.nodes) {
    if (n < 1 || n > 8) {
      throw std::invalid_argument("lookout eval vision: node " + std::to_string(n) +
                                  " is not one of the eval worlds' nodes 1..8");
    }
  }
  if (c.images_per_position < 1 || c.images_per_position > 100) {
    throw std::invalid_argument("lookout eval vision: images per position must be in [1, 100]");
  }
  if (!(c.hand_threshold >= 0.0 && c.hand_threshold <= 1.0)) {
    throw std::invalid_argument("lookout eval vision: hand-set threshold must be in [0, 1]");
  }
  c.options.validate();
}

cv::Mat load_photo(const std::filesystem::path& dir, const std::string& name) {
  const std::filesystem::path p = dir / name;
  cv::Mat m = cv::imread(p.string(), cv::IMREAD_COLOR);
  if (m.empty()) throw std::runtime_error("lookout eval vision: cannot read photo " + p.string());
  return m;
}

sim::World load(const VisionEvalConfig& c, const std::string& name) {
  const std::filesystem::path p = c.worlds_dir / (name + ".yaml");
  try {
    return sim::load_world(p.string());
  } catch (const std::exception& e) {
    throw std::runtime_error("lookout eval vision: " + p.string() + ": " + e.what());
  }
}

}  // namespace

void run_vision_eval(const VisionEvalConfig& config, std::ostream& out, std::ostream& progress) {
  validate(config);
  const VisionOptions& options = config.options;
  const auto started = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  };
  nlohmann::json json;
  json["hand_threshold"] = config.hand_threshold;
  json["images_per_position"] = config.images_per_position;
  json["seed"] = config.seed;
  json["options"] = {
      {"vote_cell_px", options.vote_cell_px},
      {"vote_window_cells", options.vote_window_cells},
      {"label_stride_px", options.rfch.label_stride_px},
      {"normalize_by_smaller_mass", options.rfch.normalize_by_smaller_mass},
      {"association_tolerance", options.association_tolerance},
      {"distance_label_fraction", options.distance_label_fraction},
      {"distance_vote_mass_cells", options.distance_vote_mass_cells},
      {"association_peak_fraction", options.association_peak_fraction},
      {"hypothesis_strongest_fraction", options.hypothesis_strongest_fraction},
      {"hypothesis_frame_weight", options.hypothesis_frame_weight},
      {"training_scales", options.rfch.training_scales},
      {"best_training_scale", options.rfch.best_training_scale},
      {"scale_mass_tolerance", options.rfch.scale_mass_tolerance},
      {"background_weight", options.rfch.background_weight},
      {"frame_background_weight", options.rfch.frame_background_weight},
      {"distance_vote_mass_max_box_cells", options.distance_vote_mass_max_box_cells},
      {"distance_vote_mass_full_cell_vote", options.distance_vote_mass_full_cell_vote},
      {"distance_label_region_margin_cells", options.distance_label_region_margin_cells}};
  out << format(
      "Options: vote cell %d px, window %d cells, label stride %d px, smaller-mass normalization "
      "%d, association tolerance %.2f, hypotheses from %.2f of the strongest (frame weight %g), "
      "RFCH training scales %zu%s\n\n",
      options.vote_cell_px, options.vote_window_cells, options.rfch.label_stride_px,
      static_cast<int>(options.rfch.normalize_by_smaller_mass), options.association_tolerance,
      options.hypothesis_strongest_fraction, options.hypothesis_frame_weight,
      options.rfch.training_scales.size(),
      options.rfch.best_training_scale ? " (best scale)" : " (averaged)");
  VisionOptions geometric = options;
  geometric.geometric_check = true;
  // The paper's SIFT median over all matches and the median over homography inliers, whatever
  // the options' default, so that both columns keep their meaning.
  VisionOptions paper_distance = options;
  paper_distance.sift_distance_inliers = false;
  VisionOptions inlier_distance = options;
  inlier_distance.sift_distance_inliers = true;
  const CameraModel camera_model(options);

  // Train from the texture photos of the first world (the same photos in both worlds).
  const sim::World train_world = load(config, config.worlds.front());
  for (const auto& name : config.objects) {
    if (train_world.find_object(name) == nullptr) {
      throw std::invalid_argument("lookout eval vision: no object '" + name + "' in " +
                                  config.worlds.front());
    }
  }
  auto selected = [&](const std::string& name) {
    return config.objects.empty() ||
           std::find(config.objects.begin(), config.objects.end(), name) != config.objects.end();
  };
  std::vector<cv::Mat> backgrounds;
  for (const char* p : kBackgrounds) backgrounds.push_back(load_photo(config.photos_dir, p));
  ObjectDatabase db;
  out << "## Trained objects (automatic thresholds)\n\n| object | training px | SIFT features | "
         "threshold |\n|---|---|---|---|\n";
  for (const auto& obj : train_world.objects) {
    if (!selected(obj.name)) continue;
    ObjectTrainingInput in;
    in.name = obj.name;
    in.image = obj.texture.texture->image();
    in.width_m = obj.box.width;
    in.height_m = obj.box.height;
    in.backgrounds = backgrounds;
    ObjectModel m = train_object(in, options);
    progress << format("[%5.1f s] trained %s: %zu SIFT features, threshold %.3f\n", elapsed(),
                       m.name.c_str(), m.sift.size(), m.threshold)
             << std::flush;
    out << format("| %s | %dx%d | %zu | %.3f |\n", m.name.c_str(), m.roi.width, m.roi.height,
                  m.sift.size(), m.threshold);
    json["objects"].push_back({{"name", m.name},
                               {"training_px", {m.roi.width, m.roi.height}},
                               {"sift_features", m.sift.size()},
                               {"threshold", m.threshold}});
    db.add(std::move(m));
  }
  out << format("\nHand-set threshold for comparison: %.2f for every object.\n",
                config.hand_threshold);

  // Every world's rows together: the paper's figures are over its whole set of images.
  std::map<int, Row> pooled;
  auto detection_table = [&](const std::map<int, Row>& rows) {
    out << "| distance m | images | hypotheses per image | false ratio | detected | strongest on "
           "object |\n|---|---|---|---|---|---|\n";
    for (const auto& [node, r] : rows) {
      out << format(
          "| %.1f | %d | %.1f / %.1f | %.0f%% / %.0f%% | %.0f%% / %.0f%% | %.0f%% / %.0f%% |\n",
          0.5 * node, r.images, double(r.hyps[0]) / r.images, double(r.hyps[1]) / r.images,
          100.0 * r.false_hyps[0] / std::max(1, r.hyps[0]),
          100.0 * r.false_hyps[1] / std::max(1, r.hyps[1]), 100.0 * r.detected[0] / r.images,
          100.0 * r.detected[1] / r.images, 100.0 * r.strongest_on[0] / r.images,
          100.0 * r.strongest_on[1] / r.images);
    }
  };
  auto position_json = [&](int node, const Row& r) {
    nlohmann::json by_object = nlohmann::json::object();
    for (const auto& [name, b] : r.by_object) {
      by_object[name] = {{"images", b.images},
                         {"strongest_on_object", b.strongest_on},
                         {"rfch_relative_error", stats_json(b.rfch_err)}};
    }
    return nlohmann::json{
        {"distance_m", 0.5 * node},
        {"images", r.images},
        {"hypotheses", {r.hyps[0], r.hyps[1]}},
        {"false_hypotheses", {r.false_hyps[0], r.false_hyps[1]}},
        {"detected", {r.detected[0], r.detected[1]}},
        {"strongest_on_object", {r.strongest_on[0], r.strongest_on[1]}},
        {"by_object", by_object},
        {"rfch_distance_m", stats_json(r.rfch)},
        {"rfch_relative_error", stats_json(r.rfch_err)},
        {"sift_distance_m", stats_json(r.sift)},
        {"sift_relative_error", stats_json(r.sift_err)},
        {"rfch_relative_error_strongest_on_object", stats_json(r.rfch_err_on_object)},
        {"sift_inliers_distance_m", stats_json(r.sift_inliers)},
        {"sift_inliers_relative_error", stats_json(r.sift_inliers_err)},
        {"both_estimates", r.both},
        {"rfch_closer", r.rfch_closer},
        {"recognized", r.recognized},
        {"recognized_geometric", r.recognized_geo},
        {"wrong_object_trials", r.wrong_object_trials},
        {"false_recognitions", r.false_recognitions},
        {"false_recognitions_geometric", r.false_recognitions_geo}};
  };
  // Figures 9 and 10, and the estimators beyond the paper.
  auto distance_tables = [&](const std::map<int, Row>& rows) {
    out << "\nDistance estimates at 1x (Figures 9 and 10): RFCH from the strongest hypothesis "
           "(automatic threshold), SIFT (the paper's median over all matches) when >= 4 matches. "
           "mean +- sd [min, max] in metres; "
           "median relative error; RFCH closer: share of images with both estimates where "
           "RFCH's error is smaller.\n\n";
    out << "| distance m | RFCH n | RFCH m | RFCH median err | SIFT n | SIFT m | SIFT median err "
           "| RFCH closer |\n|---|---|---|---|---|---|---|---|\n";
    for (const auto& [node, r] : rows) {
      out << format(
          "| %.1f | %zu | %.2f +- %.2f [%.2f, %.2f] | %.0f%% | %zu | %.2f +- %.2f [%.2f, %.2f] | "
          "%.0f%% | %.0f%% (%d) |\n",
          0.5 * node, r.rfch.v.size(), r.rfch.mean(), r.rfch.sd(), r.rfch.min(), r.rfch.max(),
          100 * r.rfch_err.median(), r.sift.v.size(), r.sift.mean(), r.sift.sd(), r.sift.min(),
          r.sift.max(), 100 * r.sift_err.median(), 100.0 * r.rfch_closer / std::max(1, r.both),
          r.both);
    }
    out << "\nBeyond the paper: the RFCH error over the images whose strongest hypothesis is on "
           "the object (the estimator itself, without detection's mistakes), and SIFT with the "
           "median over the matches that agree with one homography (sift_distance_inliers, the "
           "default, RANSAC "
        << options.ransac_reprojection_px << " px).\n\n";
    out << "| distance m | RFCH on object n | RFCH on object median err | SIFT inliers n | SIFT "
           "inliers m | SIFT inliers median err |\n|---|---|---|---|---|---|\n";
    for (const auto& [node, r] : rows) {
      out << format("| %.1f | %zu | %.0f%% | %zu | %.2f +- %.2f [%.2f, %.2f] | %.0f%% |\n",
                    0.5 * node, r.rfch_err_on_object.v.size(), 100 * r.rfch_err_on_object.median(),
                    r.sift_inliers.v.size(), r.sift_inliers.mean(), r.sift_inliers.sd(),
                    r.sift_inliers.min(), r.sift_inliers.max(), 100 * r.sift_inliers_err.median());
    }
  };
  // The figures' PNG plots of `rows`, named after `name` in config.png_dir.
  auto plots = [&](const std::map<int, Row>& rows, const std::string& name) {
    std::filesystem::create_directories(config.png_dir);
    Series false_ratio{"false hypotheses (automatic)", {0, 0, 200}, {}, {}};
    Series detected{"detected (automatic)", {0, 140, 0}, {}, {}};
    Series strongest{"strongest on object (automatic)", {200, 0, 0}, {}, {}};
    Series rfch{"RFCH mean +- sd", {0, 0, 200}, {}, {}},
        sift{"SIFT mean +- sd", {200, 0, 0}, {}, {}};
    Series rfch_closer{"RFCH closer", {0, 0, 200}, {}, {}};
    std::vector<double> xs;
    for (const auto& [node, r] : rows) {
      xs.push_back(0.5 * node);
      false_ratio.y.push_back(percent(r.false_hyps[0], r.hyps[0]));
      detected.y.push_back(percent(r.detected[0], r.images));
      strongest.y.push_back(percent(r.strongest_on[0], r.images));
      rfch.y.push_back(r.rfch.mean());
      rfch.band.push_back(r.rfch.sd());
      sift.y.push_back(r.sift.mean());
      sift.band.push_back(r.sift.sd());
      rfch_closer.y.push_back(percent(r.rfch_closer, r.both));
    }
    const std::string base = (config.png_dir / name).string();
    plot(base + "_detection.png", name + ": Figures 7 and 8", "percent", 100, xs,
         {false_ratio, detected, strongest});
    plot(base + "_distance.png", name + ": Figure 9 (grey: truth)", "estimate (m)", 6.5, xs,
         {rfch, sift}, true);
    plot(base + "_closer.png", name + ": Figure 10", "percent of images", 100, xs, {rfch_closer});
  };
  for (const std::string& world_name : config.worlds) {
    const sim::World world = load(config, world_name);
    sim::CameraRenderer renderer(world, world.camera);
    const auto truths = sim::ground_truth(world);
    std::map<int, Row> rows;
    std::map<int, SearchRow> search_rows;
    cv::RNG rng(20260613 + config.seed);
    cv::RNG search_rng(7 + config.seed);  // separate, so quick runs perturb the images the same way
    // The renderer's noise seed of an image (or of a search's first frame).
    auto noise_seed = [&](uint64_t image) { return config.seed * 1000003 + image; };
    for (int node : config.nodes) {
      const sim::NavNode* n = world.graph.find(node);
      if (n == nullptr) {
        throw std::runtime_error("lookout eval vision: " + world_name + " has no node " +
                                 std::to_string(node));
      }
      for (size_t oi = 0; oi < world.objects.size(); ++oi) {
        if (db.find(world.objects[oi].name) == nullptr) continue;
        const ObjectModel& model = db.get(world.objects[oi].name);
        const Eigen::Vector3d fc = truths[oi].front_centre;
        // As in the paper, the object stands at the distance in front of the camera: the robot
        // at the node's distance from the objects' plane, facing the object. From the node
        // itself (config.from_nodes) the outer objects are seen up to 63 degrees off their
        // normal at 0.5 m, and their foreshortened width reads as a larger distance.
        const sim::Pose2D robot{n->position.x(), config.from_nodes ? n->position.y() : fc.y(), 0.0};
        const Eigen::Vector3d optical = renderer.optical_centre(robot);
        const Eigen::Vector3d d = fc - optical;
        const double truth_m = d.norm();
        Row& row = rows[node];
        const int hyps_before = row.hyps[0], detected_before = row.detected[0];
        for (int rep = 0; rep < config.images_per_position; ++rep) {
          const double jitter = 1.5 * std::numbers::pi / 180.0;
          sim::PtzPose ptz;
          ptz.pan = std::atan2(d.y(), d.x()) + rng.uniform(-jitter, jitter);
          ptz.tilt = std::atan2(d.z(), std::hypot(d.x(), d.y())) + rng.uniform(-jitter, jitter);
          ptz.zoom = 1.0;
          cv::Mat labels;
          const cv::Mat image = renderer.render(
              robot, ptz, noise_seed(static_cast<uint64_t>(node * 1000 + oi * 10 + rep)), &labels);
          const cv::Mat on_object = labels == static_cast<int>(oi);
          ++row.images;
          ObjectRow& object_row = row.by_object[model.name];
          ++object_row.images;
          const VoteMatrix vm = compute_vote_matrix(image, model.rfch, options);
          const double thresholds[2] = {model.threshold, config.hand_threshold};
          std::optional<double> rfch_m;
          for (int t = 0; t < 2; ++t) {
            const auto hyps = object_hypotheses(vm, model.rfch, thresholds[t], options);
            bool any_true = false;
            for (size_t h = 0; h < hyps.size(); ++h) {
              const bool is_true =
                  cv::countNonZero(on_object(vm.cell_rect(hyps[h].row, hyps[h].col))) > 0;
              ++row.hyps[t];
              if (!is_true) ++row.false_hyps[t];
              any_true = any_true || is_true;
              if (h == 0 && is_true) ++row.strongest_on[t];
              if (h == 0 && is_true && t == 0) ++object_row.strongest_on;
            }
            if (any_true) ++row.detected[t];
            if (t == 0 && !hyps.empty()) {
              rfch_m =
                  estimate_distance_from_votes(vm, hyps[0], model.threshold, model.width_m,
                                               model.height_m, camera_model.hfov_rad(1), options)
                      .distance_m;
              row.rfch.add(*rfch_m);
              row.rfch_err.add(std::abs(*rfch_m - truth_m) / truth_m);
              object_row.rfch_err.add(std::abs(*rfch_m - truth_m) / truth_m);
              if (cv::countNonZero(on_object(vm.cell_rect(hyps[0].row, hyps[0].col))) > 0) {
                row.rfch_err_on_object.add(std::abs(*rfch_m - truth_m) / truth_m);
              }
            }
          }
          const SiftFeatures features = extract_sift(image);
          const auto matches = match_sift(model.sift, features, options.sift_ratio);
          const auto s =
              estimate_distance_from_sift(matches, model.width_m, model.roi.width, image.cols,
                                          camera_model.hfov_rad(1), paper_distance);
          if (s) {
            row.sift.add(s->distance_m);
            row.sift_err.add(std::abs(s->distance_m - truth_m) / truth_m);
          }
          if (const auto si =
                  estimate_distance_from_sift(matches, model.width_m, model.roi.width, image.cols,
                                              camera_model.hfov_rad(1), inlier_distance)) {
            row.sift_inliers.add(si->distance_m);
            row.sift_inliers_err.add(std::abs(si->distance_m - truth_m) / truth_m);
          }
          if (s && rfch_m) {
            ++row.both;
            if (std::abs(*rfch_m - truth_m) < std::abs(s->distance_m - truth_m)) ++row.rfch_closer;
          }
          if (config.quick) continue;
          // Recognition at 1x (skipping the sanity check, to measure SIFT alone), and false
          // recognitions of the objects that cover less than 1% of the frame.
          row.recognized +=
              recognize(image, 1, model, camera_model, options, &features, true).found;
          row.recognized_geo +=
              recognize(image, 1, model, camera_model, geometric, &features, true).found;
          for (size_t other = 0; other < world.objects.size(); ++other) {
            if (other == oi || db.find(world.objects[other].name) == nullptr) continue;
            if (cv::countNonZero(labels == static_cast<int>(other)) > 0.01 * labels.total()) {
              continue;
            }
            const ObjectModel& om = db.get(world.objects[other].name);
            ++row.wrong_object_trials;
            row.false_recognitions +=
                recognize(image, 1, om, camera_model, options, &features, true).found;
            row.false_recognitions_geo +=
                recognize(image, 1, om, camera_model, geometric, &features, true).found;
          }
        }
        std::string search_note;
        // The whole three-step search for this object, the camera pointed at it at 1x.
        if (!config.quick) {
          SimCamera cam(renderer, robot,
                        noise_seed(static_cast<uint64_t>(node * 100000 + oi * 1000)));
          const CameraState view{std::atan2(d.y(), d.x()) + search_rng.uniform(-0.02, 0.02),
                                 std::atan2(d.z(), std::hypot(d.x(), d.y())), 1.0};
          VisualSearch search(
              db, {model.name}, view, {robot.x, robot.y, robot.theta}, options,
              CameraMount{{world.camera.mount_forward, 0.0, world.camera.mount_height}});
          const auto found = run_visual_search(search, cam);
          SearchRow& sr = search_rows[node];
          ++sr.searches;
          sr.frames += cam.frames;
          if (!found.empty()) {
            ++sr.found;
            sr.position_error.add((found[0].position_m - fc).norm());
            sr.distance_error.add(std::abs(found[0].distance.distance_m - truth_m) / truth_m);
          }
          search_note =
              format(", search %s in %d frames", found.empty() ? "missed" : "found", cam.frames);
        }
        progress << format("[%5.1f s] %s %.1f m %s: %d images, %d hypotheses, detected in %d%s\n",
                           elapsed(), world_name.c_str(), truth_m, model.name.c_str(),
                           config.images_per_position, row.hyps[0] - hyps_before,
                           row.detected[0] - detected_before, search_note.c_str())
                 << std::flush;
      }
    }
    nlohmann::json& jw = json["worlds"][world_name];
    out << "\n## " << world_name << "\n\n";
    out << "Detection (Figures 7 and 8), automatic / hand-set threshold. False ratio: false "
           "hypotheses over all hypotheses; detected: images with at least one hypothesis on the "
           "object; strongest on object: images whose strongest hypothesis overlaps the "
           "object.\n\n";
    detection_table(rows);
    for (const auto& [node, r] : rows) pooled[node].merge(r);
    distance_tables(rows);
    out << "\nBy object (automatic threshold): images whose strongest hypothesis is on the object, "
           "and the RFCH median error over all its images with a hypothesis.\n\n| object |";
    for (const auto& [node, r] : rows) out << format(" %.1f m |", 0.5 * node);
    out << "\n|---|";
    for (size_t i = 0; i < rows.size(); ++i) out << "---|";
    out << "\n";
    for (const auto& o : world.objects) {
      if (db.find(o.name) == nullptr) continue;
      out << "| " << o.name << " |";
      for (const auto& [node, r] : rows) {
        const auto it = r.by_object.find(o.name);
        if (it == r.by_object.end() || it->second.images == 0) {
          out << " - |";
          continue;
        }
        const ObjectRow& b = it->second;
        out << format(
            " %.0f%% / %s |", 100.0 * b.strongest_on / b.images,
            b.rfch_err.v.empty() ? "-" : format("%.0f%%", 100 * b.rfch_err.median()).c_str());
      }
      out << "\n";
    }
    for (const auto& [node, r] : rows) jw["positions"].push_back(position_json(node, r));
    if (!config.quick) {
      out << "\nSIFT recognition at 1x without zooming (sanity check skipped): recognized = "
             "target object found; false = another object (under 1% of the frame) reported "
             "found; without / with the geometric check.\n\n| distance m | recognized | false "
             "recognitions |\n|---|---|---|\n";
      for (const auto& [node, r] : rows) {
        out << format("| %.1f | %.0f%% / %.0f%% | %d / %d of %d |\n", 0.5 * node,
                      100.0 * r.recognized / r.images, 100.0 * r.recognized_geo / r.images,
                      r.false_recognitions, r.false_recognitions_geo, r.wrong_object_trials);
      }
      out << "\nThe three-step search (initial, middle, final; this library's VisualSearch) for "
             "one object, the simulated camera pointed at it at 1x: found share, frames per "
             "search, median position error of the found object's front face and median "
             "relative distance error.\n\n| distance m | searches | found | frames per search | "
             "median position error m | median distance error |\n|---|---|---|---|---|---|\n";
      for (const auto& [node, r] : search_rows) {
        out << format("| %.1f | %d | %.0f%% | %.1f | %.3f | %.0f%% |\n", 0.5 * node, r.searches,
                      100.0 * r.found / r.searches, double(r.frames) / r.searches,
                      r.position_error.median(), 100 * r.distance_error.median());
        jw["searches"].push_back({{"distance_m", 0.5 * node},
                                  {"searches", r.searches},
                                  {"found", r.found},
                                  {"frames", r.frames},
                                  {"position_error_m", stats_json(r.position_error)},
                                  {"distance_relative_error", stats_json(r.distance_error)}});
      }
    }
    if (!config.png_dir.empty()) plots(rows, world_name);
    out << std::flush;
  }
  if (config.worlds.size() > 1) {
    out << "\n## Both backgrounds\n\nThe images of every world together, as the paper's "
           "Figures 7 to 10 count its set of test images. Detection, automatic / hand-set "
           "threshold:\n\n";
    detection_table(pooled);
    distance_tables(pooled);
    for (const auto& [node, r] : pooled) {
      json["both_backgrounds"]["positions"].push_back(position_json(node, r));
    }
    if (!config.png_dir.empty()) plots(pooled, "both_backgrounds");
    out << std::flush;
  }
  if (!config.json_file.empty()) {
    std::ofstream f(config.json_file);
    f << json.dump(2) << "\n";
    if (!f) {
      throw std::runtime_error("lookout eval vision: cannot write " + config.json_file.string());
    }
  }
  progress << format("[%5.1f s] done\n", elapsed()) << std::flush;
}

}  // namespace lookout::tools
