#include "vision/distance.hpp"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "tests/vision/vision_test_support.hpp"

namespace lookout::vision {
namespace {

VoteMatrix matrix(const std::vector<std::vector<float>>& v, int cell = 10) {
  VoteMatrix vm;
  vm.cell_px = cell;
  vm.votes = cv::Mat(static_cast<int>(v.size()), static_cast<int>(v[0].size()), CV_32F);
  for (size_t r = 0; r < v.size(); ++r) {
    for (size_t c = 0; c < v[r].size(); ++c) vm.votes.at<float>(r, c) = v[r][c];
  }
  vm.image_size = {vm.cols() * cell, vm.rows() * cell};
  return vm;
}

// The paper's rule alone (3.3.1): every rule beyond it off; tests turn on the ones they test.
VisionOptions paper_rule() {
  VisionOptions o;
  o.association_tolerance = 0.0;
  o.association_peak_fraction = 0.0;
  o.distance_label_fraction = 0.0;
  o.distance_label_region_margin_cells = -1;
  o.distance_vote_mass_cells = 0;
  o.distance_vote_mass_max_box_cells = 0;
  o.distance_vote_mass_background_quantile = 0.5;
  o.distance_vote_mass_full_cell_vote = 0.0;
  return o;
}

// ... with the box snapped to labelled pixels.
VisionOptions snapped_to_labels(double label_fraction) {
  VisionOptions o = paper_rule();
  o.distance_label_fraction = label_fraction;
  return o;
}

// The vote matrix with labels on every pixel (stride 1), labelled (label 3) only in `labelled`.
VoteMatrix with_labels(VoteMatrix vm, const cv::Rect& labelled) {
  vm.label_stride = 1;
  vm.labels = cv::Mat(vm.image_size, CV_16S, cv::Scalar(-1));
  vm.labels(labelled).setTo(3);
  return vm;
}

TEST(AssociatedCells, FollowMonotonicallyIncreasingPathsAboveTheThreshold) {
  const VoteMatrix vm = matrix({
      {0.1f, 0.3f, 0.4f, 0.1f, 0.1f, 0.1f},
      {0.1f, 0.5f, 0.9f, 0.6f, 0.1f, 0.7f},  // 0.7 is above threshold but not connected
      {0.1f, 0.2f, 0.8f, 0.7f, 0.8f, 0.1f},  // 0.8 at col 4 rises again away from the peak
      {0.1f, 0.1f, 0.1f, 0.1f, 0.1f, 0.1f},
  });
  const Hypothesis peak{1, 2, 0.9f, {25, 15}};
  auto cells = associated_cells(vm, peak, 0.25);
  std::sort(cells.begin(), cells.end(),
            [](cv::Point a, cv::Point b) { return a.y != b.y ? a.y < b.y : a.x < b.x; });
  const std::vector<cv::Point> expected{{1, 0}, {2, 0}, {1, 1}, {2, 1}, {3, 1}, {2, 2}, {3, 2}};
  EXPECT_EQ(cells, expected);
  EXPECT_EQ(cells_bounding_box(vm, cells), cv::Rect(10, 0, 30, 30));
}

TEST(AssociatedCells, ToleranceLetsAStepRiseBySomeOfThePeak) {
  const VoteMatrix vm = matrix({
      {0.1f, 0.3f, 0.4f, 0.1f, 0.1f, 0.1f},
      {0.1f, 0.5f, 0.9f, 0.6f, 0.1f, 0.7f},
      {0.1f, 0.2f, 0.8f, 0.7f, 0.8f, 0.1f},
      {0.1f, 0.1f, 0.1f, 0.1f, 0.1f, 0.1f},
  });
  const Hypothesis peak{1, 2, 0.9f, {25, 15}};
  // 0.7 -> 0.8 rises by 0.1 <= 0.2 * 0.9: the cell at (col 4, row 2) joins, then 0.7 beyond it.
  const auto cells = associated_cells(vm, peak, 0.25, 0.2);
  EXPECT_EQ(cells.size(), 9u);
  EXPECT_NE(std::find(cells.begin(), cells.end(), cv::Point(4, 2)), cells.end());
  EXPECT_NE(std::find(cells.begin(), cells.end(), cv::Point(5, 1)), cells.end());
  EXPECT_EQ(associated_cells(vm, peak, 0.25, 0.05).size(), 7u);  // 0.1 > 0.05 * 0.9
}

TEST(DistanceFromVotes, PaperEquationOnTheBoundingBoxWidth) {
  const VoteMatrix vm = matrix({{0.0f, 0.6f, 0.9f, 0.6f, 0.0f}}, 15);
  const double hfov = 0.8;
  const auto d = estimate_distance_from_votes(vm, {0, 2, 0.9f, {37.5, 7.5}}, 0.5, 0.3, 0.0, hfov,
                                              paper_rule());
  EXPECT_EQ(d.method, DistanceEstimate::Method::VoteMatrix);
  EXPECT_DOUBLE_EQ(d.apparent_width_px, 45.0);
  // D = W_real * (W_im / (2 D_vote)) / tan(alpha / 2), W_im = 5 cells * 15 px.
  EXPECT_NEAR(d.distance_m, 0.3 * (75.0 / (2 * 45.0)) / std::tan(hfov / 2), 1e-12);
}

SiftMatch match(float s_tr, float s_img) {
  return {{0, 0}, {0, 0}, s_tr, s_img, 0};
}

TEST(DistanceFromSift, MedianOverMatchesWithAdequateAndRoughCounts) {
  VisionOptions o;
  o.sift_distance_inliers = false;  // the paper's median over all matches
  const double hfov = 0.8, w = 0.2;
  auto expected = [&](double ratio) {  // S_real / S_tr
    return w * (320.0 / (2.0 * 100.0 * ratio)) / std::tan(hfov / 2);
  };
  std::vector<SiftMatch> m;
  for (int i = 0; i < 3; ++i) m.push_back(match(4.0f, 2.0f));          // ratio 0.5
  EXPECT_FALSE(estimate_distance_from_sift(m, w, 100, 320, hfov, o));  // fewer than 4: unused
  m.push_back(match(4.0f, 40.0f));  // one outlier (ratio 10) among four
  auto rough = estimate_distance_from_sift(m, w, 100, 320, hfov, o);
  ASSERT_TRUE(rough);
  EXPECT_EQ(rough->quality, DistanceEstimate::Quality::Rough);
  EXPECT_EQ(rough->matches, 4);
  EXPECT_NEAR(rough->distance_m, expected(0.5), 1e-9);         // median of 3 equal and 1 outlier
  for (int i = 0; i < 5; ++i) m.push_back(match(2.0f, 2.0f));  // ratio 1
  m.push_back(match(2.0f, 2.0f));
  auto adequate = estimate_distance_from_sift(m, w, 100, 320, hfov, o);
  ASSERT_TRUE(adequate);
  EXPECT_EQ(adequate->quality, DistanceEstimate::Quality::Adequate);
  EXPECT_EQ(adequate->matches, 10);
  // Sorted distances: 1 outlier (near), 6 at ratio 1, 3 at ratio 0.5: median between 5th and 6th.
  EXPECT_NEAR(adequate->distance_m, expected(1.0), 1e-9);
}

TEST(DistanceFromSift, InliersOnlyIgnoresMatchesOffTheHomography) {
  VisionOptions o;
  o.sift_distance_inliers = false;  // the paper's median over all matches
  const double hfov = 0.8, w = 0.2;
  // Ten matches of a carton seen at half size (image = training / 2 + offset, ratio 0.5) and
  // eleven mismatches scattered at random with ratio 2: the plain median is a mismatch's.
  std::vector<SiftMatch> m;
  for (int i = 0; i < 10; ++i) {
    const cv::Point2f t(10.0f + 20.0f * (i % 5), 10.0f + 30.0f * (i / 5));
    m.push_back({t, t * 0.5f + cv::Point2f(40, 30), 4.0f, 2.0f, 1.0f});
  }
  cv::RNG rng(3);
  for (int i = 0; i < 11; ++i) {
    m.push_back({{rng.uniform(0.0f, 100.0f), rng.uniform(0.0f, 80.0f)},
                 {rng.uniform(0.0f, 320.0f), rng.uniform(0.0f, 240.0f)},
                 2.0f,
                 4.0f,
                 1.0f});
  }
  const double half = w * (320.0 / (2.0 * 100.0 * 0.5)) / std::tan(hfov / 2);
  const auto plain = estimate_distance_from_sift(m, w, 100, 320, hfov, o);
  ASSERT_TRUE(plain);
  EXPECT_NEAR(plain->distance_m, half / 4.0, 1e-9);
  o.sift_distance_inliers = true;
  const auto inliers = estimate_distance_from_sift(m, w, 100, 320, hfov, o);
  ASSERT_TRUE(inliers);
  EXPECT_NEAR(inliers->distance_m, half, 1e-9);
  EXPECT_GE(inliers->matches, 10);
  EXPECT_LE(inliers->matches, 12);  // RANSAC may keep a mismatch that happens to fit
}

TEST(DistanceFromVotes, VoteMassMeasuresAnObjectSmallerThanItsCells) {
  // 15 px cells, background votes 0.1 (the median); a 4:3 object covering the peak cell (0.5) and
  // half of its right and a quarter of its lower neighbour: 1.75 cells of area.
  std::vector<std::vector<float>> v(5, std::vector<float>(5, 0.1f));
  v[2][2] = 0.5f;
  v[2][3] = 0.3f;
  v[3][2] = 0.2f;
  const VoteMatrix vm = matrix(v, 15);
  const Hypothesis h{2, 2, 0.5f, vm.cell_centre(2, 2)};
  const auto cells = associated_cells(vm, h, 0.15, 0.0);
  const auto w = vote_mass_width(vm, cells, 0.5, 4.0 / 3.0, 3);
  ASSERT_TRUE(w);
  EXPECT_NEAR(*w, std::sqrt(1.75 * 225 * 4.0 / 3.0), 1e-3);
  // The estimate uses it only with the object's height and when the cells are few enough.
  const double hfov = 0.8;
  VisionOptions o = paper_rule();
  o.distance_vote_mass_cells = 3;
  EXPECT_NEAR(estimate_distance_from_votes(vm, h, 0.15, 0.2, 0.15, hfov, o).apparent_width_px, *w,
              1e-9);
  EXPECT_EQ(estimate_distance_from_votes(vm, h, 0.15, 0.2, 0.0, hfov, o).apparent_width_px, 30);
  EXPECT_EQ(
      estimate_distance_from_votes(vm, h, 0.15, 0.2, 0.15, hfov, paper_rule()).apparent_width_px,
      30);
  EXPECT_FALSE(vote_mass_width(vm, cells, 0.5, 4.0 / 3.0, 1));   // 2 cells wide: the paper's box
  EXPECT_FALSE(vote_mass_width(vm, cells, 0.05, 4.0 / 3.0, 3));  // peak not above the median
}

TEST(DistanceFromVotes, VoteMassCountsVotesAboveTheBackgroundQuantile) {
  // A textured background: a quarter of the frame's cells vote 0.2 (like the object's
  // surroundings), the rest 0.1. The peak (0.5) and two neighbours at 0.2: above the median they
  // count as a quarter of a cell each, above the upper quartile (0.2) not at all.
  std::vector<std::vector<float>> v(8, std::vector<float>(8, 0.1f));
  for (int r = 0; r < 2; ++r) {
    for (int c = 0; c < 8; ++c) v[r][c] = 0.2f;  // 16 of 64 cells
  }
  v[5][5] = 0.5f;
  v[5][6] = 0.2f;
  v[6][5] = 0.2f;
  const VoteMatrix vm = matrix(v, 15);
  const Hypothesis h{5, 5, 0.5f, vm.cell_centre(5, 5)};
  const auto cells = associated_cells(vm, h, 0.3, 0.0);
  ASSERT_EQ(cells.size(), 1u);
  const auto median = vote_mass_width(vm, cells, 0.5, 1.0, 3, 0.5);
  const auto quartile = vote_mass_width(vm, cells, 0.5, 1.0, 3, 0.75);
  ASSERT_TRUE(median && quartile);
  EXPECT_NEAR(*median, std::sqrt(1.5 * 225), 1e-3);
  EXPECT_NEAR(*quartile, std::sqrt(225.0), 1e-3);
  // The options' default is what the options-based estimate uses.
  VisionOptions o;
  o.distance_label_fraction = 0.0;
  EXPECT_DOUBLE_EQ(o.distance_vote_mass_background_quantile, 0.75);
  EXPECT_NEAR(estimate_distance_from_votes(vm, h, 0.3, 0.2, 0.2, 0.8, o).apparent_width_px,
              *quartile, 1e-9);
}

TEST(DistanceFromVotes, PeakFractionStopsTheRegionAtBackgroundJustAboveTheThreshold) {
  // The peak 0.8 and a row of 0.3 cells decreasing away from it (a table edge above a 0.2
  // threshold): the paper's rule takes the whole row, half the peak only the peak's cell.
  const VoteMatrix vm = matrix({{0.8f, 0.3f, 0.29f, 0.28f}}, 15);
  const Hypothesis h{0, 0, 0.8f, vm.cell_centre(0, 0)};
  VisionOptions o = paper_rule();
  EXPECT_EQ(estimate_distance_from_votes(vm, h, 0.2, 0.2, 0.0, 0.8, o).apparent_width_px, 60);
  o.association_peak_fraction = 0.5;
  EXPECT_EQ(estimate_distance_from_votes(vm, h, 0.2, 0.2, 0.0, 0.8, o).apparent_width_px, 15);
}

TEST(DistanceFromVotes, SnappedBoxIsNoWiderThanItsHeightTimesTheAspect) {
  // Labels over a 60x15 strip (an object on a labelled table edge): the snapped box is 60 px wide
  // and 15 high, so a square object is taken as 15 px wide.
  const VoteMatrix vm = with_labels(
      matrix({{0, 0, 0, 0}, {0, 0.9f, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}}, 15), {0, 15, 60, 15});
  const Hypothesis h{1, 1, 0.9f, vm.cell_centre(1, 1)};
  VisionOptions o = snapped_to_labels(0.5);
  const auto d = estimate_distance_from_votes(vm, h, 0.5, 0.2, 0.2, 0.8, o);
  EXPECT_EQ(d.bounding_box_px, cv::Rect(0, 15, 60, 15));
  EXPECT_DOUBLE_EQ(d.apparent_width_px, 15.0);
  EXPECT_DOUBLE_EQ(estimate_distance_from_votes(vm, h, 0.5, 0.2, 0.0, 0.8, o).apparent_width_px,
                   60.0);  // without the height: the box's width
}

TEST(DistanceFromVotes, BoxSnapsToTheLabelledPixels) {
  // A 60x60 image, 15 px cells; the object's labelled pixels cover x 12..41, y 12..31, and the
  // only associated cell is (1, 1): its box [15, 30) is snapped to the labels' extent.
  for (int stride : {1, 2}) {
    VoteMatrix vm = matrix({{0, 0, 0, 0}, {0, 0.9f, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}}, 15);
    vm.label_stride = stride;
    vm.labels = cv::Mat(60 / stride, 60 / stride, CV_16S, cv::Scalar(-1));
    vm.labels(cv::Rect(12 / stride, 12 / stride, 30 / stride, 20 / stride)).setTo(3);
    EXPECT_EQ(snap_box_to_labels(vm, {15, 15, 15, 15}, 0.5), cv::Rect(12, 12, 30, 20))
        << "stride " << stride;
    const Hypothesis h{1, 1, 0.9f, vm.cell_centre(1, 1)};
    VisionOptions o = paper_rule();
    EXPECT_EQ(estimate_distance_from_votes(vm, h, 0.5, 0.2, 0.0, 0.8, o).apparent_width_px, 15);
    o.distance_label_fraction = 0.5;
    EXPECT_EQ(estimate_distance_from_votes(vm, h, 0.5, 0.2, 0.0, 0.8, o).apparent_width_px, 30);
  }
}

TEST(DistanceFromVotes, VoteMassIsNotUsedWhenTheSnappedBoxIsWide) {
  // A 150x60 image, 15 px cells: one cell votes (a large object whose other cells fell below half
  // its peak), and the object's labelled pixels span 120 x 45 px.
  std::vector<std::vector<float>> v(4, std::vector<float>(10, 0.1f));
  v[1][4] = 0.9f;
  const VoteMatrix vm = with_labels(matrix(v, 15), {15, 0, 120, 45});
  const Hypothesis h{1, 4, 0.9f, vm.cell_centre(1, 4)};
  // An object 0.2 m wide and 0.075 m high: the aspect rule keeps the box 120 px wide.
  auto width = [&](int max_box_cells) {
    VisionOptions o = snapped_to_labels(0.5);
    o.distance_vote_mass_cells = 3;
    o.distance_vote_mass_background_quantile = 0.75;
    o.distance_vote_mass_max_box_cells = max_box_cells;
    return estimate_distance_from_votes(vm, h, 0.5, 0.2, 0.075, 0.8, o).apparent_width_px;
  };
  const double vote_mass = std::sqrt(225.0 * 0.2 / 0.075);  // one cell at the object's aspect
  EXPECT_NEAR(width(0), vote_mass, 1e-9);
  EXPECT_NEAR(width(8), vote_mass, 1e-9);  // the box, 120 px, is at most 8 cells
  EXPECT_DOUBLE_EQ(width(7), 120.0);       // not any more: the box itself
  EXPECT_EQ(VisionOptions{}.distance_vote_mass_max_box_cells, 0);
}

TEST(DistanceFromVotes, AnObjectUnderOneCellIsCountedAgainstAWhollyCoveredCellsVote) {
  // 15 px cells, background 0.02 (the upper quartile), a wholly covered cell 0.25: a cup under
  // one cell covers 40% of the peak's cell (0.112 = 0.02 + 0.4 * 0.23) and 10% of its right
  // neighbour's (0.043), and clutter above it votes 0.066 and 0.043 (the office's photo behind
  // the cup).
  std::vector<std::vector<float>> v(6, std::vector<float>(6, 0.02f));
  v[3][3] = 0.112f;
  v[3][4] = 0.043f;
  v[2][3] = 0.066f;
  v[2][2] = 0.043f;
  const VoteMatrix vm = matrix(v, 15);
  const Hypothesis h{3, 3, 0.112f, vm.cell_centre(3, 3)};
  const auto cells = associated_cells(vm, h, 0.05, 0.0);  // the peak and the clutter above it
  ASSERT_EQ(cells.size(), 2u);
  // Against the peak: its cell whole plus half and two quarters of a cell in the ring.
  const double ring = 1.0 + 0.5 + 0.25 + 0.25;
  const auto by_peak = vote_mass_width(vm, cells, 0.112, 1.0, 3, 0.75);
  ASSERT_TRUE(by_peak);
  EXPECT_NEAR(*by_peak, std::sqrt(ring * 225), 1e-3);
  // Against 0.25 for a wholly covered cell: the best 2 x 2 cells holding the peak's, 0.7 of a
  // cell (0.4 + 0.2 + 0.1, the peak's with the clutter above it), not the ring's 1.2.
  const auto by_full = vote_mass_width(vm, cells, 0.112, 1.0, 3, 0.75, 0.25);
  ASSERT_TRUE(by_full);
  EXPECT_NEAR(*by_full, std::sqrt(0.7 * 225), 1e-3);
  // A full-cell vote below the peak changes nothing; the options' default is 0.25.
  EXPECT_NEAR(*vote_mass_width(vm, cells, 0.112, 1.0, 3, 0.75, 0.1), *by_peak, 1e-9);
  VisionOptions o;
  o.distance_label_fraction = 0.0;
  EXPECT_DOUBLE_EQ(o.distance_vote_mass_full_cell_vote, 0.25);
  EXPECT_NEAR(estimate_distance_from_votes(vm, h, 0.05, 0.1, 0.1, 0.8, o).apparent_width_px,
              *by_full, 1e-9);
  // Clutter above the threshold leading 4 cells away: too wide for the ring, but the 2 x 2 cells
  // still hold the object when they count under one cell.
  std::vector<std::vector<float>> wide = v;
  for (int r = 0; r < 6; ++r) wide[r][0] = 0.06f;
  wide[2][1] = 0.062f;
  wide[2][2] = 0.064f;
  const VoteMatrix vw = matrix(wide, 15);
  const auto spread = associated_cells(vw, h, 0.05, 0.0);
  ASSERT_EQ(spread.size(), 10u);
  EXPECT_FALSE(vote_mass_width(vw, spread, 0.112, 1.0, 3, 0.75));
  EXPECT_TRUE(vote_mass_width(vw, spread, 0.112, 1.0, 3, 0.75, 0.25));
}

TEST(DistanceFromVotes, SnappedBoxStaysNearTheCellsAboveTheThreshold) {
  // A 150x60 image, 15 px cells: the object's cells (1, 4) and (1, 5) vote, and the labels run
  // along a table the whole width of the frame, 30 px high.
  std::vector<std::vector<float>> v(4, std::vector<float>(10, 0.0f));
  v[1][4] = 0.9f;
  v[1][5] = 0.6f;
  const VoteMatrix vm = with_labels(matrix(v, 15), {0, 15, 150, 30});
  const Hypothesis h{1, 4, 0.9f, vm.cell_centre(1, 4)};
  auto box = [&](int margin) {
    VisionOptions o = snapped_to_labels(0.5);
    o.distance_label_region_margin_cells = margin;
    return estimate_distance_from_votes(vm, h, 0.5, 0.2, 0.0, 0.8, o).bounding_box_px;
  };
  EXPECT_EQ(box(-1), cv::Rect(0, 15, 150, 30));  // anywhere: the table's extent
  EXPECT_EQ(box(0), cv::Rect(60, 15, 30, 15));   // the two cells (the table's rows within them)
  EXPECT_EQ(box(1), cv::Rect(45, 15, 60, 30));
  EXPECT_EQ(VisionOptions{}.distance_label_region_margin_cells, 1);
}

TEST(DistanceFromSift, RejectsBadGeometry) {
  EXPECT_THROW(distance_from_apparent_width(0.2, 0.0, 320, 0.8), std::invalid_argument);
  EXPECT_THROW(distance_from_apparent_width(0.2, 10.0, 320, 0.0), std::invalid_argument);
}

// The carton of box.png pasted onto a white wall at known distances by the pinhole model.
class CompositeDistance : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = new ObjectModel(train_object(testing::box_training_input(), VisionOptions{}));
  }
  static void TearDownTestSuite() { delete model_; }
  static ObjectModel* model_;
};
ObjectModel* CompositeDistance::model_ = nullptr;

