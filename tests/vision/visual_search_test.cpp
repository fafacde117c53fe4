#include "vision/visual_search.hpp"

#include <algorithm>
#include <functional>
#include <iostream>

#include <gtest/gtest.h>

#include "tests/vision/vision_test_support.hpp"

namespace lookout::vision {
namespace {

using testing::composite;
using testing::kBoxWidthM;

class Search : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    db_ = new ObjectDatabase;
    db_->add(train_object(testing::box_training_input(), VisionOptions{}));
  }
  static void TearDownTestSuite() { delete db_; }

  // The carton straight ahead at `distance_m`, as seen at `zoom`, on a white wall.
  cv::Mat box_at(double distance_m, double zoom) {
    cv::RNG rng(11);
    return composite(db_->get("box").training_image, kBoxWidthM, distance_m, white(), {160, 120},
                     zoom, 2.0, rng, options_);
  }
  static cv::Mat white() { return cv::Mat(240, 320, CV_8UC3, cv::Scalar::all(255)); }
  // The carton at 1 m: the initial frame, then its middle request answered by a frame zoomed
  // twice past the initial estimate's final zoom (three_rooms' robot, closer than its first
  // estimate). Returns that frame's camera and sets `final_zoom` to the initial estimate's.
  CameraState answer_middle_zoomed_past_final(VisualSearch& s, double& final_zoom) {
    s.process({box_at(1.0, 1.0), {0, 0, 1}});
    const auto middle = s.next_request();
    EXPECT_TRUE(middle && middle->step == SearchStep::Middle);
    if (!middle) return {};
    final_zoom = s.transitions().back().final_zoom;
    CameraState over = middle->camera;
    over.zoom = 2.0 * final_zoom;
    s.process({box_at(1.0, over.zoom), over});
    EXPECT_EQ(s.transitions().back().request_id, middle->id);
    return over;
  }
  std::vector<Decision> decisions(const VisualSearch& s, int request) {
    std::vector<Decision> out;
    for (const auto& t : s.transitions()) {
      if (t.request_id == request) out.push_back(t.decision);
    }
    return out;
  }

  static ObjectDatabase* db_;
  VisionOptions options_;
};
ObjectDatabase* Search::db_ = nullptr;

TEST_F(Search, StartsWithTheViewAtNoZoom) {
  VisualSearch s(*db_, {"box"}, {0.4, -0.1, 1.0}, {}, options_);
  const auto r = s.next_request();
  ASSERT_TRUE(r);
  EXPECT_EQ(r->step, SearchStep::Initial);
  EXPECT_DOUBLE_EQ(r->camera.pan_rad, 0.4);
  EXPECT_DOUBLE_EQ(r->camera.zoom, 1.0);
  EXPECT_EQ(r->objects, std::vector<std::string>{"box"});
  EXPECT_THROW(VisualSearch(*db_, {"unicorn"}, {}, {}, options_), std::out_of_range);
}

TEST_F(Search, NoHypothesisEndsTheSearch) {
  VisualSearch s(*db_, {"box"}, {}, {}, options_);
  s.process({white(), {0, 0, 1}});
  EXPECT_TRUE(s.done());
  EXPECT_EQ(decisions(s, 0), std::vector<Decision>{Decision::NoHypothesis});
  EXPECT_TRUE(s.found().empty());
}

TEST_F(Search, CloseObjectIsRecognizedAtOnceAndLocalized) {
  // The composite gives the carton fewer inliers than an adequate distance needs; the
  // confirming frame that asks for is tested on its own below.
  options_.confirm_rough_recognitions = false;
  // At 0.22 m the carton is wider than the image: Eq. 1 asks for less than 1.2x.
  VisualSearch close(*db_, {"box"}, {}, {}, options_);
  close.process({box_at(0.22, 1.0), {0, 0, 1}});
  ASSERT_GE(close.transitions().size(), 2u)
      << to_string(close.transitions()[0].decision) << " " << close.transitions()[0].final_zoom;
  EXPECT_EQ(close.transitions()[0].decision, Decision::RecognizeNow);
  EXPECT_EQ(close.transitions()[1].decision, Decision::Recognized);
  EXPECT_TRUE(close.done());
  ASSERT_EQ(close.found().size(), 1u);
  const FoundObject& f = close.found()[0];
  EXPECT_EQ(f.distance.method, DistanceEstimate::Method::Sift);
  EXPECT_NEAR(f.distance.distance_m, 0.22, 0.022);
  EXPECT_NEAR(f.position_m.x(), 0.22, 0.03);
  EXPECT_NEAR(f.position_m.y(), 0.0, 0.02);
  EXPECT_NEAR(f.position_m.z(), 1.0, 0.02);
}

