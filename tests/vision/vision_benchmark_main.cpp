// Vision benchmarks on 320x240 frames (docs/BENCHMARKS.md, "## Vision"): the RFCH vote matrix of
// one object (efficient against the naive per-cell histograms, same labels), its stages, SIFT
// extraction and matching, recognition, and the three-step search of one view for five objects
// with the camera's rendering time excluded.
#include <benchmark/benchmark.h>

#include <opencv2/features2d.hpp>

#include <map>
#include <tuple>

#include "tests/vision/vision_test_support.hpp"
#include "vision/recognition.hpp"
#include "vision/rfch.hpp"
#include "vision/visual_search.hpp"

namespace lookout::vision {
namespace {

using testing::load_photo;
using testing::to_camera_size;

// Options with the paper's full-resolution labelling (stride 1) or a coarser lattice.
VisionOptions with_stride(int stride) {
  VisionOptions o;
  o.rfch.label_stride_px = stride;
  return o;
}

const ObjectModel& box_model(int stride = 1) {
  static std::map<int, ObjectModel> models;
  auto it = models.find(stride);
  if (it == models.end()) {
    it = models.emplace(stride, train_object(testing::box_training_input(), with_stride(stride)))
             .first;
  }
  return it->second;
}

const cv::Mat& scene() {
  static const cv::Mat s = to_camera_size(load_photo("box_in_scene.png"));
  return s;
}

const cv::Mat& scene_labels(int stride = 1) {
  static std::map<int, cv::Mat> labels;
  auto it = labels.find(stride);
  if (it == labels.end()) {
    const auto& m = box_model(stride).rfch;
    it = labels.emplace(stride, label_pixels(compute_receptive_fields(scene(), m.fields), m)).first;
  }
  return it->second;
}

// Argument: label stride.
void BM_VoteMatrixEfficient(benchmark::State& state) {
  const int stride = static_cast<int>(state.range(0));
  const auto& m = box_model(stride).rfch;
  const cv::Mat& labels = scene_labels(stride);
  for (auto _ : state) {
    benchmark::DoNotOptimize(compute_vote_matrix(labels, m, 15, 1, scene().size()).votes.data);
  }
}
BENCHMARK(BM_VoteMatrixEfficient)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

// Times the efficient one-cell vote matrix of `model` over box_in_scene.png (labels outside the
// loop).
void time_vote_matrix_in_scene(benchmark::State& state, const ObjectModel& model) {
  const cv::Mat labels =
      label_pixels(compute_receptive_fields(scene(), model.rfch.fields), model.rfch);
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        compute_vote_matrix(labels, model.rfch, 15, 1, scene().size()).votes.data);
  }
}

// The carton trained at stride 2 with the defaults as `change` leaves them.
ObjectModel stride_2_box_model(void (*change)(VisionOptions&)) {
  VisionOptions o = with_stride(2);
  change(o);
  return train_object(testing::box_training_input(), o);
}

// The same at stride 2 with the two training scales of the earlier default, {1, 0.25}: what the
// third scale's histogram costs.
void BM_VoteMatrixEfficientTwoScales(benchmark::State& state) {
  static const ObjectModel model = stride_2_box_model([](VisionOptions& o) {
    o.rfch.training_scales = {1.0, 0.25};
  });
  time_vote_matrix_in_scene(state, model);
}
BENCHMARK(BM_VoteMatrixEfficientTwoScales)->Unit(benchmark::kMillisecond);

// The model at stride 2 without background weights (rfch.background_weight 0; the default is 64):
// what the weighted intersection of BM_VoteMatrixEfficient/2 costs.
void BM_VoteMatrixEfficientUnweighted(benchmark::State& state) {
  static const ObjectModel model =
      stride_2_box_model([](VisionOptions& o) { o.rfch.background_weight = 0.0; });
  time_vote_matrix_in_scene(state, model);
}
BENCHMARK(BM_VoteMatrixEfficientUnweighted)->Unit(benchmark::kMillisecond);

// The model at stride 2 with frame weights (rfch.frame_background_weight 64; off by default): the
// frame's pairs summed and every bin's weight lowered before the cells are scored.
void BM_VoteMatrixEfficientFrameWeighted(benchmark::State& state) {
  static const ObjectModel model =
      stride_2_box_model([](VisionOptions& o) { o.rfch.frame_background_weight = 64.0; });
  time_vote_matrix_in_scene(state, model);
}
BENCHMARK(BM_VoteMatrixEfficientFrameWeighted)->Unit(benchmark::kMillisecond);

void BM_VoteMatrixNaive(benchmark::State& state) {
  const auto& m = box_model().rfch;
  for (auto _ : state) {
    benchmark::DoNotOptimize(compute_vote_matrix_naive(scene_labels(), m, 15, 1).votes.data);
  }
}
BENCHMARK(BM_VoteMatrixNaive)->Unit(benchmark::kMillisecond);