TEST_F(CompositeDistance, SiftWithinFivePercentAndVotesWithinSeventyUpTo1p5m) {
  const VisionOptions o;
  const CameraModel cam(o);
  const cv::Mat white(240, 320, CV_8UC3, cv::Scalar::all(255));
  cv::RNG rng(7);
  for (double d : {0.5, 0.75, 1.0, 1.5}) {
    cv::Rect rect;
    const cv::Mat img = testing::composite(model_->training_image, testing::kBoxWidthM, d, white,
                                           {160, 120}, 1.0, 3.0, rng, o, &rect);
    const auto sift =
        estimate_distance_from_sift(match_sift(model_->sift, extract_sift(img), o.sift_ratio),
                                    model_->width_m, model_->roi.width, 320, cam.hfov_rad(1.0), o);
    ASSERT_TRUE(sift) << d;
    EXPECT_EQ(sift->quality, DistanceEstimate::Quality::Adequate) << d;
    EXPECT_NEAR(sift->distance_m, d, 0.05 * d);
    const VoteMatrix vm = compute_vote_matrix(img, model_->rfch, o);
    const auto hyps = find_hypotheses(vm, model_->threshold);
    ASSERT_FALSE(hyps.empty()) << d;
    EXPECT_TRUE(rect.contains(cv::Point(hyps[0].image_point))) << d;
    const auto votes = estimate_distance_from_votes(vm, hyps[0], model_->threshold, model_->width_m,
                                                    0.0, cam.hfov_rad(1.0), paper_rule());
    EXPECT_NEAR(votes.distance_m, d, 0.7 * d);
  }
}

}  // namespace
}  // namespace lookout::vision