TEST_F(Search, ShortCutGoesFromInitialStraightToFinal) {
  // The composite gives the carton fewer inliers than an adequate distance needs; the
  // confirming frame that asks for is tested on its own below.
  options_.confirm_rough_recognitions = false;
  VisualSearch s(*db_, {"box"}, {}, {}, options_);
  s.process({box_at(0.5, 1.0), {0, 0, 1}});
  EXPECT_EQ(decisions(s, 0), std::vector<Decision>{Decision::ShortcutToFinal});
  const auto r = s.next_request();
  ASSERT_TRUE(r);
  EXPECT_EQ(r->step, SearchStep::Final);
  // SIFT distance (needed zoom < 3x): Eq. 1 for 0.2 m at 0.5 m is about 2.2x.
  const CameraModel cam(options_);
  const double expected = required_magnification(0.5, kBoxWidthM, testing::kBoxHeightM,
                                                 db_->get("box").training_size_px(), cam)
                              .magnification;
  EXPECT_NEAR(r->camera.zoom, expected, 0.1 * expected);
  // The final frame: recognition.
  s.process({box_at(0.5, r->camera.zoom), r->camera});
  EXPECT_EQ(decisions(s, r->id), std::vector<Decision>{Decision::Recognized});
  ASSERT_EQ(s.found().size(), 1u);
  EXPECT_NEAR(s.found()[0].distance.distance_m, 0.5, 0.05);
  EXPECT_TRUE(s.done());
}

TEST_F(Search, FarObjectGoesThroughTheMiddleStep) {
  // Labelling every pixel, as the paper: on the default stride-2 lattice the strict monotone-path
  // box at the middle zoom covers a third of the carton (2.8 m for 1 m), just past the 3x rule
  // that would have asked SIFT, and the search zooms too far (docs/EVALUATION.md, vision).
  options_.rfch.label_stride_px = 1;
  ObjectDatabase db;
  db.add(train_object(testing::box_training_input(), options_));
  VisualSearch s(db, {"box"}, {}, {}, options_);
  s.process({box_at(1.0, 1.0), {0, 0, 1}});
  EXPECT_EQ(decisions(s, 0), std::vector<Decision>{Decision::ToMiddle});
  const auto middle = s.next_request();
  ASSERT_TRUE(middle);
  EXPECT_EQ(middle->step, SearchStep::Middle);
  EXPECT_GT(middle->camera.zoom, 1.8);  // desired middle zoom is beyond the short-cut range
  EXPECT_EQ(middle->objects, std::vector<std::string>{"box"});
  s.process({box_at(1.0, middle->camera.zoom), middle->camera});
  const auto d = decisions(s, middle->id);
  ASSERT_FALSE(d.empty());
  // From the middle step on to the final step, straight to recognition when already within 1.2x,
  // or, when the rough vote-matrix estimate still asks for much more zoom, one more middle step.
  EXPECT_TRUE(d[0] == Decision::ToFinal || d[0] == Decision::RecognizeNow ||
              d[0] == Decision::RepeatMiddle)
      << to_string(d[0]);
  for (int frames = 0; frames < 4 && !s.done(); ++frames) {
    const auto next = s.next_request();
    EXPECT_GT(next->camera.zoom, middle->camera.zoom);
    s.process({box_at(1.0, next->camera.zoom), next->camera});
  }
  EXPECT_TRUE(s.done());
  ASSERT_EQ(s.found().size(), 1u);
  EXPECT_NEAR(s.found()[0].distance.distance_m, 1.0, 0.1);
}

