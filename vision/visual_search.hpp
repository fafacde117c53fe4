// The three-step visual search of one view (paper 3.1, Figure 3) as a pure state machine.
//
// It never captures an image itself: next_request() says where to point the camera (pan, tilt,
// zoom), for which step and which objects; process() takes the frame taken there, together with
// the camera state it was really taken with. The same code thus runs on the simulator, on the
// robot and in tests; run_visual_search() drives it with any Camera.
//
// Per object and frame, in the initial and middle steps: vote matrix and hypotheses; distance from
// the strongest hypothesis (vote matrix), refined with SIFT when the required magnification, by
// this estimate or the one that led here, is below 3x the current one; recognition on this frame
// when the current zoom is within 1.2x of the final (Eq. 1) one; otherwise zoom windows: the
// initial step goes to the middle step, or straight to the final one when its zoom is within 1.8x
// of the desired middle zoom (the short-cut); the middle step is repeated while its zoom is not
// within 1.8x of the new desired middle zoom, and otherwise moves on to the final step. Middle
// windows are grouped, reduced and shared across objects (3.4); final windows are per object at the
// Eq. 1 zoom. The final step recognizes (3.5), and a recognized object is localized in the map and
// dropped from every pending request. Beyond the paper, an object recognized in a frame zoomed
// past 1.5x the Eq. 1 zoom of its distance (retake_zoom_factor) is taken once more at that zoom,
// and that recognition, when there is one, replaces the first. An object refused because its
// mapped outline puts it too far from the estimate (recognition_max_distance_ratio) is taken once
// at the zoom that fits the outline's distance, checked against that distance. A recognition
// from few inliers (under sift_distance_min_inliers, the paper's "rough" SIFT distance) is
// reported only when a second frame, centred on it at the zoom that fits its distance, recognizes
// the object within confirm_max_disagreement of the same place (confirm_rough_recognitions). An
// object trained on several photos gets a vote matrix per photo, and its hypotheses, distance and
// zooms are those of the photo whose strongest hypothesis beats its own threshold by the largest
// ratio; recognition and SIFT distances match every photo (recognize()).
#pragma once

#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "vision/distance.hpp"
#include "vision/localization.hpp"
#include "vision/object_database.hpp"
#include "vision/options.hpp"
#include "vision/recognition.hpp"
#include "vision/zoom.hpp"

namespace lookout::vision {

enum class SearchStep { Initial, Middle, Final };
const char* to_string(SearchStep step);

struct CameraRequest {
  int id = 0;
  CameraState camera;
  SearchStep step = SearchStep::Initial;
  std::vector<std::string> objects;  // what to look for in the frame
};

// An image and the camera state it was taken with.
struct Frame {
  cv::Mat image;
  CameraState camera;
};

// What the state machine decided for one object in one frame (for tests, logs and dashboards).
enum class Decision {
  NoHypothesis,     // nothing above the threshold: the object is not in this branch
  RecognizeNow,     // current zoom within 1.2x of the final one
  ToMiddle,         // initial -> middle
  ShortcutToFinal,  // initial -> final: zoom already within 1.8x of the desired middle zoom
  RepeatMiddle,     // middle -> middle: not within 1.8x of the new desired middle zoom
  ToFinal,          // middle -> final
  SanityFailed,     // recognition: RFCH check on the whole image failed, SIFT not run
  NotRecognized,    // recognition refused by SIFT (Recognition::reason says why)
  Recognized,
  // Recognized from fewer inliers than an adequate distance needs: taken once more, centred at
  // the zoom that fits it, and reported only when that frame recognizes it where this one did.
  ToConfirm,
  Unconfirmed,  // the confirming frame did not recognize it, or put it elsewhere
  // The first step's estimate puts it beyond the view's reach for it (planned_reach_factor).
  BeyondReach,
};
const char* to_string(Decision decision);

struct Transition {
  int request_id = 0;
  SearchStep step = SearchStep::Initial;
  std::string object;
  Decision decision = Decision::NoHypothesis;
  double current_zoom = 1.0;
  double final_zoom = 0.0;  // Eq. 1 from the distance estimate (0 when none)
  std::optional<DistanceEstimate> distance;
  std::optional<Recognition> recognition;  // the recognition decisions' evidence
};

struct FoundObject {
  std::string name;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // map frame
  DistanceEstimate distance;
  cv::Point2d image_point;
  CameraState camera;
  Recognition recognition;
};

class Camera {
 public:
  virtual ~Camera() = default;
  // Point the camera, wait for it, return the frame and the state it was taken with.
  virtual Frame capture(const CameraState& requested) = 0;
};

class VisualSearch {
 public:
  // `view` is the camera direction of the view (zoom normally 1); `database` must outlive the
  // search. Throws std::invalid_argument on invalid options, std::out_of_range on an object
  // missing from the database.
  // `reach`, when not empty, gives per object how far the view was planned to find it (metres;
  // 0 or less: unbounded); it must then have one entry per object.
  VisualSearch(const ObjectDatabase& database, std::vector<std::string> objects,
               const CameraState& view, const RobotPose& robot, VisionOptions options = {},
               CameraMount mount = {}, std::vector<double> reach = {});

  // The request to answer next; nullopt when the search of this view is over.
  std::optional<CameraRequest> next_request() const;
  // The frame for next_request(). Throws std::invalid_argument (state unchanged) on an empty
  // image, a wrong pixel type, a size other than the options' image size, or when no request is
  // pending.
  void process(const Frame& frame);
  bool done() const { return queue_.empty(); }
  // Every request still to answer, next first (the zoom windows of the frames so far).
  std::vector<CameraRequest> pending_requests() const;

  const std::vector<FoundObject>& found() const { return found_; }
  const std::vector<Transition>& transitions() const { return transitions_; }
  int frames_processed() const { return frames_; }

 private:
  struct PendingObject {
    std::string name;
    std::optional<DistanceEstimate> previous;  // the estimate that led here
    // A recognition from few inliers that this frame is to confirm (confirm_rough_recognitions).
    std::optional<FoundObject> unconfirmed;
    double reach = 0.0;  // how far the view was planned to find it (first step); 0: unbounded
  };
  struct Task {
    CameraRequest request;
    std::vector<PendingObject> objects;
    int middle_repeats = 0;
    // A final frame again, at the zoom the distance asks for, after a frame zoomed far past it.
    bool retake = false;
  };
  // The frame's SIFT features, from its own resolution or (true) doubled.
  using FrameSift = std::function<const SiftFeatures&(bool doubled)>;
  void recognize_in(const Task& task, const PendingObject& object, const Frame& frame,
                    const std::optional<DistanceEstimate>& estimate, double final_zoom,
                    const FrameSift& features);
  void push_request(Task task);
  // The entry of an object found in this view, or found_.end().
  std::vector<FoundObject>::iterator found_entry(const std::string& name);

  const ObjectDatabase& db_;
  VisionOptions options_;
  CameraModel camera_model_;
  RobotPose robot_;
  CameraMount mount_;
  std::deque<Task> queue_;
  std::vector<FoundObject> found_;
  std::vector<Transition> transitions_;
  int next_id_ = 0;
  int frames_ = 0;
};

// Answers every request with `camera` until the search is over; returns the objects found.
std::vector<FoundObject> run_visual_search(VisualSearch& search, Camera& camera);

}  // namespace lookout::vision
