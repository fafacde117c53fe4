#include "vision/histogram_intersection.hpp"

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <random>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "tests/vision/vision_test_support.hpp"
#include "vision/object_database.hpp"
#include "vision/rfch.hpp"

namespace lookout::vision {
namespace {

using testing::load_photo;
using testing::to_camera_size;

// Two labels (three bins) and two densities: the full-size scale and a smaller one.
RfchModel two_density_model() {
  RfchModel m;
  m.centres = cv::Mat::zeros(2, 1, CV_32F);
  m.histogram = {1.0, 2.0, 1.0};
  m.scale_histograms = {{0.0, 1.0, 1.0}};
  return m;
}

// The one formula: the weighted share of the expected pairs, times the expected mass over the
// divisor of the mass rules.
TEST(HistogramIntersection, SimilarityIsTheWeightedShareTimesTheMassRule) {
  RfchModel m = two_density_model();
  const IntersectionSums sums{6.0, 12.0, 20.0, 40.0};
  EXPECT_DOUBLE_EQ(intersection_similarity(sums, m, 0), 0.5);  // 6 / 12 * 20 / 20
  EXPECT_DOUBLE_EQ(intersection_similarity(sums, m, 1), 0.5);
  // A tolerance holds against the smaller scales only: 20 / max(20, 80 / 2).
  m.scale_mass_tolerance = 2.0;
  const IntersectionSums dense{6.0, 12.0, 20.0, 80.0};
  EXPECT_DOUBLE_EQ(intersection_similarity(dense, m, 0), 0.5);
  EXPECT_DOUBLE_EQ(intersection_similarity(dense, m, 1), 0.25);
  // By the smaller mass, a region with fewer pairs than expected is not marked down for it.
  m.normalize_by_smaller_mass = true;
  EXPECT_DOUBLE_EQ(intersection_similarity({6.0, 12.0, 20.0, 10.0}, m, 0), 1.0);
  // Nothing expected or nothing weighted: 0, not a division by zero.
  EXPECT_EQ(intersection_similarity({6.0, 12.0, 20.0, 0.0}, m, 0), 0.0);
  m.normalize_by_smaller_mass = false;
  EXPECT_EQ(intersection_similarity({0.0, 0.0, 20.0, 10.0}, m, 0), 0.0);
  EXPECT_EQ(intersection_similarity({0.0, 12.0, 0.0, 10.0}, m, 0), 0.0);
}

// A region scored from its whole histogram or from its nonzero bins alone (in any order) gets the
// same score but for rounding, and the whole histogram's is normalized_intersection's exactly.
TEST(HistogramIntersection, WholeHistogramsAndNonzeroBinsScoreAlike) {
  // The carton as the object database trains it: three scales, background weights.
  const RfchModel model = train_object(testing::box_training_input(), VisionOptions{}).rfch;
  ASSERT_EQ(model.bin_weights.size(), model.densities());
  const cv::Mat scene = to_camera_size(load_photo("box_in_scene.png"));
  const cv::Mat labels =
      label_pixels(compute_receptive_fields(scene, model.fields, model.label_stride), model);
  const CooccurrenceHistogram frame =
      cooccurrence_histogram(labels, model.clusters(), model.lattice_radius());
  std::mt19937 shuffle(7);
  int scored = 0;
  for (const double frame_weight : {0.0, 64.0}) {
    RegionSimilarity similarity(model, frame, static_cast<double>(labels.total()), frame_weight);
    for (const cv::Rect lattice : {cv::Rect(28, 48, 8, 8), cv::Rect(0, 0, 8, 8),
                                   cv::Rect(100, 60, 24, 24), cv::Rect(0, 0, 160, 120)}) {
      const CooccurrenceHistogram h =
          cooccurrence_histogram(labels, lattice, model.clusters(), model.lattice_radius());
      const double whole = similarity(h.data(), lattice.area());
      if (frame_weight == 0.0) {
        EXPECT_EQ(whole, normalized_intersection(h, lattice.area(), model));
      }
      std::vector<int> bins(h.size());
      std::iota(bins.begin(), bins.end(), 0);
      std::shuffle(bins.begin(), bins.end(), shuffle);
      similarity.begin(lattice.area());
      for (const int b : bins) {
        if (h[b] != 0.0) similarity.add(b, static_cast<int32_t>(h[b]));
      }
      EXPECT_NEAR(similarity.similarity(), whole, 1e-12) << lattice << " " << frame_weight;
      // Integer counts (the vote matrix's) score as their doubles do.
      const std::vector<int32_t> counts(h.begin(), h.end());
      EXPECT_EQ(similarity(counts.data(), lattice.area()), whole);
      scored += whole > 0.05;
    }
  }
  EXPECT_GT(scored, 2);  // not all trivially 0
}

// Frame weights lower each bin weight w to e / (e / w + mu f), mu = weight / lattice pixels; with
// none (or a frame without pixels) the model's own weights are used as they are.
TEST(HistogramIntersection, FrameWeightsLowerTheBinWeightsByTheFramesPairs) {
  RfchModel m = two_density_model();
  const CooccurrenceHistogram frame{4.0, 0.0, 8.0};
  EXPECT_EQ(&RegionSimilarity(m).bin_weights(), &m.bin_weights);
  EXPECT_EQ(&RegionSimilarity(m, frame, 4.0, 0.0).bin_weights(), &m.bin_weights);
  EXPECT_EQ(&RegionSimilarity(m, frame, 0.0, 2.0).bin_weights(), &m.bin_weights);
  {
    // Without background weights every bin starts at 1: mu = 2 / 4.
    const RegionSimilarity framed(m, frame, 4.0, 2.0);
    const auto& w = framed.bin_weights();
    ASSERT_EQ(w.size(), 2u);
    EXPECT_DOUBLE_EQ(w[0][0], 1.0 / (1.0 + 0.5 * 4.0));
    EXPECT_DOUBLE_EQ(w[0][1], 1.0);  // the frame has none of these pairs
    EXPECT_DOUBLE_EQ(w[0][2], 1.0 / (1.0 + 0.5 * 8.0));
    EXPECT_DOUBLE_EQ(w[1][0], 1.0);  // the density expects none: the weight stays
    EXPECT_DOUBLE_EQ(w[1][2], 1.0 / (1.0 + 0.5 * 8.0));
  }
  m.bin_weights = {{0.5, 1.0, 0.0}, {1.0, 1.0, 0.25}};
  const RegionSimilarity framed(m, frame, 4.0, 2.0);
  const auto& w = framed.bin_weights();
  EXPECT_DOUBLE_EQ(w[0][0], 1.0 / (1.0 / 0.5 + 0.5 * 4.0));
  EXPECT_EQ(w[0][2], 0.0);  // a bin weighing nothing still does
  EXPECT_DOUBLE_EQ(w[1][2], 1.0 / (1.0 / 0.25 + 0.5 * 8.0));
  // The region that is the first density's training statistics still scores 1 against it: the
  // weighted share is a share of the weighted expectation.
  const CooccurrenceHistogram training{10.0, 20.0, 10.0};
  EXPECT_DOUBLE_EQ(framed(training.data(), 10.0), 1.0);
}

}  // namespace
}  // namespace lookout::vision