TEST_F(Search, AHypothesisFarBeyondTheViewsReachIsNotFollowed) {
  // The carton at 3 m: its first frame's estimate is about 3 m.
  const cv::Mat far = box_at(3.0, 1.0);
  options_.planned_reach_factor = 3.0;
  {
    // Planned to be found within 0.5 m from here: 3 m is more than planned_reach_factor (3)
    // times that, so the view's other locations are left to the views that cover them.
    VisualSearch s(*db_, {"box"}, {}, {}, options_, {}, {0.5});
    s.process({far, {0, 0, 1}});
    EXPECT_EQ(decisions(s, 0), std::vector<Decision>{Decision::BeyondReach});
    EXPECT_TRUE(s.done());
  }
  {
    // Planned within 2 m: 3 m is within the estimate's error, the hypothesis is followed.
    VisualSearch s(*db_, {"box"}, {}, {}, options_, {}, {2.0});
    s.process({far, {0, 0, 1}});
    ASSERT_EQ(decisions(s, 0).size(), 1u);
    EXPECT_NE(decisions(s, 0)[0], Decision::BeyondReach);
    EXPECT_FALSE(s.done());
  }
  {
    // No reach (the exhaustive planner's views), or the check off (the default): followed.
    VisualSearch unbounded(*db_, {"box"}, {}, {}, options_, {}, {0.0});
    unbounded.process({far, {0, 0, 1}});
    EXPECT_NE(decisions(unbounded, 0)[0], Decision::BeyondReach);
    options_.planned_reach_factor = 0.0;
    VisualSearch off(*db_, {"box"}, {}, {}, options_, {}, {0.5});
    off.process({far, {0, 0, 1}});
    EXPECT_NE(decisions(off, 0)[0], Decision::BeyondReach);
  }
  EXPECT_THROW(VisualSearch(*db_, {"box"}, {}, {}, options_, {}, {1.0, 2.0}),
               std::invalid_argument);
}

TEST_F(Search, MiddleFrameOfAnObjectLargerThanTrainedIsMeasuredBySift) {
  // The composite gives the carton fewer inliers than an adequate distance needs; the
  // confirming frame that asks for is tested on its own below.
  options_.confirm_rough_recognitions = false;
  // The carton, twice its training size, splits into vote clusters and the strongest alone puts
  // it several times too far; the estimate that led here says it is big enough for SIFT, and
  // SIFT measures it.
  VisualSearch s(*db_, {"box"}, {}, {}, options_);
  double final_zoom = 0.0;
  const CameraState over = answer_middle_zoomed_past_final(s, final_zoom);
  ASSERT_FALSE(HasFailure());
  const auto& t = s.transitions().back();
  ASSERT_TRUE(t.distance);
  EXPECT_EQ(t.distance->method, DistanceEstimate::Method::Sift);
  EXPECT_NEAR(t.distance->distance_m, 1.0, 0.25);
  EXPECT_LT(t.final_zoom, over.zoom);
  // Recognized at once in that frame, twice past the zoom its distance asks for: localized, then
  // taken once more at that zoom, whose recognition replaces the first.
  EXPECT_EQ(t.decision, Decision::Recognized);
  ASSERT_EQ(s.found().size(), 1u);
  EXPECT_EQ(s.found()[0].camera.zoom, over.zoom);
  const auto retake = s.next_request();
  ASSERT_TRUE(retake);
  EXPECT_EQ(retake->step, SearchStep::Final);
  EXPECT_NEAR(retake->camera.zoom, final_zoom, 0.3 * final_zoom);
  s.process({box_at(1.0, retake->camera.zoom), retake->camera});
  ASSERT_EQ(s.found().size(), 1u);
  EXPECT_EQ(s.found()[0].camera.zoom, retake->camera.zoom);
  EXPECT_NEAR(s.found()[0].distance.distance_m, 1.0, 0.1);
  EXPECT_TRUE(s.done());  // once only
}