void BM_VoteMatrixEfficient3x3Window(benchmark::State& state) {
  const auto& m = box_model().rfch;
  for (auto _ : state) {
    benchmark::DoNotOptimize(compute_vote_matrix(scene_labels(), m, 15, 3).votes.data);
  }
}
BENCHMARK(BM_VoteMatrixEfficient3x3Window)->Unit(benchmark::kMillisecond);

void BM_VoteMatrixNaive3x3Window(benchmark::State& state) {
  const auto& m = box_model().rfch;
  for (auto _ : state) {
    benchmark::DoNotOptimize(compute_vote_matrix_naive(scene_labels(), m, 15, 3).votes.data);
  }
}
BENCHMARK(BM_VoteMatrixNaive3x3Window)->Unit(benchmark::kMillisecond);

void BM_ReceptiveFields(benchmark::State& state) {
  const int stride = static_cast<int>(state.range(0));
  const auto& fields = box_model().rfch.fields;
  for (auto _ : state) {
    benchmark::DoNotOptimize(compute_receptive_fields(scene(), fields, stride).descriptors.data);
  }
}
BENCHMARK(BM_ReceptiveFields)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_Labelling(benchmark::State& state) {
  const int stride = static_cast<int>(state.range(0));
  const auto& m = box_model(stride).rfch;
  const ReceptiveFields rf = compute_receptive_fields(scene(), m.fields, stride);
  for (auto _ : state) benchmark::DoNotOptimize(label_pixels(rf, m).data);
}
BENCHMARK(BM_Labelling)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_LabellingPortable(benchmark::State& state) {
  const ReceptiveFields rf = compute_receptive_fields(scene(), box_model().rfch.fields);
  for (auto _ : state) benchmark::DoNotOptimize(label_pixels_portable(rf, box_model().rfch).data);
}
BENCHMARK(BM_LabellingPortable)->Unit(benchmark::kMillisecond);

// Fields, labels and vote matrix: one object on a new frame. Argument: label stride.
void BM_VoteMatrixFromImage(benchmark::State& state) {
  const int stride = static_cast<int>(state.range(0));
  const VisionOptions o = with_stride(stride);
  const auto& m = box_model(stride).rfch;
  for (auto _ : state) benchmark::DoNotOptimize(compute_vote_matrix(scene(), m, o).votes.data);
}
BENCHMARK(BM_VoteMatrixFromImage)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

// Argument: 1: Lowe's doubled image; 0: from the frame's own resolution (sift_coarse_frames).
void BM_SiftExtractAndMatch(benchmark::State& state) {
  const VisionOptions o;
  const SiftFeatures& training = box_model().sift;
  size_t keys = 0;
  for (auto _ : state) {
    const SiftFeatures f = extract_sift(scene(), cv::Mat(), state.range(0) != 0);
    keys = f.size();
    benchmark::DoNotOptimize(match_sift(training, f, o.sift_ratio).size());
  }
  state.counters["image_features"] = static_cast<double>(keys);
}
BENCHMARK(BM_SiftExtractAndMatch)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

void BM_SiftMatch(benchmark::State& state) {
  const VisionOptions o;
  const SiftFeatures& training = box_model().sift;
  const SiftFeatures f = extract_sift(scene());
  state.counters["image_features"] = static_cast<double>(f.size());
  state.counters["training_features"] = static_cast<double>(training.size());
  for (auto _ : state) benchmark::DoNotOptimize(match_sift(training, f, o.sift_ratio).size());
}
BENCHMARK(BM_SiftMatch)->Unit(benchmark::kMillisecond);

// The same two-nearest search by cv::BFMatcher (what match_sift used before), for the ratio.
void BM_SiftMatchBruteForceMatcher(benchmark::State& state) {
  const SiftFeatures& training = box_model().sift;
  const SiftFeatures f = extract_sift(scene());
  for (auto _ : state) {
    std::vector<std::vector<cv::DMatch>> knn;
    cv::BFMatcher(cv::NORM_L2).knnMatch(f.descriptors, training.descriptors, knn, 2);
    benchmark::DoNotOptimize(knn.size());
  }
}
BENCHMARK(BM_SiftMatchBruteForceMatcher)->Unit(benchmark::kMillisecond);

void BM_Recognize(benchmark::State& state) {
  const VisionOptions o;
  const CameraModel cam(o);
  const ObjectModel& model = box_model();
  for (auto _ : state) {
    benchmark::DoNotOptimize(recognize(scene(), 1.0, model, cam, o).found);
  }
}
BENCHMARK(BM_Recognize)->Unit(benchmark::kMillisecond);

