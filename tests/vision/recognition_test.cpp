#include "vision/recognition.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <tuple>
#include <vector>

#include <opencv2/features2d.hpp>

#include "tests/vision/vision_test_support.hpp"

namespace lookout::vision {
namespace {

using testing::box_in_scene_rect;
using testing::load_photo;
using testing::to_camera_size;

class BoxRecognition : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = new ObjectModel(train_object(testing::box_training_input(), VisionOptions{}));
  }
  static void TearDownTestSuite() { delete model_; }
  static ObjectModel* model_;
};
ObjectModel* BoxRecognition::model_ = nullptr;

TEST_F(BoxRecognition, FindsTheCartonInTheRealScene) {
  const VisionOptions o;
  const Recognition r =
      recognize(to_camera_size(load_photo("box_in_scene.png")), 1.0, *model_, CameraModel(o), o);
  EXPECT_TRUE(r.sanity_passed);
  EXPECT_TRUE(r.found);
  EXPECT_GE(r.fraction, o.recognition_fraction);
  EXPECT_EQ(r.training_features, static_cast<int>(model_->sift.size()));
  EXPECT_TRUE(box_in_scene_rect().contains(cv::Point(r.image_point))) << r.image_point;
  EXPECT_TRUE(r.distance.has_value());
}

TEST_F(BoxRecognition, GeometricCheckOutlineOverlapsTheCarton) {
  VisionOptions o;
  o.geometric_check = true;
  const Recognition r =
      recognize(to_camera_size(load_photo("box_in_scene.png")), 1.0, *model_, CameraModel(o), o);
  ASSERT_TRUE(r.found);
  ASSERT_EQ(r.outline.size(), 4u);
  const cv::Rect outline = cv::boundingRect(r.outline);
  const cv::Rect truth = box_in_scene_rect();
  const double iou = static_cast<double>((outline & truth).area()) / (outline | truth).area();
  EXPECT_GT(iou, 0.6) << outline;
}

TEST_F(BoxRecognition, NotFoundInPhotosWithoutIt) {
  const VisionOptions o;
  VisionOptions geometric;
  geometric.geometric_check = true;
  for (const char* name : {"stuff.jpg", "messi5.jpg", "left.jpg", "board.jpg", "leuvenA.jpg"}) {
    const cv::Mat photo = load_photo(name);
    // At the camera's 320x240 the paper's 5% rule alone rejects them...
    EXPECT_FALSE(
        recognize(to_camera_size(photo), 1.0, *model_, CameraModel(o), o, nullptr, true).found)
        << name;
    // ...and at full resolution, where the ratio test lets more chance matches through, the
    // geometric check does.
    EXPECT_FALSE(
        recognize(photo, 1.0, *model_, CameraModel(geometric), geometric, nullptr, true).found)
        << name;
  }
}

TEST_F(BoxRecognition, SanityCheckStopsSiftOnAPlainImage) {
  const VisionOptions o;
  const Recognition r =
      recognize(cv::Mat(240, 320, CV_8UC3, cv::Scalar::all(255)), 1.0, *model_, CameraModel(o), o);
  EXPECT_FALSE(r.sanity_passed);
  EXPECT_FALSE(r.found);
  EXPECT_EQ(r.matches, 0);
}

// An object trained on two photos (the carton, and a butterfly photo of the same size at another
// pixel size) is recognized in a frame of either, on the photo the frame shows, with that photo's
// size-to-pixel relation; the carton alone does not recognize the butterfly's frame.
class TwoPhotoRecognition : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = new ObjectModel(train_object(testing::two_photo_training_input(), VisionOptions{}));
  }
  static void TearDownTestSuite() { delete model_; }
  // Face `photo` (0: the carton, 1: the butterfly) `distance_m` straight ahead, on a real scene.
  static cv::Mat frame_of(int photo, double distance_m, const VisionOptions& o) {
    cv::RNG rng(5);
    const cv::Mat face = photo == 0 ? testing::load_photo("box.png") : testing::second_face_photo();
    return testing::composite(face, testing::kBoxWidthM, distance_m, load_photo("stuff.jpg"),
                              {170, 110}, 1.0, 2.0, rng, o);
  }
  static ObjectModel* model_;
};
ObjectModel* TwoPhotoRecognition::model_ = nullptr;

TEST_F(TwoPhotoRecognition, RecognizedFromAFrameShowingEitherPhoto) {
  VisionOptions geometric;
  geometric.geometric_check = true;
  for (const VisionOptions& o : {VisionOptions{}, geometric}) {
    for (int photo : {0, 1}) {
      SCOPED_TRACE("photo " + std::to_string(photo) + (o.geometric_check ? ", geometric" : ""));
      const double distance_m = 0.6;
      const Recognition r = recognize(frame_of(photo, distance_m, o), 1.0, *model_, CameraModel(o),
                                      o, nullptr, false, 0.0, distance_m);
      EXPECT_TRUE(r.found) << describe(r);
      EXPECT_EQ(r.photo, photo) << describe(r);
      EXPECT_EQ(r.photos, 2);
      EXPECT_EQ(r.training_features, static_cast<int>(model_->photo(photo).sift.size()));
      EXPECT_NE(describe(r).find("(photo " + std::to_string(photo + 1) + " of 2)"),
                std::string::npos)
          << describe(r);
      EXPECT_NEAR(r.image_point.x, 170, 12) << describe(r);
      EXPECT_NEAR(r.image_point.y, 110, 12) << describe(r);
      ASSERT_TRUE(r.distance) << describe(r);
      // The butterfly's 240 px measured with the carton's 320 would put it 4/3 too far.
      EXPECT_NEAR(r.distance->distance_m, distance_m, 0.12 * distance_m) << describe(r);
    }
  }
}