TEST_F(Search, AnObjectNotRecognizedFarPastTheFinalZoomIsTakenAtIt) {
  // The middle frame twice past the final zoom shows the carton's centre: 15% of its training
  // features match, against 20% of the whole carton at the final zoom. With recognition at 18%
  // the first fails, and the final step's frame at Eq. 1's zoom follows, once.
  options_.recognition_fraction = 0.18;
  for (const bool carton_there : {true, false}) {
    VisualSearch s(*db_, {"box"}, {}, {}, options_);
    double final_zoom = 0.0;
    const CameraState over = answer_middle_zoomed_past_final(s, final_zoom);
    ASSERT_FALSE(HasFailure());
    const auto& t = s.transitions().back();
    EXPECT_EQ(t.decision, Decision::NotRecognized);
    EXPECT_LT(t.final_zoom * options_.retake_zoom_factor, over.zoom);
    const auto final_request = s.next_request();
    ASSERT_TRUE(final_request);
    EXPECT_EQ(final_request->step, SearchStep::Final);
    EXPECT_NEAR(final_request->camera.zoom, t.final_zoom, 1e-9);
    EXPECT_EQ(final_request->camera.pan_rad, over.pan_rad);
    s.process(
        {carton_there ? box_at(1.0, final_request->camera.zoom) : white(), final_request->camera});
    EXPECT_EQ(s.found().size(), carton_there ? 1u : 0u);
    if (carton_there) {
      EXPECT_NEAR(s.found()[0].distance.distance_m, 1.0, 0.1);
    }
    EXPECT_TRUE(s.done());  // once only
  }
}

TEST_F(Search, AFailedRetakeKeepsTheFirstRecognition) {
  // The composite gives the carton fewer inliers than an adequate distance needs; the
  // confirming frame that asks for is tested on its own below.
  options_.confirm_rough_recognitions = false;
  VisualSearch s(*db_, {"box"}, {}, {}, options_);
  double final_zoom = 0.0;
  const CameraState over = answer_middle_zoomed_past_final(s, final_zoom);
  ASSERT_FALSE(HasFailure());
  ASSERT_EQ(s.found().size(), 1u);
  const auto retake = s.next_request();
  ASSERT_TRUE(retake && retake->step == SearchStep::Final);
  s.process({white(), retake->camera});  // the object gone from the retake's frame
  ASSERT_EQ(s.found().size(), 1u);
  EXPECT_EQ(s.found()[0].camera.zoom, over.zoom);
  EXPECT_TRUE(s.done());
}

// A recognition from fewer inliers than an adequate distance needs (here every one: the minimum
// raised past what the carton gives) is reported only when a second frame, centred on it at the
// zoom that fits it, recognizes it at the same place.
TEST_F(Search, ARecognitionFromFewInliersIsReportedOnlyWhenASecondFrameConfirmsIt) {
  options_.sift_distance_min_inliers = 10000;
  for (const bool object_in_second_frame : {true, false}) {
    VisualSearch s(*db_, {"box"}, {}, {}, options_);
    s.process({box_at(0.22, 1.0), {0, 0, 1}});
    EXPECT_EQ(decisions(s, 0),
              (std::vector<Decision>{Decision::RecognizeNow, Decision::ToConfirm}));
    EXPECT_TRUE(s.found().empty());
    const auto confirm = s.next_request();
    ASSERT_TRUE(confirm && confirm->step == SearchStep::Final);
    s.process(
        {object_in_second_frame ? box_at(0.22, confirm->camera.zoom) : white(), confirm->camera});
    EXPECT_TRUE(s.done());
    if (object_in_second_frame) {
      EXPECT_EQ(decisions(s, confirm->id), std::vector<Decision>{Decision::Recognized});
      ASSERT_EQ(s.found().size(), 1u);
      EXPECT_NEAR(s.found()[0].position_m.x(), 0.22, 0.03);
    } else {
      EXPECT_EQ(decisions(s, confirm->id), std::vector<Decision>{Decision::Unconfirmed});
      EXPECT_TRUE(s.found().empty());
    }
  }
  // Off: the first recognition is reported at once.
  options_.confirm_rough_recognitions = false;
  VisualSearch s(*db_, {"box"}, {}, {}, options_);
  s.process({box_at(0.22, 1.0), {0, 0, 1}});
  EXPECT_EQ(s.found().size(), 1u);
  EXPECT_TRUE(s.done());
}

