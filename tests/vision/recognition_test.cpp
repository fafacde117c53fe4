#include "vision/recognition.hpp"

#include <gtest/gtest.h>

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

TEST(Sift, RejectsBadImages) {
  EXPECT_THROW(extract_sift(cv::Mat()), std::invalid_argument);
  EXPECT_THROW(extract_sift(cv::Mat(20, 20, CV_8UC2, cv::Scalar::all(0))), std::invalid_argument);
  EXPECT_THROW(extract_sift(cv::Mat(20, 20, CV_32FC1, cv::Scalar::all(0))), std::invalid_argument);
}

}  // namespace
}  // namespace lookout::vision
