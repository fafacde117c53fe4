// The recognition decision beyond the paper (issue 23): absolute match and inlier counts, the
// mapped outline's shape and the scale it implies, each refusal with its reason. Real photos from
// opencv-doc; the chance-match cases are the symptoms the paper's 5% rule let through.
#include "vision/recognition.hpp"

#include <gtest/gtest.h>

#include <string>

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