// Five objects: the carton and four textured crops of other photos, on a rendered wall 2 m away.
struct FiveObjectWorld {
  ObjectDatabase db;
  std::vector<std::string> names;
  std::unique_ptr<testing::PlaneScene> scene;
  VisionOptions options;
  explicit FiveObjectWorld(VisionOptions o) : options(o) {
    auto box = testing::box_training_input();
    db.add(train_object(box, o));
    names.push_back("box");
    const std::vector<std::pair<std::string, cv::Rect>> crops{
        {"baboon.jpg", {100, 100, 300, 220}},
        {"fruits.jpg", {50, 50, 300, 220}},
        {"HappyFish.jpg", {0, 0, 250, 160}},
        {"starry_night.jpg", {0, 0, 300, 220}}};
    cv::Mat wall(2400, 3200, CV_8UC3, cv::Scalar::all(255));
    const double px_per_m = 800;
    int i = 0;
    auto paste = [&](const cv::Mat& img, double width_m, cv::Point2d at_m) {
      cv::Mat s;
      const double f = width_m * px_per_m / img.cols;
      cv::resize(img, s, cv::Size(), f, f, cv::INTER_AREA);
      const cv::Point c(wall.cols / 2 + static_cast<int>(at_m.x * px_per_m),
                        wall.rows / 2 - static_cast<int>(at_m.y * px_per_m));
      s.copyTo(wall(cv::Rect(c.x - s.cols / 2, c.y - s.rows / 2, s.cols, s.rows)));
    };
    paste(box.image, testing::kBoxWidthM, {-0.6, 0.2});
    for (const auto& [file, roi] : crops) {
      ObjectTrainingInput in;
      in.name = "object" + std::to_string(++i);
      in.image = load_photo(file)(roi).clone();
      in.width_m = 0.2;
      in.height_m = 0.2 * roi.height / roi.width;
      in.backgrounds = box.backgrounds;
      db.add(train_object(in, o));
      names.push_back(in.name);
      paste(in.image, in.width_m, {-0.6 + 0.3 * i, i % 2 ? -0.15 : 0.1});
    }
    scene = std::make_unique<testing::PlaneScene>(wall, 4.0, 2.0, o);
  }
};

class PausingCamera : public Camera {
 public:
  PausingCamera(const testing::PlaneScene& s, benchmark::State& st) : scene_(s), state_(st) {}
  Frame capture(const CameraState& requested) override {
    state_.PauseTiming();
    Frame f{scene_.render(requested), requested};
    state_.ResumeTiming();
    ++frames;
    return f;
  }
  int frames = 0;

 private:
  const testing::PlaneScene& scene_;
  benchmark::State& state_;
};

// Arguments: label stride, SIFT distance window (vision/options.hpp; 0: whole frame), training
// scales (2: the default best of {1, 0.25, 0.06}; 1: of {1, 0.25}, the default before 1ffd522;
// 0: the training image alone),
// sift_coarse_frames (1: the default, from the frame's own resolution, the doubled frame when
// that does not recognize; 0: Lowe's doubled frame only).
void BM_ThreeStepSearchFiveObjects(benchmark::State& state) {
  static std::map<std::tuple<int, int, int, int>, std::unique_ptr<FiveObjectWorld>> worlds;
  const int stride = static_cast<int>(state.range(0));
  const int window = static_cast<int>(state.range(1));
  const int scales = static_cast<int>(state.range(2));
  const int coarse = static_cast<int>(state.range(3));
  auto& world = worlds[{stride, window, scales, coarse}];
  if (!world) {
    VisionOptions o = with_stride(stride);
    o.sift_distance_window = window;
    if (scales == 0) o.rfch.training_scales = {1.0};
    if (scales == 1) o.rfch.training_scales = {1.0, 0.25};
    o.sift_coarse_frames = coarse != 0;
    world = std::make_unique<FiveObjectWorld>(o);
  }
  int frames = 0, found = 0;
  for (auto _ : state) {
    PausingCamera camera(*world->scene, state);
    VisualSearch search(world->db, world->names, {0, 0, 1}, {}, world->options);
    found = static_cast<int>(run_visual_search(search, camera).size());
    frames = camera.frames;
  }
  state.counters["frames"] = frames;
  state.counters["found"] = found;
}
BENCHMARK(BM_ThreeStepSearchFiveObjects)
    ->Args({1, 0, 2, 1})
    ->Args({2, 0, 2, 1})
    ->Args({2, 2, 2, 1})
    ->Args({2, 2, 1, 1})
    ->Args({2, 2, 0, 1})
    ->Args({2, 2, 2, 0})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace lookout::vision

// OpenCV single-threaded, so that CPU time is all the work (its worker threads are not counted
// otherwise) and wall time equals CPU time on a quiet core.
int main(int argc, char** argv) {
  cv::setNumThreads(1);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
