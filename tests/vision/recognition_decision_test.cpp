// The recognition decision beyond the paper (issue 23): absolute match and inlier counts, the
// mapped outline's shape and the scale it implies, each refusal with its reason. Real photos from
// opencv-doc; the chance-match cases are the symptoms the paper's 5% rule let through.
#include "vision/recognition.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "tests/vision/vision_test_support.hpp"

namespace lookout::vision {
namespace {

using testing::load_photo;
using testing::to_camera_size;

VisionOptions geometric() {
  VisionOptions o;
  o.geometric_check = true;
  return o;
}

// An object trained from a whole photo, `width_m` wide; a hand-set threshold (no backgrounds
// needed: the sanity check is skipped or passes on these frames).
ObjectModel train(const std::string& photo, double width_m, const VisionOptions& o) {
  ObjectTrainingInput in;
  in.name = "object";
  in.image = load_photo(photo);
  in.width_m = width_m;
  in.height_m = width_m * in.image.rows / in.image.cols;
  in.manual_threshold = 0.1;
  return train_object(in, o);
}

// A photo at the camera's size, shrunk by `scale` into the top-left corner of a grey frame: the
// object farther away.
cv::Mat frame_of(const std::string& photo, double scale = 1.0) {
  const cv::Mat f = to_camera_size(load_photo(photo));
  cv::Mat out(f.size(), f.type(), cv::Scalar::all(128));
  cv::Mat small;
  cv::resize(f, small, cv::Size(), scale, scale, cv::INTER_AREA);
  small.copyTo(out(cv::Rect(0, 0, small.cols, small.rows)));
  return out;
}

// The Windows logo has 40 training features: a frame of another scene gives it 7-16 matches
// after the ratio test, 4-5 of them on one homography, which the paper's 5% rule accepts.
const char* const kOtherScenes[] = {"messi5.jpg",   "board.jpg",  "leuvenA.jpg",
                                    "building.jpg", "fruits.jpg", "aloeL.jpg"};

TEST(RecognitionDecision, ChanceMatchesInAFrameOfAnotherObjectAreRefused) {
  const VisionOptions o = geometric();
  const ObjectModel logo = train("WindowsLogo.jpg", 0.1, o);
  ASSERT_LT(logo.sift.size(), 60u);
  int passed_the_fraction = 0;
  for (const char* scene : kOtherScenes) {
    const Recognition r = recognize(frame_of(scene), 1.0, logo, CameraModel(o), o, nullptr, true);
    EXPECT_FALSE(r.found) << scene << ": " << describe(r);
    EXPECT_EQ(r.reason, RecognitionReason::TooFewInliers) << scene << ": " << describe(r);
    EXPECT_LT(r.inliers, o.recognition_min_inliers) << scene;
    passed_the_fraction += r.fraction >= o.recognition_fraction;
  }
  // The symptom: the paper's rule would have recognized the logo in these frames.
  EXPECT_GE(passed_the_fraction, 4);
}

TEST(RecognitionDecision, TheirTwistedOutlineIsRefusedToo) {
  // With the inlier minimum at a homography's 4, the outline of those chance planes is what
  // refuses them.
  VisionOptions o = geometric();
  o.recognition_min_matches = 4;
  o.recognition_min_inliers = 4;
  const ObjectModel logo = train("WindowsLogo.jpg", 0.1, o);
  for (const char* scene : kOtherScenes) {
    const Recognition r = recognize(frame_of(scene), 1.0, logo, CameraModel(o), o, nullptr, true);
    EXPECT_FALSE(r.found) << scene << ": " << describe(r);
    EXPECT_EQ(r.reason, RecognitionReason::OutlineNotConvex) << scene << ": " << describe(r);
    ASSERT_EQ(r.outline.size(), 4u) << scene;
  }
}

TEST(RecognitionDecision, APlainlyVisibleObjectWithManyFeaturesIsAcceptedAtALowFraction) {
  const VisionOptions o = geometric();
  const ObjectModel box = train("box.png", testing::kBoxWidthM, o);
  ASSERT_GT(box.sift.size(), 400u);
  // The carton of box_in_scene.png at half the camera's size: about 60 x 50 px.
  const Recognition r =
      recognize(frame_of("box_in_scene.png", 0.5), 1.0, box, CameraModel(o), o, nullptr, true);
  EXPECT_TRUE(r.found) << describe(r);
  EXPECT_EQ(r.reason, RecognitionReason::Accepted);
  EXPECT_LT(r.fraction, o.recognition_fraction) << "the paper's rule would refuse it";
  cv::Rect truth = testing::box_in_scene_rect();
  truth = cv::Rect(truth.x / 2, truth.y / 2, truth.width / 2, truth.height / 2);
  EXPECT_TRUE(truth.contains(cv::Point(r.image_point))) << r.image_point;
  // Without the geometric check the paper's fraction still decides.
  const VisionOptions paper;
  const Recognition p = recognize(frame_of("box_in_scene.png", 0.5), 1.0, box, CameraModel(paper),
                                  paper, nullptr, true);
  EXPECT_FALSE(p.found) << describe(p);
  EXPECT_EQ(p.reason, RecognitionReason::FractionTooLow);
}

TEST(RecognitionDecision, AScaleInconsistentWithTheDistanceIsRefused) {
  const VisionOptions o = geometric();
  const ObjectModel box = train("box.png", testing::kBoxWidthM, o);
  const cv::Mat scene = frame_of("box_in_scene.png");
  const CameraModel cam(o);
  // The carton is about 117 px of 320 wide: 0.6-0.7 m away for a 20 cm face.
  const Recognition near = recognize(scene, 1.0, box, cam, o, nullptr, true, 0.0, 0.6);
  ASSERT_TRUE(near.found) << describe(near);
  ASSERT_TRUE(near.outline_distance_m.has_value());
  EXPECT_NEAR(*near.outline_distance_m, 0.65, 0.1);
  ASSERT_TRUE(near.distance.has_value());
  EXPECT_NEAR(near.distance->distance_m, *near.outline_distance_m, 1e-9);
  for (double expected : {2.5, 0.15}) {
    const Recognition r = recognize(scene, 1.0, box, cam, o, nullptr, true, 0.0, expected);
    EXPECT_FALSE(r.found) << expected << ": " << describe(r);
    EXPECT_EQ(r.reason, RecognitionReason::ScaleInconsistent) << expected;
  }
  // 0 turns the check off.
  VisionOptions unchecked = o;
  unchecked.recognition_max_distance_ratio = 0.0;
  EXPECT_TRUE(recognize(scene, 1.0, box, cam, unchecked, nullptr, true, 0.0, 2.5).found);
}

TEST(RecognitionDecision, FewInliersGiveTheOutlinesDistanceNotTheKeypointMedian) {
  // leuvenB at half size against leuvenA's training: the same facade, recognized from 6-9
  // inliers, fewer than sift_distance_min_inliers: the keypoints' median is not used, the
  // verified outline's size is, as a rough estimate.
  const VisionOptions o = geometric();
  const ObjectModel facade = train("leuvenA.jpg", 2.0, o);
  const Recognition r =
      recognize(frame_of("leuvenB.jpg", 0.5), 1.0, facade, CameraModel(o), o, nullptr, true);
  ASSERT_TRUE(r.found) << describe(r);
  EXPECT_LT(r.inliers, o.sift_distance_min_inliers) << describe(r);
  ASSERT_TRUE(r.distance.has_value()) << describe(r);
  ASSERT_TRUE(r.outline_distance_m.has_value());
  EXPECT_EQ(r.distance->quality, DistanceEstimate::Quality::Rough);
  EXPECT_DOUBLE_EQ(r.distance->distance_m, *r.outline_distance_m);
  // At full size plenty back it, and the facade is nearer (half as far; the 6-9 inliers' outline
  // reads it 0.73x, within the 3x check).
  const Recognition full =
      recognize(frame_of("leuvenB.jpg"), 1.0, facade, CameraModel(o), o, nullptr, true);
  ASSERT_TRUE(full.found) << describe(full);
  ASSERT_TRUE(full.distance.has_value()) << describe(full);
  EXPECT_EQ(full.distance->quality, DistanceEstimate::Quality::Adequate);
  const double ratio = full.distance->distance_m / r.distance->distance_m;
  EXPECT_GT(ratio, 0.35);
  EXPECT_LT(ratio, 0.8);
}

// The failure of a held-out world's aloe (seed 1100, docs/EVALUATION.md, "A wrong distance"):
// the 17 inliers of its frame (zoom 12.67, 7.13 m away, tilt -7.8 degrees), training photo
// (264 x 240 px, 0.43 x 0.392 m) to image. They lie on a band a quarter of the photo tall, so the
// homography's perspective is free: its outline's top edge came out twice its bottom one, and the
// corners put the aloe at 4.7 m. At the inliers the homography's scale is what they measured.
TEST(RecognitionDecision, TheOutlinesDistanceIsTakenWhereTheInliersAre) {
  const float pairs[][4] = {{14.3f, 195.1f, 115.5f, 99.5f},  {21.4f, 180.9f, 121.9f, 84.1f},
                            {24.0f, 148.3f, 123.1f, 49.8f},  {28.8f, 189.5f, 128.6f, 92.1f},
                            {31.9f, 152.1f, 130.6f, 52.7f},  {43.4f, 150.9f, 141.2f, 50.2f},
                            {65.5f, 161.8f, 161.0f, 59.1f},  {66.3f, 186.6f, 161.1f, 85.4f},
                            {74.1f, 197.3f, 167.2f, 96.1f},  {75.8f, 178.9f, 169.6f, 76.9f},
                            {84.4f, 156.7f, 176.8f, 52.1f},  {98.3f, 181.9f, 188.3f, 78.1f},
                            {122.9f, 161.0f, 212.9f, 53.6f}, {135.8f, 166.8f, 225.9f, 58.3f},
                            {182.6f, 174.4f, 267.3f, 61.5f}, {202.8f, 175.7f, 277.9f, 62.1f},
                            {230.1f, 207.4f, 292.8f, 93.6f}};
  std::vector<SiftMatch> matches;
  cv::Point2f centroid(0, 0);
  for (const auto& p : pairs) {
    SiftMatch m;
    m.training_point = {p[0], p[1]};
    m.image_point = {p[2], p[3]};
    matches.push_back(m);
    centroid += m.training_point;
  }
  centroid *= 1.0f / static_cast<float>(matches.size());
  ObjectModel aloe;
  aloe.roi = cv::Rect(0, 0, 264, 240);
  aloe.width_m = 0.43;
  aloe.height_m = 0.392;
  const double focal_px = 4606.8, tilt = -7.8 * std::numbers::pi / 180.0, truth_m = 7.13;
  std::vector<cv::Point2f> outline;
  cv::Mat h;
  const auto inliers = geometric_inliers(matches, aloe, geometric(), &outline, &h);
  ASSERT_GE(static_cast<int>(inliers.size()), 15);
  // The symptom: a perspective no 0.4 m face 7 m away shows (w 1.7 times larger at one corner
  // than another, where at most 1.09 is possible), and corners 1.3x too close (these 17 alone give
  // 5.4 m; with the frame's 7 other matches RANSAC's fit gave 4.7 m).
  EXPECT_GT(outline_depth_spread(h, aloe.roi), 1.5);
  const auto corners = distance_from_outline(outline, aloe, focal_px, tilt);
  ASSERT_TRUE(corners.has_value());
  EXPECT_LT(*corners, 0.8 * truth_m);
  // Where the inliers are: within 5% of the truth.
  const auto local = local_outline(h, aloe.roi, centroid);
  ASSERT_EQ(local.size(), 4u);
  const auto at_inliers = distance_from_outline(local, aloe, focal_px, tilt);
  ASSERT_TRUE(at_inliers.has_value());
  EXPECT_NEAR(*at_inliers, truth_m, 0.05 * truth_m);
}

TEST(RecognitionDecision, TheLocalOutlineIsTheHomographysFirstOrderApproximation) {
  const cv::Rect roi(0, 0, 200, 100);
  // An affine homography is its own approximation, wherever it is taken.
  const cv::Mat affine = (cv::Mat_<double>(3, 3) << 0.8, 0.1, 30, -0.05, 0.9, 20, 0, 0, 1);
  std::vector<cv::Point2f> corners{{0, 0}, {200, 0}, {200, 100}, {0, 100}}, mapped;
  cv::perspectiveTransform(corners, mapped, affine);
  for (const cv::Point2f at : {cv::Point2f(0, 0), cv::Point2f(150, 70)}) {
    const auto local = local_outline(affine, roi, at);
    ASSERT_EQ(local.size(), 4u);
    for (int i = 0; i < 4; ++i) EXPECT_LT(cv::norm(local[i] - mapped[i]), 1e-3) << i;
  }
  // With perspective (w = 1 + 0.01 y) the scale at y = 50 is the homography's there: the mapped
  // point and its neighbours agree with the approximation to first order.
  const cv::Mat tilted = (cv::Mat_<double>(3, 3) << 2, 0, 5, 0, 2, 7, 0, 0.01, 1);
  EXPECT_DOUBLE_EQ(outline_depth_spread(tilted, roi), 2.0);
  EXPECT_DOUBLE_EQ(outline_depth_spread(cv::Mat::eye(3, 3, CV_64F), roi), 1.0);
  const cv::Point2f at(100, 50);
  const auto local = local_outline(tilted, roi, at);
  ASSERT_EQ(local.size(), 4u);
  // The local outline is a parallelogram whose left edge rises by the homography's vertical
  // scale at `at` times the region's height: d/dy of (2 y + 7) / (1 + 0.01 y) at y = 50 is
  // (2 - 0.07) / 2.25.
  EXPECT_NEAR(local[3].y - local[0].y, 100.0 * (2.0 - 0.07) / (1.5 * 1.5), 1e-3);
  std::vector<cv::Point2f> c{at}, m;
  cv::perspectiveTransform(c, m, tilted);
  EXPECT_NEAR((local[0].x + local[2].x) / 2, m[0].x, 1e-3);
  EXPECT_NEAR((local[0].y + local[2].y) / 2, m[0].y, 1e-3);
  // A corner behind the camera has no depth spread; a point behind it no local outline.
  const cv::Mat behind = (cv::Mat_<double>(3, 3) << 1, 0, 0, 0, 1, 0, -0.01, 0, 1);
  EXPECT_TRUE(std::isinf(outline_depth_spread(behind, roi)));
  EXPECT_TRUE(local_outline(behind, roi, cv::Point2f(150, 0)).empty());
  EXPECT_TRUE(local_outline(cv::Mat(), roi, at).empty());
}

TEST(RecognitionDecision, EveryReasonHasAName) {
  for (auto reason : {RecognitionReason::Accepted, RecognitionReason::SanityFailed,
                      RecognitionReason::TooFewMatches, RecognitionReason::FractionTooLow,
                      RecognitionReason::TooFewInliers, RecognitionReason::OutlineNotConvex,
                      RecognitionReason::OutlineArea, RecognitionReason::OutlineAspect,
                      RecognitionReason::ScaleInconsistent}) {
    EXPECT_STRNE(to_string(reason), "?");
  }
}

}  // namespace
}  // namespace lookout::vision
