// Recognition (paper 3.5): an RFCH sanity check on the whole zoomed image, then SIFT matching;
// the paper finds the object when its matches reach a fraction (5%) of its training features.
// Beyond the paper, with the geometric check (homography with RANSAC), the decision does not
// depend on how many features the training photo happens to have: enough matches, enough of them
// on one plane, and the training region's outline mapped by that plane convex, of sensible area
// and aspect, and of a size that fits the object's distance. Every decision carries its reason.
// An object trained on several photos is matched against each, and the best decision is kept.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/distance.hpp"
#include "vision/object_database.hpp"
#include "vision/options.hpp"
#include "vision/sift.hpp"
#include "vision/zoom.hpp"

namespace lookout::vision {

// Why a candidate was accepted or refused, the first rule it failed.
enum class RecognitionReason {
  Accepted,
  SanityFailed,       // RFCH similarity of the whole image under the sanity check's
  TooFewMatches,      // fewer than recognition_min_matches after the ratio test
  FractionTooLow,     // without the geometric check: the paper's recognition_fraction rule
  TooFewInliers,      // fewer than recognition_min_inliers distinct matches on one homography
  OutlineNotConvex,   // the mapped outline is twisted, non-convex, mirrored or not finite
  OutlineArea,        // ... smaller than recognition_min_outline_px or far larger than the image
  OutlineAspect,      // ... its aspect differs from the training region's too much
  ScaleInconsistent,  // ... its size puts the object too far from the estimated distance
};
const char* to_string(RecognitionReason reason);

struct Recognition {
  bool found = false;
  RecognitionReason reason = RecognitionReason::SanityFailed;
  bool sanity_passed = false;
  double sanity_similarity = 0.0;  // RFCH similarity of the whole image
  int ratio_matches = 0;           // after the ratio test
  int matches = 0;                 // after the ratio test (and the geometric check if on)
  int inliers = 0;                 // distinct correspondences among them (geometric check only)
  int training_features = 0;
  double fraction = 0.0;                     // matches / training_features
  std::optional<DistanceEstimate> distance;  // SIFT (paper 3.3.2) backed by enough inliers
  cv::Point2d image_point;                   // centre of the object in the image
  std::vector<cv::Point2f> outline;          // training ROI corners mapped (geometric check only)
  double outline_area_px = 0.0;              // area of the outline
  double aspect_change = 0.0;  // outline's width/height over the training region's (>= 1)
  // The largest over the smallest projective scale w of the homography at the training region's
  // corners: the depth spread across the face its outline implies (outline_depth_spread). Far
  // larger than a face of the object's size can show when the inliers leave the perspective free.
  double depth_spread = 0.0;
  // distance_from_outline of the outline's own corners, beside outline_distance_m (the one taken
  // where the inliers are, local_outline): they part when the corners are extrapolated.
  std::optional<double> corners_distance_m;
  std::optional<double> outline_distance_m;   // distance_from_outline at the inliers
  std::optional<double> expected_distance_m;  // the estimate it was checked against
  int photo = 0;   // the training photo the decision is of (ObjectModel::photo)
  int photos = 1;  // how many the object has
};

// One line for logs: the decision, its reason and the counts behind it.
std::string describe(const Recognition& recognition);

// `image_features` may be given when already extracted from `image`. Set `skip_sanity` to run
// SIFT regardless of the RFCH check (it is still computed and reported). With the geometric
// check, the distance comes from the size of the mapped outline where its inliers are
// (local_outline, distance_from_outline) when
// enough inliers agree; `tilt_rad` is the camera's tilt for it; `expected_distance_m` (the
// estimate that led to this frame, when there is one) is what the outline's size is checked
// against. With several training photos each is checked (its own sanity check, matches and
// outline, with its own region's size) and the one that got furthest is kept: an accepted one
// with the most inliers, else the refusal furthest down the rules (RecognitionReason's order).
Recognition recognize(const cv::Mat& image, double zoom, const ObjectModel& object,
                      const CameraModel& camera, const VisionOptions& options,
                      const SiftFeatures* image_features = nullptr, bool skip_sanity = false,
                      double tilt_rad = 0.0,
                      std::optional<double> expected_distance_m = std::nullopt);

// The matches (of `photo`'s features; an ObjectModel is its first photo) consistent with one
// homography (RANSAC, options.ransac_reprojection_px), and the photo's training region's outline
// mapped by it when `outline` is given, the homography itself when `homography` is; empty below
// 4 matches.
std::vector<SiftMatch> geometric_inliers(const std::vector<SiftMatch>& matches,
                                         const PhotoModel& photo, const VisionOptions& options,
                                         std::vector<cv::Point2f>* outline = nullptr,
                                         cv::Mat* homography = nullptr);

// Matches at distinct places: SIFT gives several keys at one point (one per orientation), and
// their matches are one piece of evidence, not several.
int distinct_matches(const std::vector<SiftMatch>& matches);

// The depth spread the homography `h` (training photo to image) gives the face over the training
// region `roi`: the largest over the smallest of its projective scales w = h31 x + h32 y + h33
// at the region's corners (each corner's depth over the training origin's, as the image is the
// camera's projection). Infinity when a corner is at or behind the camera (w <= 0) or `h` is
// not a finite 3x3 matrix.
double outline_depth_spread(const cv::Mat& h, const cv::Rect& roi);

// The training region's corners mapped by the homography's first-order (affine) approximation
// at `at` (training coordinates; recognize() gives it the inliers' centroid): the outline the
// region would have at the scale and orientation the homography has where its matches are.
// Inliers on a band of the photo constrain the homography's perspective poorly, and the real
// outline's far corners, extrapolated with it, can make it twice as large on one side; at the
// inliers the scale is what they measured. Empty when `h` is not a finite 3x3 matrix or `at` is
// at or behind the camera.
std::vector<cv::Point2f> local_outline(const cv::Mat& h, const cv::Rect& roi, cv::Point2f at);

// Depth of an upright object's front face from its outline in the image (corners top-left,
// top-right, bottom-right, bottom-left): f * H * cos(tilt) / mean vertical edge, or
// f * W / mean horizontal edge when smaller (an outline foreshortened by yaw or tilt only ever
// looks farther). nullopt for a degenerate (non-convex, tiny, non-finite) outline.
std::optional<double> distance_from_outline(const std::vector<cv::Point2f>& outline,
                                            const ObjectModel& object, double focal_px,
                                            double tilt_rad);

}  // namespace lookout::vision