TEST_F(Search, MiddleStepRepeatsWhenTheCameraDidNotZoomEnough) {
  VisualSearch s(*db_, {"box"}, {}, {}, options_);
  s.process({box_at(1.0, 1.0), {0, 0, 1}});
  const auto middle = s.next_request();
  ASSERT_TRUE(middle && middle->step == SearchStep::Middle);
  // The camera answers at 1x: the new desired middle zoom is not within 1.8x of it.
  CameraState reported = middle->camera;
  reported.zoom = 1.0;
  s.process({box_at(1.0, 1.0), reported});
  EXPECT_EQ(decisions(s, middle->id), std::vector<Decision>{Decision::RepeatMiddle});
  const auto again = s.next_request();
  ASSERT_TRUE(again);
  EXPECT_EQ(again->step, SearchStep::Middle);
  // Repeats are bounded: after max_middle_repeats the middle step moves on to the final one.
  for (int i = 0; i < options_.max_middle_repeats; ++i) {
    auto r = s.next_request();
    ASSERT_TRUE(r && r->step == SearchStep::Middle);
    CameraState at1 = r->camera;
    at1.zoom = 1.0;
    s.process({box_at(1.0, 1.0), at1});
  }
  const auto last = s.next_request();
  ASSERT_TRUE(last);
  EXPECT_EQ(last->step, SearchStep::Final);
}

TEST_F(Search, FinalStepSanityCheckAndSiftFailures) {
  {
    VisualSearch s(*db_, {"box"}, {}, {}, options_);
    s.process({box_at(0.5, 1.0), {0, 0, 1}});
    const auto fin = s.next_request();
    ASSERT_TRUE(fin && fin->step == SearchStep::Final);
    s.process({white(), fin->camera});  // nothing there after zooming
    EXPECT_EQ(decisions(s, fin->id), std::vector<Decision>{Decision::SanityFailed});
    EXPECT_TRUE(s.found().empty());
  }
  {
    VisionOptions o = options_;
    o.sanity_check_factor = 0.0;  // let SIFT run on a photo without the carton
    VisualSearch s(*db_, {"box"}, {}, {}, o);
    s.process({box_at(0.5, 1.0), {0, 0, 1}});
    const auto fin = s.next_request();
    ASSERT_TRUE(fin && fin->step == SearchStep::Final);
    s.process({testing::to_camera_size(testing::load_photo("fruits.jpg")), fin->camera});
    EXPECT_EQ(decisions(s, fin->id), std::vector<Decision>{Decision::NotRecognized});
    EXPECT_TRUE(s.found().empty());
  }
}

TEST_F(Search, BadFramesAreRejectedWithoutLosingTheRequest) {
  VisualSearch s(*db_, {"box"}, {}, {}, options_);
  EXPECT_THROW(s.process({cv::Mat(), {}}), std::invalid_argument);
  EXPECT_THROW(s.process({cv::Mat(240, 320, CV_8UC2, cv::Scalar::all(0)), {}}),
               std::invalid_argument);
  EXPECT_THROW(s.process({cv::Mat(240, 320, CV_32FC3, cv::Scalar::all(0)), {}}),
               std::invalid_argument);
  EXPECT_THROW(s.process({cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(0)), {}}),
               std::invalid_argument);  // not the camera's 320x240
  ASSERT_TRUE(s.next_request());
  EXPECT_EQ(s.next_request()->step, SearchStep::Initial);
  s.process({white(), {0, 0, 1}});
  EXPECT_THROW(s.process({white(), {0, 0, 1}}), std::invalid_argument);  // nothing pending
}

// A simulated PTZ camera over a textured wall: the whole search through the Camera interface.
class WallCamera : public Camera {
 public:
  explicit WallCamera(const testing::PlaneScene& scene) : scene_(scene) {}
  Frame capture(const CameraState& requested) override {
    ++captures;
    return {scene_.render(requested), requested};
  }
  int captures = 0;

 private:
  const testing::PlaneScene& scene_;
};

