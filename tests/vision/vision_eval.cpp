// The paper's vision evaluation (sections 4.1 and 4.2) on the simulator's eval_wall and
// eval_office worlds: five objects, eight distances (0.5 m to 4 m, the worlds' nodes 1..8), five
// perturbed images per position (pan/tilt jitter, sensor noise and lighting from the frame seed).
// Objects are trained from their texture photos (never from renders of the scene) with
// backgrounds that appear in neither world. Hypotheses are judged against the renderer's
// ground-truth object labels. Prints Markdown tables (docs/BENCHMARKS.md, "## Vision").
//
// Usage: vision_eval WORLD_DIR [hand=0.20] [window=1] [cell=15] [smaller_mass=0|1]
//                   [tolerance=0] [scales=1,0.5,0.25] [quick=1 (detection and distance tables
//                   only)]
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "drivers/sim/camera.hpp"
#include "drivers/sim/ground_truth.hpp"
#include "drivers/sim/world.hpp"
#include "tests/vision/vision_test_support.hpp"
#include "vision/distance.hpp"
#include "vision/recognition.hpp"
#include "vision/rfch.hpp"
#include "vision/sift.hpp"
#include "vision/visual_search.hpp"

using namespace lookout;
using namespace lookout::vision;

namespace {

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

struct Row {
  int images = 0;
  // Per threshold variant (0 automatic, 1 hand-set).
  int hyps[2] = {0, 0}, false_hyps[2] = {0, 0}, detected[2] = {0, 0}, strongest_on[2] = {0, 0};
  Stats rfch, sift, rfch_err, sift_err;
  int both = 0, rfch_closer = 0;
  int recognized = 0, recognized_geo = 0;
  int false_recognitions = 0, false_recognitions_geo = 0, wrong_object_trials = 0;
};

// A small line chart: x = distance 0.5..4 m, y in [0, y_max]; each series (colour, values,
// optional +- band) drawn as a polyline with markers, the legend in the top left.
struct Series {
  std::string name;
  cv::Scalar colour;
  std::vector<double> y, band;
};

void plot(const std::string& path, const std::string& title, const std::string& y_label,
          double y_max, const std::vector<Series>& series, bool diagonal = false) {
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
      const double x = 0.5 * (i + 1) + 0.04 * (static_cast<double>(k) - 0.5);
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
  if (!cv::imwrite(path, img)) std::fprintf(stderr, "cannot write %s\n", path.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr,
                 "usage: %s WORLD_DIR [hand=T] [window=N] [cell=PX] [smaller_mass=0|1] "
                 "[tolerance=F] [quick=1]\n",
                 argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  double hand_threshold = 0.20;
  bool quick = false;   // detection and distance tables only
  std::string png_dir;  // plots of Figures 7 to 10 when set
  VisionOptions options;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    const auto eq = a.find('=');
    const std::string key = a.substr(0, eq),
                      value = eq == std::string::npos ? "" : a.substr(eq + 1);
    if (key == "hand") {
      hand_threshold = std::stod(value);
    } else if (key == "window") {
      options.vote_window_cells = std::stoi(value);
    } else if (key == "cell") {
      options.vote_cell_px = std::stoi(value);
    } else if (key == "scales") {  // comma-separated RFCH training scales
      options.rfch.training_scales.clear();
      std::stringstream ss(value);
      std::string part;
      while (std::getline(ss, part, ',')) options.rfch.training_scales.push_back(std::stod(part));
    } else if (key == "stride") {
      options.rfch.label_stride_px = std::stoi(value);
    } else if (key == "tolerance") {
      options.association_tolerance = std::stod(value);
    } else if (key == "png") {
      png_dir = value;
    } else if (key == "quick") {
      quick = value == "1";
    } else if (key == "smaller_mass") {
      options.rfch.normalize_by_smaller_mass = value == "1";
    } else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  options.validate();
  std::printf(
      "Options: vote cell %d px, window %d cells, smaller-mass normalization %d, association "
      "tolerance %.2f, RFCH training scales %zu\n\n",
      options.vote_cell_px, options.vote_window_cells,
      static_cast<int>(options.rfch.normalize_by_smaller_mass), options.association_tolerance,
      options.rfch.training_scales.size());
  VisionOptions geometric = options;
  geometric.geometric_check = true;
  const CameraModel camera_model(options);

  // Train from the texture photos of the wall world (the same photos in both worlds).
  const sim::World train_world = sim::load_world(dir + "/eval_wall.yaml");
  std::vector<cv::Mat> backgrounds;
  for (const char* p :
       {"graf1.png", "leuvenA.jpg", "messi5.jpg", "stuff.jpg", "HappyFish.jpg", "butterfly.jpg"}) {
    backgrounds.push_back(testing::load_photo(p));
  }
  ObjectDatabase db;
  std::printf(
      "## Trained objects (automatic thresholds)\n\n| object | training px | SIFT "
      "features | threshold |\n|---|---|---|---|\n");
  for (const auto& obj : train_world.objects) {
    ObjectTrainingInput in;
    in.name = obj.name;
    in.image = obj.texture.texture->image();
    in.width_m = obj.box.width;
    in.height_m = obj.box.height;
    in.backgrounds = backgrounds;
    ObjectModel m = train_object(in, options);
    std::printf("| %s | %dx%d | %zu | %.3f |\n", m.name.c_str(), m.roi.width, m.roi.height,
                m.sift.size(), m.threshold);
    db.add(std::move(m));
  }
  std::printf("\nHand-set threshold for comparison: %.2f for every object.\n", hand_threshold);

  for (const char* world_name : {"eval_wall", "eval_office"}) {
    const sim::World world = sim::load_world(dir + "/" + world_name + ".yaml");
    sim::CameraRenderer renderer(world, world.camera);
    const auto truths = sim::ground_truth(world);
    std::map<int, Row> rows;
    std::map<int, SearchRow> search_rows;
    cv::RNG rng(20260613);
    cv::RNG search_rng(7);  // separate, so quick runs perturb the images the same way
    for (int node = 1; node <= 8; ++node) {
      const sim::NavNode* n = world.graph.find(node);
      const sim::Pose2D robot{n->position.x(), n->position.y(), 0.0};
      const Eigen::Vector3d optical = renderer.optical_centre(robot);
      for (size_t oi = 0; oi < world.objects.size(); ++oi) {
        const ObjectModel& model = db.get(world.objects[oi].name);
        const Eigen::Vector3d fc = truths[oi].front_centre;
        const Eigen::Vector3d d = fc - optical;
        const double truth_m = d.norm();
        Row& row = rows[node];
        for (int rep = 0; rep < 5; ++rep) {
          const double jitter = 1.5 * std::numbers::pi / 180.0;
          sim::PtzPose ptz;
          ptz.pan = std::atan2(d.y(), d.x()) + rng.uniform(-jitter, jitter);
          ptz.tilt = std::atan2(d.z(), std::hypot(d.x(), d.y())) + rng.uniform(-jitter, jitter);
          ptz.zoom = 1.0;
          cv::Mat labels;
          const cv::Mat image = renderer.render(
              robot, ptz, static_cast<uint64_t>(node * 1000 + oi * 10 + rep), &labels);
          const cv::Mat on_object = labels == static_cast<int>(oi);
          ++row.images;
          const VoteMatrix vm = compute_vote_matrix(image, model.rfch, options);
          const double thresholds[2] = {model.threshold, hand_threshold};
          for (int t = 0; t < 2; ++t) {
            const auto hyps = find_hypotheses(vm, thresholds[t]);
            bool any_true = false;
            for (size_t h = 0; h < hyps.size(); ++h) {
              const bool is_true =
                  cv::countNonZero(on_object(vm.cell_rect(hyps[h].row, hyps[h].col))) > 0;
              ++row.hyps[t];
              if (!is_true) ++row.false_hyps[t];
              any_true = any_true || is_true;
              if (h == 0 && is_true) ++row.strongest_on[t];
            }
            if (any_true) ++row.detected[t];
            if (t == 0 && !hyps.empty()) {
              const auto e = estimate_distance_from_votes(vm, hyps[0], model.threshold,
                                                          model.width_m, camera_model.hfov_rad(1),
                                                          options.association_tolerance);
              row.rfch.add(e.distance_m);
              row.rfch_err.add(std::abs(e.distance_m - truth_m) / truth_m);
            }
          }
          const SiftFeatures features = extract_sift(image);
          const auto matches = match_sift(model.sift, features, options.sift_ratio);
          const auto s = estimate_distance_from_sift(matches, model.width_m, model.roi.width,
                                                     image.cols, camera_model.hfov_rad(1), options);
          if (s) {
            row.sift.add(s->distance_m);
            row.sift_err.add(std::abs(s->distance_m - truth_m) / truth_m);
          }
          const auto hyps_auto = find_hypotheses(vm, model.threshold);
          if (s && !hyps_auto.empty()) {
            const double r = estimate_distance_from_votes(vm, hyps_auto[0], model.threshold,
                                                          model.width_m, camera_model.hfov_rad(1),
                                                          options.association_tolerance)
                                 .distance_m;
            ++row.both;
            if (std::abs(r - truth_m) < std::abs(s->distance_m - truth_m)) ++row.rfch_closer;
          }
          if (quick) continue;
          // Recognition at 1x (skipping the sanity check, to measure SIFT alone), and false
          // recognitions of the objects that cover less than 1% of the frame.
          row.recognized +=
              recognize(image, 1, model, camera_model, options, &features, true).found;
          row.recognized_geo +=
              recognize(image, 1, model, camera_model, geometric, &features, true).found;
          for (size_t other = 0; other < world.objects.size(); ++other) {
            if (other == oi) continue;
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
        // The whole three-step search for this object, the camera pointed at it at 1x.
        if (!quick) {
          SimCamera cam(renderer, robot, static_cast<uint64_t>(node * 100000 + oi * 1000));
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
        }
      }
    }
    std::printf("\n## %s\n\n", world_name);
    std::printf(
        "Detection (Figures 7 and 8), automatic / hand-set threshold. False ratio: false "
        "hypotheses over all hypotheses; detected: images with at least one hypothesis on the "
        "object; strongest on object: images whose strongest hypothesis overlaps the object.\n\n");
    std::printf(
        "| distance m | images | hypotheses per image | false ratio | detected | strongest on "
        "object |\n|---|---|---|---|---|---|\n");
    for (const auto& [node, r] : rows) {
      std::printf(
          "| %.1f | %d | %.1f / %.1f | %.0f%% / %.0f%% | %.0f%% / %.0f%% | %.0f%% / %.0f%% |\n",
          0.5 * node, r.images, double(r.hyps[0]) / r.images, double(r.hyps[1]) / r.images,
          100.0 * r.false_hyps[0] / std::max(1, r.hyps[0]),
          100.0 * r.false_hyps[1] / std::max(1, r.hyps[1]), 100.0 * r.detected[0] / r.images,
          100.0 * r.detected[1] / r.images, 100.0 * r.strongest_on[0] / r.images,
          100.0 * r.strongest_on[1] / r.images);
    }
    std::printf(
        "\nDistance estimates at 1x (Figures 9 and 10): RFCH from the strongest hypothesis "
        "(automatic threshold), SIFT when >= 4 matches. mean +- sd [min, max] in metres; median "
        "relative error; RFCH closer: share of images with both estimates where RFCH's error is "
        "smaller.\n\n");
    std::printf(
        "| distance m | RFCH n | RFCH m | RFCH median err | SIFT n | SIFT m | SIFT median err | "
        "RFCH closer |\n|---|---|---|---|---|---|---|---|\n");
    for (const auto& [node, r] : rows) {
      std::printf(
          "| %.1f | %zu | %.2f +- %.2f [%.2f, %.2f] | %.0f%% | %zu | %.2f +- %.2f [%.2f, %.2f] | "
          "%.0f%% | %.0f%% (%d) |\n",
          0.5 * node, r.rfch.v.size(), r.rfch.mean(), r.rfch.sd(), r.rfch.min(), r.rfch.max(),
          100 * r.rfch_err.median(), r.sift.v.size(), r.sift.mean(), r.sift.sd(), r.sift.min(),
          r.sift.max(), 100 * r.sift_err.median(), 100.0 * r.rfch_closer / std::max(1, r.both),
          r.both);
    }
    std::printf(
        "\nSIFT recognition at 1x without zooming (sanity check skipped): recognized = target "
        "object found; false = another object (under 1%% of the frame) reported found; without / "
        "with the geometric check.\n\n| distance m | recognized | false recognitions "
        "|\n|---|---|---|\n");
    for (const auto& [node, r] : rows) {
      std::printf("| %.1f | %.0f%% / %.0f%% | %d / %d of %d |\n", 0.5 * node,
                  100.0 * r.recognized / r.images, 100.0 * r.recognized_geo / r.images,
                  r.false_recognitions, r.false_recognitions_geo, r.wrong_object_trials);
    }
    std::printf(
        "\nThe three-step search (initial, middle, final; this library's VisualSearch) for one "
        "object, the simulated camera pointed at it at 1x: found share, frames per search, "
        "median position error of the found object's front face and median relative distance "
        "error.\n\n| distance m | searches | found | frames per search | median position error "
        "m | median distance error |\n|---|---|---|---|---|---|\n");
    for (const auto& [node, r] : search_rows) {
      std::printf("| %.1f | %d | %.0f%% | %.1f | %.3f | %.0f%% |\n", 0.5 * node, r.searches,
                  100.0 * r.found / r.searches, double(r.frames) / r.searches,
                  r.position_error.median(), 100 * r.distance_error.median());
    }
    if (!png_dir.empty()) {
      Series false_ratio{"false hypotheses (automatic)", {0, 0, 200}, {}, {}};
      Series detected{"detected (automatic)", {0, 140, 0}, {}, {}};
      Series strongest{"strongest on object (automatic)", {200, 0, 0}, {}, {}};
      Series rfch{"RFCH mean +- sd", {0, 0, 200}, {}, {}},
          sift{"SIFT mean +- sd", {200, 0, 0}, {}, {}};
      Series rfch_closer{"RFCH closer", {0, 0, 200}, {}, {}};
      for (const auto& [node, r] : rows) {
        false_ratio.y.push_back(100.0 * r.false_hyps[0] / std::max(1, r.hyps[0]));
        detected.y.push_back(100.0 * r.detected[0] / r.images);
        strongest.y.push_back(100.0 * r.strongest_on[0] / r.images);
        rfch.y.push_back(r.rfch.mean());
        rfch.band.push_back(r.rfch.sd());
        sift.y.push_back(r.sift.mean());
        sift.band.push_back(r.sift.sd());
        rfch_closer.y.push_back(r.both ? 100.0 * r.rfch_closer / r.both : NAN);
      }
      const std::string base = png_dir + "/" + world_name;
      plot(base + "_detection.png", std::string(world_name) + ": Figures 7 and 8", "percent", 100,
           {false_ratio, detected, strongest});
      plot(base + "_distance.png", std::string(world_name) + ": Figure 9 (grey: truth)",
           "estimate (m)", 6.5, {rfch, sift}, true);
      plot(base + "_closer.png", std::string(world_name) + ": Figure 10", "percent of images", 100,
           {rfch_closer});
    }
    std::fflush(stdout);
  }
  return 0;
}
