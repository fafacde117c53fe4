#include "vision/rfch.hpp"

#include <algorithm>
#include <iostream>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "tests/vision/vision_test_support.hpp"

namespace lookout::vision {
namespace {

using testing::box_in_scene_rect;
using testing::load_photo;
using testing::to_camera_size;

// The efficient vote matrix equals the naive one on box_in_scene.png, with one-cell and 3x3-cell
// regions, for this model's labels.
void expect_efficient_equals_naive_in_box_scene(const RfchModel& model) {
  const cv::Mat scene = to_camera_size(load_photo("box_in_scene.png"));
  const cv::Mat labels =
      label_pixels(compute_receptive_fields(scene, model.fields, model.label_stride), model);
  for (int window : {1, 3}) {
    const VoteMatrix fast = compute_vote_matrix(labels, model, 15, window, scene.size());
    const VoteMatrix slow = compute_vote_matrix_naive(labels, model, 15, window, scene.size());
    EXPECT_LT(cv::norm(fast.votes, slow.votes, cv::NORM_INF), 1e-6) << "window " << window;
  }
}

class BoxModel : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const cv::Mat box = load_photo("box.png");
    model_ = new RfchModel(learn_rfch_model(box, {0, 0, box.cols, box.rows}, VisionOptions{}.rfch));
  }
  static void TearDownTestSuite() { delete model_; }
  static RfchModel* model_;
};
RfchModel* BoxModel::model_ = nullptr;

TEST_F(BoxModel, LearnsTheConfiguredClustersAndADensityHistogram) {
  EXPECT_EQ(model_->clusters(), 80);
  EXPECT_EQ(model_->centres.cols, descriptor_length(VisionOptions{}.rfch.fields));
  EXPECT_EQ(static_cast<int>(model_->histogram.size()), tri_size(80));
  EXPECT_GT(model_->rejection_distance, 0.0f);
}

TEST_F(BoxModel, FastLabellingEqualsThePortableSearch) {
  for (const char* name : {"box_in_scene.png", "fruits.jpg", "baboon.jpg"}) {
    const ReceptiveFields rf =
        compute_receptive_fields(to_camera_size(load_photo(name)), model_->fields);
    const cv::Mat fast = label_pixels(rf, *model_);
    const cv::Mat portable = label_pixels_portable(rf, *model_);
    EXPECT_EQ(cv::countNonZero(fast != portable), 0) << name;
    EXPECT_GT(cv::countNonZero(fast >= 0), 0) << name;
    EXPECT_GT(cv::countNonZero(fast < 0), 0) << name;  // some pixels are rejected
  }
}

TEST_F(BoxModel, TrainingImageMatchesItselfPerfectly) {
  EXPECT_NEAR(image_similarity(load_photo("box.png"), *model_), 1.0, 1e-9);
}

// The rejection distance is the largest of the learned gains' (the box's own photo sets it:
// its darker copy's pixels lie nearer the centres); centres and histogram stay the photo's.
TEST_F(BoxModel, TheLearnedGainsWidenOnlyTheRejectionDistance) {
  ASSERT_EQ(model_->training_gains, (std::vector<double>{1.0, 0.8}));
  const cv::Mat box = load_photo("box.png");
  RfchOptions photo_only;
  photo_only.training_gains = {1.0};
  const RfchModel alone = learn_rfch_model(box, {0, 0, box.cols, box.rows}, photo_only);
  EXPECT_EQ(alone.centres.rows, model_->centres.rows);
  EXPECT_LT(cv::norm(alone.centres, model_->centres, cv::NORM_INF), 1e-6);
  EXPECT_GE(model_->rejection_distance, alone.rejection_distance);
  EXPECT_EQ(model_->histogram, alone.histogram);
}