TEST_F(TwoPhotoRecognition, TheFirstPhotoAloneDoesNotRecognizeTheSecond) {
  VisionOptions o;
  o.geometric_check = true;
  const ObjectModel carton = train_object(testing::box_training_input(), o);
  const cv::Mat frame = frame_of(1, 0.6, o);
  const Recognition alone = recognize(frame, 1.0, carton, CameraModel(o), o, nullptr, true);
  EXPECT_FALSE(alone.found) << describe(alone);
  EXPECT_EQ(alone.photos, 1);
  EXPECT_EQ(describe(alone).find("(photo "), std::string::npos);
  // Nor is the two-photo object recognized in a scene of neither.
  for (const char* name : {"messi5.jpg", "left.jpg", "board.jpg"}) {
    const Recognition r =
        recognize(to_camera_size(load_photo(name)), 1.0, *model_, CameraModel(o), o, nullptr, true);
    EXPECT_FALSE(r.found) << name << ": " << describe(r);
  }
}

// (training point, image point, distance) of every match, sorted: SIFT gives several keys at one
// point (one per orientation), so matches are compared as a whole.
using MatchList = std::vector<std::tuple<float, float, float, float, float>>;

MatchList sorted(MatchList m) {
  std::sort(m.begin(), m.end());
  return m;
}

// What match_sift must return: cv::BFMatcher's two nearest neighbours, Lowe's ratio, the closest
// image key per training key.
MatchList reference_matches(const SiftFeatures& training, const SiftFeatures& image, double ratio) {
  std::vector<std::vector<cv::DMatch>> knn;
  cv::BFMatcher(cv::NORM_L2).knnMatch(image.descriptors, training.descriptors, knn, 2);
  std::map<int, cv::DMatch> best;
  for (const auto& m : knn) {
    if (m.size() < 2 || m[0].distance >= ratio * m[1].distance) continue;
    auto it = best.find(m[0].trainIdx);
    if (it == best.end() || it->second.distance > m[0].distance) best[m[0].trainIdx] = m[0];
  }
  MatchList out;
  for (const auto& [t, m] : best) {
    const cv::Point2f tp = training.keypoints[t].pt, ip = image.keypoints[m.queryIdx].pt;
    out.emplace_back(tp.x, tp.y, ip.x, ip.y, m.distance);
  }
  return sorted(out);
}

void expect_same_matches(const SiftFeatures& training, const SiftFeatures& image) {
  const MatchList reference = reference_matches(training, image, 0.8);
  MatchList matches;
  for (const auto& m : match_sift(training, image, 0.8)) {
    matches.emplace_back(m.training_point.x, m.training_point.y, m.image_point.x, m.image_point.y,
                         m.descriptor_distance);
  }
  matches = sorted(matches);
  ASSERT_EQ(matches.size(), reference.size());
  for (size_t i = 0; i < matches.size(); ++i) {
    const auto& [tx, ty, ix, iy, d] = matches[i];
    const auto& [rtx, rty, rix, riy, rd] = reference[i];
    EXPECT_EQ(cv::Point2f(tx, ty), cv::Point2f(rtx, rty)) << i;
    EXPECT_EQ(cv::Point2f(ix, iy), cv::Point2f(rix, riy)) << i;
    EXPECT_NEAR(d, rd, 1e-3f * rd) << i;
  }
}

TEST(Sift, MatchingFindsWhatTheBruteForceMatcherFinds) {
  const SiftFeatures training = extract_sift(load_photo("box.png"));
  const SiftFeatures scene = extract_sift(load_photo("box_in_scene.png"));
  ASSERT_GT(training.size(), 100u);
  ASSERT_GT(scene.size(), 100u);
  expect_same_matches(training, scene);
  // Image key counts that are not a multiple of the four compared at once.
  for (int n : {1, 2, 3, 5, 7}) {
    SiftFeatures few;
    few.keypoints.assign(scene.keypoints.begin(), scene.keypoints.begin() + n);
    few.descriptors = scene.descriptors.rowRange(0, n).clone();
    expect_same_matches(training, few);
  }
}

TEST(Sift, FromTheImagesOwnResolutionKeepsTheCoarserKeysInImageCoordinates) {
  const cv::Mat scene = load_photo("box_in_scene.png");
  const SiftFeatures doubled = extract_sift(scene);
  const SiftFeatures own = extract_sift(scene, cv::Mat(), false);
  // Lowe's first octave (the doubled image) holds most keys; the rest are found again.
  ASSERT_GT(own.size(), 50u);
  EXPECT_LT(own.size(), doubled.size() / 2);
  EXPECT_EQ(own.descriptors.rows, static_cast<int>(own.size()));
  int near_a_doubled_key = 0;
  for (const auto& k : own.keypoints) {
    EXPECT_TRUE(cv::Rect(0, 0, scene.cols, scene.rows).contains(k.pt)) << k.pt;
    near_a_doubled_key +=
        std::any_of(doubled.keypoints.begin(), doubled.keypoints.end(), [&](const cv::KeyPoint& d) {
          return cv::norm(d.pt - k.pt) < 0.25 * k.size && std::abs(d.size - k.size) < 0.3 * k.size;
        });
  }
  EXPECT_GT(near_a_doubled_key, static_cast<int>(0.6 * own.size()));
}

TEST(Sift, RejectsBadImages) {
  EXPECT_THROW(extract_sift(cv::Mat()), std::invalid_argument);
  EXPECT_THROW(extract_sift(cv::Mat(20, 20, CV_8UC2, cv::Scalar::all(0))), std::invalid_argument);
  EXPECT_THROW(extract_sift(cv::Mat(20, 20, CV_32FC1, cv::Scalar::all(0))), std::invalid_argument);
}

}  // namespace
}  // namespace lookout::vision