TEST_F(Search, FindsAndLocalizesTheCartonOnAWallThroughTheCameraInterface) {
  // Wall 2 m ahead, 4 m x 3 m at 800 px/m; the carton's centre 0.3 m right of and 0.1 m above
  // the camera axis.
  const double depth = 2.0, px_per_m = 800;
  cv::Mat wall(3 * 800, 4 * 800, CV_8UC3, cv::Scalar::all(255));
  const cv::Mat box = db_->get("box").training_image;
  cv::Mat scaled;
  cv::resize(box, scaled, cv::Size(), kBoxWidthM * px_per_m / box.cols,
             kBoxWidthM * px_per_m / box.cols, cv::INTER_AREA);
  const cv::Point centre(wall.cols / 2 + static_cast<int>(0.3 * px_per_m),
                         wall.rows / 2 - static_cast<int>(0.1 * px_per_m));
  scaled.copyTo(wall(
      cv::Rect(centre.x - scaled.cols / 2, centre.y - scaled.rows / 2, scaled.cols, scaled.rows)));
  const testing::PlaneScene scene(wall, 4.0, depth, options_);
  // Lowe's doubled frames (the default), and from the frames' own resolution (sift_coarse_frames).
  for (const bool coarse : {false, true}) {
    SCOPED_TRACE(coarse ? "coarse frames" : "doubled frames");
    VisionOptions o = options_;
    o.sift_coarse_frames = coarse;
    WallCamera camera(scene);
    const RobotPose robot{5.0, 1.0, 0.0};
    VisualSearch s(*db_, {"box"}, {0, 0, 1}, robot, o);
    const auto found = run_visual_search(s, camera);
    ASSERT_EQ(found.size(), 1u) << "frames " << camera.captures;
    std::cout << "frames " << camera.captures << " zoom " << found[0].camera.zoom << " distance "
              << found[0].distance.distance_m << " position " << found[0].position_m.transpose()
              << "\n";
    EXPECT_EQ(found[0].name, "box");
    EXPECT_GE(camera.captures, 2);  // it had to zoom
    EXPECT_GT(found[0].camera.zoom, 3.0);
    EXPECT_NEAR(found[0].position_m.x(), 5.0 + depth, 0.15 * depth);
    EXPECT_NEAR(found[0].position_m.y(), 1.0 - 0.3, 0.05);
    EXPECT_NEAR(found[0].position_m.z(), 1.0 + 0.1, 0.05);
    EXPECT_TRUE(s.done());
  }
}

// An object trained on two photos (the carton and a butterfly of its size), its second photo on
// the wall: attention on the photo whose hypothesis beats its threshold most, the zooms from that
// photo's size, recognition on it.
TEST_F(Search, FindsAnObjectShowingItsSecondPhotoOnAWall) {
  const double depth = 1.5, px_per_m = 800;
  cv::Mat wall(3 * 800, 4 * 800, CV_8UC3, cv::Scalar::all(255));
  const cv::Mat face = testing::second_face_photo();
  cv::Mat scaled;
  cv::resize(face, scaled, cv::Size(), kBoxWidthM * px_per_m / face.cols,
             kBoxWidthM * px_per_m / face.cols, cv::INTER_LINEAR);
  const cv::Point centre(wall.cols / 2 - static_cast<int>(0.2 * px_per_m),
                         wall.rows / 2 + static_cast<int>(0.1 * px_per_m));
  scaled.copyTo(wall(
      cv::Rect(centre.x - scaled.cols / 2, centre.y - scaled.rows / 2, scaled.cols, scaled.rows)));
  const testing::PlaneScene scene(wall, 4.0, depth, options_);
  ObjectDatabase db;
  db.add(train_object(testing::two_photo_training_input(), options_));
  WallCamera camera(scene);
  const RobotPose robot{5.0, 1.0, 0.0};
  VisualSearch s(db, {"twofaced"}, {0, 0, 1}, robot, options_);
  const auto found = run_visual_search(s, camera);
  ASSERT_EQ(found.size(), 1u) << "frames " << camera.captures;
  EXPECT_EQ(found[0].recognition.photo, 1) << describe(found[0].recognition);
  EXPECT_EQ(found[0].recognition.photos, 2);
  EXPECT_NEAR(found[0].position_m.x(), 5.0 + depth, 0.1 * depth);
  EXPECT_NEAR(found[0].position_m.y(), 1.0 + 0.2, 0.05);
  EXPECT_NEAR(found[0].position_m.z(), 1.0 - 0.1, 0.05);
  // The carton alone finds nothing there.
  ObjectDatabase carton;
  carton.add(*db_->find("box"));
  WallCamera again(scene);
  VisualSearch alone(carton, {"box"}, {0, 0, 1}, robot, options_);
  EXPECT_TRUE(run_visual_search(alone, again).empty());
}

}  // namespace
}  // namespace lookout::vision