TEST(Rfch, MultiScaleTrainingAveragesTheScalesHistograms) {
  const cv::Mat box = load_photo("box.png");
  RfchOptions o;
  o.training_scales = {1.0, 0.5};
  o.best_training_scale = false;
  const RfchModel m = learn_rfch_model(box, {0, 0, box.cols, box.rows}, o);
  EXPECT_TRUE(m.scale_histograms.empty());
  // Neither scale alone reproduces the averaged density, but both are close to it.
  const double full = image_similarity(box, m);
  cv::Mat half;
  cv::resize(box, half, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
  EXPECT_GT(full, 0.6);
  EXPECT_LT(full, 0.999);
  EXPECT_GT(image_similarity(half, m), 0.6);
  o.training_scales.clear();
  EXPECT_THROW(learn_rfch_model(box, {0, 0, box.cols, box.rows}, o), std::invalid_argument);
}

TEST(Rfch, BestTrainingScaleKeepsEachScalesHistogramAndScoresTheBest) {
  const cv::Mat box = load_photo("box.png");
  RfchOptions o;
  o.training_scales = {1.0, 0.25};
  o.best_training_scale = true;
  const RfchModel best = learn_rfch_model(box, {0, 0, box.cols, box.rows}, o);
  ASSERT_EQ(best.scale_histograms.size(), 1u);
  o.best_training_scale = false;
  const RfchModel averaged = learn_rfch_model(box, {0, 0, box.cols, box.rows}, o);
  // Same centres; each scale matches its own histogram (the quarter's is averaged over four
  // sampling phases), the average over the scales matches neither as well.
  EXPECT_EQ(cv::norm(best.centres, averaged.centres, cv::NORM_INF), 0.0);
  cv::Mat quarter;
  cv::resize(box, quarter, cv::Size(), 0.25, 0.25, cv::INTER_AREA);
  EXPECT_NEAR(image_similarity(box, best), 1.0, 1e-9);
  EXPECT_GT(image_similarity(quarter, best), 0.8);
  EXPECT_LT(image_similarity(box, averaged), 0.999);
  EXPECT_LT(image_similarity(quarter, averaged), image_similarity(quarter, best));
  // The efficient vote matrix still equals the naive one with several densities.
  expect_efficient_equals_naive_in_box_scene(best);
}

TEST(Rfch, ASmallTrainingScaleIsLearnedAtSeveralSamplingPhases) {
  // At 0.06 the carton is 19 x 13 pixels: which source pixels fall into which of them changes its
  // statistics. Copies sampled at other phases (the source shifted by 4, 8, 12 px, a quarter to
  // three quarters of a pixel) score about as well as the unshifted one (0.64-0.77 with the
  // default intensity weight, 0.66-0.83 at full weight); learned from the unshifted copy alone
  // they scored 0.63-0.69 (full weight) against its 1.0.
  const cv::Mat box = load_photo("box.png");
  RfchOptions o;
  o.training_scales = {1.0, 0.06};
  const RfchModel m = learn_rfch_model(box, {0, 0, box.cols, box.rows}, o);
  std::vector<double> scores;
  for (int shift : {0, 4, 8, 12}) {
    cv::Mat small;
    cv::resize(box(cv::Rect(shift, shift, box.cols - shift, box.rows - shift)), small, cv::Size(),
               0.06, 0.06, cv::INTER_AREA);
    scores.push_back(image_similarity(small, m));
  }
  const auto [lo, hi] = std::minmax_element(scores.begin(), scores.end());
  EXPECT_LT(*hi - *lo, 0.25) << scores[0] << " " << scores[1] << " " << scores[2] << " "
                             << scores[3];
  EXPECT_GT((scores[1] + scores[2] + scores[3]) / 3.0, 0.6);
  // A scale too small for 2 x 2 pixels is skipped, not an error.
  o.training_scales = {1.0, 0.001};
  EXPECT_TRUE(learn_rfch_model(box, {0, 0, box.cols, box.rows}, o).scale_histograms.empty());
}

TEST_F(BoxModel, EfficientVoteMatrixEqualsNaivePerCellHistograms) {
  const cv::Mat scene = to_camera_size(load_photo("box_in_scene.png"));
  const cv::Mat labels = label_pixels(compute_receptive_fields(scene, model_->fields), *model_);
  for (int window : {1, 3}) {
    const VoteMatrix fast = compute_vote_matrix(labels, *model_, 15, window);
    const VoteMatrix slow = compute_vote_matrix_naive(labels, *model_, 15, window);
    ASSERT_EQ(fast.votes.size(), slow.votes.size());
    EXPECT_EQ(fast.rows(), 16);
    EXPECT_EQ(fast.cols(), 22);  // 320 / 15 rounded up: the last column is 5 px wide
    EXPECT_LT(cv::norm(fast.votes, slow.votes, cv::NORM_INF), 1e-6) << "window " << window;
  }
}

TEST(Rfch, LabelStrideSamplesTheFullLabelsAndKeepsEfficientEqualToNaive) {
  const cv::Mat box = load_photo("box.png");
  RfchOptions o;
  o.label_stride_px = 2;
  const RfchModel strided = learn_rfch_model(box, {0, 0, box.cols, box.rows}, o);
  EXPECT_EQ(strided.label_stride, 2);
  const cv::Mat scene = to_camera_size(load_photo("box_in_scene.png"));
  // Fields on the lattice and full fields sampled on it label the same lattice pixels.
  const cv::Mat on_lattice =
      label_pixels(compute_receptive_fields(scene, strided.fields, 2), strided);
  const cv::Mat sampled = label_pixels(compute_receptive_fields(scene, strided.fields), strided);
  ASSERT_EQ(on_lattice.size(), cv::Size(160, 120));
  EXPECT_EQ(cv::countNonZero(on_lattice != sampled), 0);
  EXPECT_THROW(label_pixels(compute_receptive_fields(scene, strided.fields, 3), strided),
               std::invalid_argument);
  for (int window : {1, 3}) {
    const VoteMatrix fast = compute_vote_matrix(on_lattice, strided, 15, window, scene.size());
    const VoteMatrix slow = compute_vote_matrix_naive(on_lattice, strided, 15, window);
    EXPECT_EQ(fast.cols(), 22);
    EXPECT_EQ(fast.image_size, scene.size());
    EXPECT_LT(cv::norm(fast.votes, slow.votes, cv::NORM_INF), 1e-6) << "window " << window;
  }
  // The lattice model still finds the carton and matches its own training image.
  const auto hyps = find_hypotheses(compute_vote_matrix(scene, strided, VisionOptions{}), 0.0);
  ASSERT_FALSE(hyps.empty());
  EXPECT_TRUE(box_in_scene_rect().contains(cv::Point(hyps[0].image_point)));
  EXPECT_NEAR(image_similarity(box, strided), 1.0, 1e-9);
}

TEST_F(BoxModel, StrongestHypothesisInTheRealSceneFallsOnTheCarton) {
  const cv::Mat scene = to_camera_size(load_photo("box_in_scene.png"));
  const VoteMatrix vm = compute_vote_matrix(scene, *model_, VisionOptions{});
  const auto hyps = find_hypotheses(vm, 0.0);
  ASSERT_FALSE(hyps.empty());
  EXPECT_TRUE(box_in_scene_rect().contains(cv::Point(hyps[0].image_point)))
      << "strongest at " << hyps[0].image_point;
}

TEST_F(BoxModel, BackgroundScoresBelowTheObject) {
  const VoteMatrix on_box =
      compute_vote_matrix(to_camera_size(load_photo("box.png")), *model_, VisionOptions{});
  const VoteMatrix white =
      compute_vote_matrix(cv::Mat(240, 320, CV_8UC3, cv::Scalar::all(255)), *model_, {});
  double box_max = 0, white_max = 0;
  cv::minMaxLoc(on_box.votes, nullptr, &box_max);
  cv::minMaxLoc(white.votes, nullptr, &white_max);
  EXPECT_GT(box_max, 0.3);
  EXPECT_LT(white_max, 0.05);  // a plain wall is rejected pixel by pixel
}

TEST(Rfch, CooccurrenceCountsPairsWithinTheRadiusFromBothEnds) {
  cv::Mat labels(5, 5, CV_16S, cv::Scalar(-1));
  labels.at<int16_t>(2, 2) = 0;
  labels.at<int16_t>(2, 3) = 1;  // neighbour of (2,2)
  labels.at<int16_t>(0, 0) = 1;  // two away from (2,2): outside radius 1
  const auto h = cooccurrence_histogram(labels, {0, 0, 5, 5}, 2, 1);
  EXPECT_EQ(h[tri_index(0, 1, 2)], 2.0);  // (2,2)-(2,3) seen from both pixels
  EXPECT_EQ(h[tri_index(0, 0, 2)], 0.0);
  EXPECT_EQ(h[tri_index(1, 1, 2)], 0.0);
  // Region holding only (2,2): its pair still reaches out to (2,3).
  const auto one = cooccurrence_histogram(labels, {2, 2, 1, 1}, 2, 1);
  EXPECT_EQ(one[tri_index(0, 1, 2)], 1.0);
}

TEST(Rfch, IntersectionIsOneForTheTrainingDensityAndLowerForMissingPairs) {
  RfchModel m;
  m.centres = cv::Mat::zeros(2, 1, CV_32F);
  m.histogram = {1.0, 2.0, 1.0};  // pairs per pixel
  EXPECT_DOUBLE_EQ(normalized_intersection({10.0, 20.0, 10.0}, 10, m), 1.0);
  EXPECT_DOUBLE_EQ(normalized_intersection({20.0, 40.0, 20.0}, 10, m), 1.0);  // capped by min
  EXPECT_DOUBLE_EQ(normalized_intersection({10.0, 0.0, 0.0}, 10, m), 0.25);
  EXPECT_DOUBLE_EQ(normalized_intersection({0.0, 0.0, 0.0}, 10, m), 0.0);
}

TEST(Rfch, ARegionDenserThanASmallerScaleExpectsIsScoredAgainstItByItsOwnMassOverTheTolerance) {
  RfchModel m;
  m.centres = cv::Mat::zeros(2, 1, CV_32F);
  m.histogram = {1.0, 0.0, 0.0};           // the first (full-size) scale: pairs (0, 0)
  m.scale_histograms = {{0.0, 0.0, 1.0}};  // a smaller scale: pairs (1, 1), pairs per pixel
  const CooccurrenceHistogram dense{0.0, 0.0, 40.0};  // 10 pixels: 4 times the expected pairs
  m.scale_mass_tolerance = 0.0;
  EXPECT_DOUBLE_EQ(normalized_intersection(dense, 10, m), 1.0);
  m.scale_mass_tolerance = 2.0;
  EXPECT_DOUBLE_EQ(normalized_intersection(dense, 10, m), 0.5);             // 10 / (40 / 2)
  EXPECT_DOUBLE_EQ(normalized_intersection({0.0, 0.0, 15.0}, 10, m), 1.0);  // within tolerance
  EXPECT_DOUBLE_EQ(normalized_intersection({40.0, 0.0, 0.0}, 10, m), 1.0);  // the first scale
  // Trained with the defaults (three scales, the tolerance) the efficient vote matrix still
  // equals the naive one.
  const cv::Mat box = load_photo("box.png");
  const RfchOptions defaults;
  ASSERT_GT(defaults.scale_mass_tolerance, 0.0);
  const RfchModel model = learn_rfch_model(box, {0, 0, box.cols, box.rows}, defaults);
  ASSERT_EQ(model.scale_histograms.size(), defaults.training_scales.size() - 1);
  EXPECT_EQ(model.scale_mass_tolerance, defaults.scale_mass_tolerance);
  expect_efficient_equals_naive_in_box_scene(model);
}

TEST(Rfch, BinWeightsScoreTheWeightedIntersectionOverTheWeightedMass) {
  RfchModel m;
  m.centres = cv::Mat::zeros(2, 1, CV_32F);
  m.histogram = {1.0, 2.0, 1.0};  // pairs per pixel
  m.bin_weights = {{1.0, 0.5, 0.0}};
  // Weighted mass 10 + 10 + 0 = 20 for 10 pixels.
  EXPECT_DOUBLE_EQ(normalized_intersection({10.0, 20.0, 10.0}, 10, m), 1.0);
  EXPECT_DOUBLE_EQ(normalized_intersection({10.0, 0.0, 0.0}, 10, m), 0.5);  // 0.25 unweighted
  EXPECT_DOUBLE_EQ(normalized_intersection({0.0, 0.0, 10.0}, 10, m), 0.0);  // 0.25 unweighted
  // The mass rules still compare pair counts: against a smaller scale, a region with twice the
  // expected pairs scores half its weighted intersection.
  m.histogram = {1.0, 0.0, 0.0};
  m.scale_histograms = {{0.0, 1.0, 1.0}};
  m.bin_weights = {{1.0, 0.0, 0.0}, {0.0, 1.0, 0.5}};
  m.scale_mass_tolerance = 1.0;
  EXPECT_DOUBLE_EQ(normalized_intersection({0.0, 20.0, 20.0}, 10, m), 0.5);  // 15/15 * 20/40
}

// An object half red, half blue, learned against an all-red background: the red pairs, which the
// background shows as often as the object, weigh little; the blue ones keep their weight.
TEST(Rfch, BackgroundWeightsDiscountThePairsBackgroundSharesWithTheObject) {
  cv::Mat object(120, 120, CV_8UC3, cv::Scalar(40, 40, 200));
  object(cv::Rect(60, 0, 60, 120)).setTo(cv::Scalar(200, 40, 40));
  const cv::Mat red(240, 320, CV_8UC3, cv::Scalar(40, 40, 200));
  RfchOptions options;
  options.clusters = 8;
  options.training_scales = {1.0};
  options.label_stride_px = 1;
  const RfchModel plain = learn_rfch_model(object, {0, 0, 120, 120}, options);
  RfchModel weighted = plain;
  learn_background_weights(weighted, {red}, 16.0, red.size());
  ASSERT_EQ(weighted.bin_weights.size(), 1u);
  for (size_t b = 0; b < plain.histogram.size(); ++b) {
    const double w = weighted.bin_weights[0][b];
    EXPECT_GE(w, 0.0);
    EXPECT_LE(w, 1.0);
    if (plain.histogram[b] == 0.0) {
      EXPECT_EQ(w, 0.0) << "bin " << b;
    }
  }
  const cv::Mat red_labels = label_pixels(compute_receptive_fields(red, plain.fields), plain);
  const cv::Rect cell(150, 105, 15, 15);
  const auto h = cooccurrence_histogram(red_labels, cell, plain.clusters(), plain.radius_px);
  const double red_plain = normalized_intersection(h, cell.area(), plain);
  const double red_weighted = normalized_intersection(h, cell.area(), weighted);
  EXPECT_GT(red_plain, 0.3);  // about the red half's share of the object's pairs
  EXPECT_LT(red_weighted, 0.2 * red_plain);
  // The object itself still matches its training density.
  const cv::Mat labels = label_pixels(compute_receptive_fields(object, plain.fields), plain);
  const auto all = cooccurrence_histogram(labels, {0, 0, 120, 120}, plain.clusters(), 10);
  EXPECT_GT(normalized_intersection(all, 120 * 120, weighted), 0.99);
  // No weight, or no background: every bin weighs 1.
  RfchModel none = plain;
  learn_background_weights(none, {red}, 0.0, red.size());
  EXPECT_TRUE(none.bin_weights.empty());
  learn_background_weights(none, {}, 16.0, red.size());
  EXPECT_TRUE(none.bin_weights.empty());
  EXPECT_THROW(learn_background_weights(none, {cv::Mat()}, 16.0, red.size()),
               std::invalid_argument);
}

TEST(Rfch, BackgroundWeightedVoteMatrixEqualsNaive) {
  const cv::Mat box = load_photo("box.png");
  RfchModel model = learn_rfch_model(box, {0, 0, box.cols, box.rows}, RfchOptions{});
  std::vector<cv::Mat> backgrounds;
  for (const auto& p : testing::background_photos()) backgrounds.push_back(load_photo(p));
  learn_background_weights(model, backgrounds, 16.0, {320, 240});
  ASSERT_EQ(model.bin_weights.size(), model.scale_histograms.size() + 1);
  expect_efficient_equals_naive_in_box_scene(model);
}

// A 320 x 240 red frame holding a 120 x 120 object at (150, 60), red left of `blue_from_px` and
// blue from there; the object's models without and with frame weights 64, and the frame's labels.
struct RedFrameScene {
  cv::Mat object, frame, labels;
  RfchModel plain, framed;
};

RedFrameScene red_frame_scene(int blue_from_px, double rejection_quantile) {
  RedFrameScene scene;
  scene.object = cv::Mat(120, 120, CV_8UC3, cv::Scalar(40, 40, 200));
  scene.object(cv::Rect(blue_from_px, 0, 120 - blue_from_px, 120)).setTo(cv::Scalar(200, 40, 40));
  scene.frame = cv::Mat(240, 320, CV_8UC3, cv::Scalar(40, 40, 200));
  scene.object.copyTo(scene.frame(cv::Rect(150, 60, 120, 120)));
  RfchOptions options;
  options.clusters = 8;
  options.training_scales = {1.0};
  options.label_stride_px = 1;
  options.rejection_quantile = rejection_quantile;
  options.frame_background_weight = 0.0;
  scene.plain = learn_rfch_model(scene.object, {0, 0, 120, 120}, options);
  options.frame_background_weight = 64.0;
  scene.framed = learn_rfch_model(scene.object, {0, 0, 120, 120}, options);
  scene.labels =
      label_pixels(compute_receptive_fields(scene.frame, scene.plain.fields), scene.plain);
  return scene;
}

// A red frame holding the object (half red, half blue): with frame weights the red pairs, which
// fill the frame, weigh little, so a red cell falls far below the object's blue half; a frame that
// is the object alone scores as before.
TEST(Rfch, FrameWeightsDiscountThePairsTheFrameIsFullOf) {
  const auto [object, frame, labels, plain, framed] = red_frame_scene(60, 0.95);
  EXPECT_EQ(framed.frame_background_weight, 64.0);
  const VoteMatrix a = compute_vote_matrix(labels, plain, 15, 1);
  const VoteMatrix b = compute_vote_matrix(labels, framed, 15, 1);
  const float red_a = a.at(1, 1), red_b = b.at(1, 1);      // the red frame, far from the object
  const float blue_a = a.at(7, 15), blue_b = b.at(7, 15);  // x 225..240: the blue half
  EXPECT_GT(red_a, 0.3f);          // about the red half's share of the object's pairs
  EXPECT_LT(red_b, 0.2f * red_a);  // 0.07 against 0.47
  EXPECT_GT(blue_b, 0.9f * blue_a);
  EXPECT_GT(blue_b, 5.0f * red_b);
  // The efficient vote matrix equals the naive one with frame weights too.
  EXPECT_LT(cv::norm(b.votes, compute_vote_matrix_naive(labels, framed, 15, 1).votes, cv::NORM_INF),
            1e-6);
  EXPECT_LT(cv::norm(compute_vote_matrix(labels, framed, 15, 3).votes,
                     compute_vote_matrix_naive(labels, framed, 15, 3).votes, cv::NORM_INF),
            1e-6);
  // The object filling the frame: its bins are lowered about evenly, which the normalized
  // intersection cancels but for the rejected pixels' share (0.09 at most).
  cv::Mat filled;
  cv::resize(object, filled, {320, 240}, 0, 0, cv::INTER_NEAREST);
  const cv::Mat own = label_pixels(compute_receptive_fields(filled, plain.fields), plain);
  EXPECT_LT(cv::norm(compute_vote_matrix(own, plain, 15, 1).votes,
                     compute_vote_matrix(own, framed, 15, 1).votes, cv::NORM_INF),
            0.12);
}

// Hypotheses are also judged by their frame-weighted votes
// (VisionOptions::hypothesis_frame_weight): in a red frame holding an object a third red and two
// thirds blue, the red frame's own peaks are hypotheses by their plain votes and not by their
// frame-weighted ones; the object's stay.
TEST(Rfch, FrameWeightedHypothesesDropTheOnesOnPairsTheFrameIsFullOf) {
  // Two flat colours, a third and two thirds: the 0.95 quantile of the training pixels' distances
  // to their centres is 0, and the frame's red would be rejected.
  const auto [object, frame, labels, plain, framed] = red_frame_scene(40, 1.0);
  // One cell's frame-weighted vote is the frame-weighted matrix's, with one cell or three.
  for (int window : {1, 3}) {
    const VoteMatrix a = compute_vote_matrix(labels, plain, 15, window);
    const VoteMatrix b = compute_vote_matrix(labels, framed, 15, window);
    for (const auto& [r, c] : {std::pair{1, 1}, std::pair{7, 15}, std::pair{8, 12}}) {
      EXPECT_NEAR(frame_weighted_vote(a, plain, r, c, 64.0), b.at(r, c), 1e-5) << window;
    }
  }
  const VoteMatrix vm = compute_vote_matrix(labels, plain, 15, 1);
  VisionOptions options;
  options.hypothesis_strongest_fraction = 0.3;
  options.hypothesis_frame_weight = 0.0;
  const cv::Rect on_object(150, 60, 120, 120);
  auto off_object = [&](const std::vector<Hypothesis>& hyps) {
    return std::count_if(hyps.begin(), hyps.end(), [&](const Hypothesis& h) {
      return (vm.cell_rect(h.row, h.col) & on_object).empty();
    });
  };
  const auto by_votes = object_hypotheses(vm, plain, 0.2, options);
  // Two on the blue part (0.68 by votes, 0.94 frame-weighted), one on the red frame (0.28, 0.02).
  ASSERT_EQ(by_votes.size(), 3u);
  EXPECT_EQ(off_object(by_votes), 1);
  options.hypothesis_frame_weight = 64.0;
  const auto by_frame = object_hypotheses(vm, plain, 0.2, options);
  ASSERT_EQ(by_frame.size(), 2u);
  EXPECT_EQ(off_object(by_frame), 0);
  EXPECT_EQ(by_frame.front().row, by_votes.front().row);
  EXPECT_EQ(by_frame.front().col, by_votes.front().col);
  // Without labels (a matrix built by hand) there is nothing to weigh: the hypotheses by votes.
  VoteMatrix bare;
  bare.cell_px = vm.cell_px;
  bare.image_size = vm.image_size;
  bare.votes = vm.votes.clone();
  EXPECT_EQ(object_hypotheses(bare, plain, 0.2, options).size(), by_votes.size());
  EXPECT_THROW(frame_weighted_vote(bare, plain, 1, 1, 64.0), std::invalid_argument);
  EXPECT_THROW(frame_weighted_vote(vm, plain, 99, 1, 64.0), std::invalid_argument);
}

// The intensity response is the grey level times rfch.fields.intensity_weight.
TEST(Rfch, IntensityResponseIsScaledByItsWeight) {
  const cv::Mat grey(30, 40, CV_8UC3, cv::Scalar(102, 102, 102));
  ReceptiveFieldOptions fields;
  fields.normalized_colour = fields.gradient_magnitude = fields.laplacian = false;
  fields.scales_px = {1.0};
  for (double weight : {1.0, 0.25}) {
    fields.intensity_weight = weight;
    const ReceptiveFields rf = compute_receptive_fields(grey, fields);
    ASSERT_EQ(rf.descriptors.cols, 1);
    EXPECT_NEAR(rf.descriptors.at<float>(5 * 40 + 7, 0), 0.4 * weight, 1e-5) << weight;
  }
}

// A face darker than its photo (the simulator shades one at 0.82-1.0; a real camera's exposure
// varies likewise) keeps more of its labels with the default intensity weight than at full
// weight: the grey carton, whose only colour cue is intensity, 10% darker.
TEST(Rfch, ADarkerObjectMatchesBetterWithTheDefaultIntensityWeight) {
  const cv::Mat box = load_photo("box.png");
  cv::Mat darker;
  box.convertTo(darker, -1, 0.9);
  RfchOptions full;
  full.fields.intensity_weight = 1.0;
  const RfchOptions weighted;
  ASSERT_EQ(weighted.fields.intensity_weight, 0.4);
  const cv::Rect all(0, 0, box.cols, box.rows);
  const double at_full = image_similarity(darker, learn_rfch_model(box, all, full));
  const double at_default = image_similarity(darker, learn_rfch_model(box, all, weighted));
  EXPECT_LT(at_full, 0.7);               // 0.67
  EXPECT_GT(at_default, at_full + 0.1);  // 0.82
}

// A mostly white object (opencv-doc's cards: white cards with small red pips) on a face shaded
// at 0.82 of its photo: learned at the photo's brightness alone, every receptive field of the
// darker face is farther than the rejection distance from every centre (issue 23: `cards` was
// missed in 9 of 30 test worlds with a vote matrix maximum of 0); with the default gains the
// rejection distance keeps them.
TEST(Rfch, AWhiteObjectShadedDarkerIsLabelledWhenLearnedAtTheDefaultGains) {
  const cv::Mat cards = to_camera_size(load_photo("cards.png"));
  cv::Mat shaded;
  cards.convertTo(shaded, -1, 0.82);
  RfchOptions photo_only;
  photo_only.training_gains = {1.0};
  const RfchOptions gains;
  const cv::Rect all(0, 0, cards.cols, cards.rows);
  const double without = image_similarity(shaded, learn_rfch_model(cards, all, photo_only));
  const double with = image_similarity(shaded, learn_rfch_model(cards, all, gains));
  std::cout << "cards shaded at 0.82: similarity " << without << " learned at the photo's "
            << "brightness alone, " << with << " at the default gains\n";
  EXPECT_LT(without, 0.02);
  EXPECT_GT(with, without + 0.05);
}

TEST(Rfch, HypothesesAreThresholdedLocalMaximaSortedByScore) {
  VoteMatrix vm;
  vm.cell_px = 10;
  vm.image_size = {50, 40};
  vm.votes = cv::Mat::zeros(4, 5, CV_32F);
  vm.votes.at<float>(1, 1) = 0.9f;  // peak
  vm.votes.at<float>(1, 2) = 0.5f;  // beaten by its neighbour
  vm.votes.at<float>(3, 4) = 0.6f;  // peak in the corner
  vm.votes.at<float>(0, 4) = 0.2f;  // peak below the threshold
  vm.votes.at<float>(3, 0) = 0.4f;  // plateau of two: one hypothesis, the earlier cell
  vm.votes.at<float>(3, 1) = 0.4f;
  const auto h = find_hypotheses(vm, 0.3);
  ASSERT_EQ(h.size(), 3u);
  EXPECT_EQ(h[0].row, 1);
  EXPECT_EQ(h[0].col, 1);
  EXPECT_FLOAT_EQ(h[0].score, 0.9f);
  EXPECT_EQ(h[0].image_point, cv::Point2d(15, 15));
  EXPECT_EQ(h[1].row, 3);
  EXPECT_EQ(h[1].col, 4);
  EXPECT_EQ(h[2].row, 3);
  EXPECT_EQ(h[2].col, 0);
  // With a strongest fraction, peaks under that fraction of the strongest (0.9) are dropped.
  const auto strong = find_hypotheses(vm, 0.3, 0.5);  // 0.45 and above
  ASSERT_EQ(strong.size(), 2u);
  EXPECT_FLOAT_EQ(strong[1].score, 0.6f);
  EXPECT_EQ(find_hypotheses(vm, 0.3, 0.0).size(), 3u);  // the paper's rule
  EXPECT_EQ(find_hypotheses(vm, 0.3, 1.0).size(), 1u);  // the strongest alone
  VoteMatrix none = vm;
  none.votes = cv::Mat::zeros(4, 5, CV_32F);
  EXPECT_TRUE(find_hypotheses(none, 0.3, 0.5).empty());
}

TEST(Rfch, RejectsBadImages) {
  const ReceptiveFieldOptions f;
  EXPECT_THROW(compute_receptive_fields(cv::Mat(), f), std::invalid_argument);
  EXPECT_THROW(compute_receptive_fields(cv::Mat(10, 10, CV_8UC2, cv::Scalar::all(0)), f),
               std::invalid_argument);
  EXPECT_THROW(compute_receptive_fields(cv::Mat(10, 10, CV_16UC3, cv::Scalar::all(0)), f),
               std::invalid_argument);
  EXPECT_NO_THROW(compute_receptive_fields(cv::Mat(10, 10, CV_8UC1, cv::Scalar::all(9)), f));
  const cv::Mat img(20, 20, CV_8UC3, cv::Scalar(1, 2, 3));
  EXPECT_THROW(learn_rfch_model(img, {15, 15, 10, 10}, RfchOptions{}), std::invalid_argument);
  EXPECT_THROW(learn_rfch_model(img, {0, 0, 5, 5}, RfchOptions{}), std::invalid_argument);
}

}  // namespace
}  // namespace lookout::vision
