// Vision benchmarks on 320x240 frames (docs/BENCHMARKS.md, "## Vision"): the RFCH vote matrix of
// one object (efficient against the naive per-cell histograms, same labels), its stages, SIFT
// extraction and matching, recognition, and the three-step search of one view for five objects
// with the camera's rendering time excluded.
#include <benchmark/benchmark.h>

#include "tests/vision/vision_test_support.hpp"
#include "vision/recognition.hpp"
#include "vision/rfch.hpp"
#include "vision/visual_search.hpp"

namespace lookout::vision {
namespace {

using testing::load_photo;
using testing::to_camera_size;

const ObjectModel& box_model() {
  static const ObjectModel m = train_object(testing::box_training_input(), VisionOptions{});
  return m;
}

const cv::Mat& scene() {
  static const cv::Mat s = to_camera_size(load_photo("box_in_scene.png"));
  return s;
}

const cv::Mat& scene_labels() {
  static const cv::Mat l =
      label_pixels(compute_receptive_fields(scene(), box_model().rfch.fields), box_model().rfch);
  return l;
}

void BM_VoteMatrixEfficient(benchmark::State& state) {
  const auto& m = box_model().rfch;
  for (auto _ : state) {
    benchmark::DoNotOptimize(compute_vote_matrix(scene_labels(), m, 15, 1).votes.data);
  }
}
BENCHMARK(BM_VoteMatrixEfficient)->Unit(benchmark::kMillisecond);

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
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        compute_receptive_fields(scene(), box_model().rfch.fields).descriptors.data);
  }
}
BENCHMARK(BM_ReceptiveFields)->Unit(benchmark::kMillisecond);

void BM_Labelling(benchmark::State& state) {
  const ReceptiveFields rf = compute_receptive_fields(scene(), box_model().rfch.fields);
  for (auto _ : state) benchmark::DoNotOptimize(label_pixels(rf, box_model().rfch).data);
}
BENCHMARK(BM_Labelling)->Unit(benchmark::kMillisecond);

void BM_LabellingPortable(benchmark::State& state) {
  const ReceptiveFields rf = compute_receptive_fields(scene(), box_model().rfch.fields);
  for (auto _ : state) benchmark::DoNotOptimize(label_pixels_portable(rf, box_model().rfch).data);
}
BENCHMARK(BM_LabellingPortable)->Unit(benchmark::kMillisecond);

// Fields, labels and vote matrix: one object on a new frame.
void BM_VoteMatrixFromImage(benchmark::State& state) {
  const VisionOptions o;
  for (auto _ : state) {
    benchmark::DoNotOptimize(compute_vote_matrix(scene(), box_model().rfch, o).votes.data);
  }
}
BENCHMARK(BM_VoteMatrixFromImage)->Unit(benchmark::kMillisecond);

void BM_SiftExtractAndMatch(benchmark::State& state) {
  const VisionOptions o;
  for (auto _ : state) {
    const SiftFeatures f = extract_sift(scene());
    benchmark::DoNotOptimize(match_sift(box_model().sift, f, o.sift_ratio).size());
  }
}
BENCHMARK(BM_SiftExtractAndMatch)->Unit(benchmark::kMillisecond);

void BM_Recognize(benchmark::State& state) {
  const VisionOptions o;
  const CameraModel cam(o);
  for (auto _ : state) {
    benchmark::DoNotOptimize(recognize(scene(), 1.0, box_model(), cam, o).found);
  }
}
BENCHMARK(BM_Recognize)->Unit(benchmark::kMillisecond);

// Five objects: the carton and four textured crops of other photos, on a rendered wall 2 m away.
struct FiveObjectWorld {
  ObjectDatabase db;
  std::vector<std::string> names;
  std::unique_ptr<testing::PlaneScene> scene;
  FiveObjectWorld() {
    const VisionOptions o;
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

void BM_ThreeStepSearchFiveObjects(benchmark::State& state) {
  static const FiveObjectWorld world;
  int frames = 0, found = 0;
  for (auto _ : state) {
    PausingCamera camera(*world.scene, state);
    VisualSearch search(world.db, world.names, {0, 0, 1}, {});
    found = static_cast<int>(run_visual_search(search, camera).size());
    frames = camera.frames;
  }
  state.counters["frames"] = frames;
  state.counters["found"] = found;
}
BENCHMARK(BM_ThreeStepSearchFiveObjects)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace lookout::vision

BENCHMARK_MAIN();
