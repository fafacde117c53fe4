// Recognition (paper 3.5): an RFCH sanity check on the whole zoomed image, then SIFT matching;
// the object is found when its matches reach a fraction (5%) of its training features. Beyond the
// paper: an optional geometric check (homography with RANSAC) keeping only matches on one plane.
#pragma once

#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/distance.hpp"
#include "vision/object_database.hpp"
#include "vision/options.hpp"
#include "vision/sift.hpp"
#include "vision/zoom.hpp"

namespace lookout::vision {

struct Recognition {
  bool found = false;
  bool sanity_passed = false;
  double sanity_similarity = 0.0;  // RFCH similarity of the whole image
  int matches = 0;                 // after the ratio test (and the geometric check if on)
  int training_features = 0;
  double fraction = 0.0;                     // matches / training_features
  std::optional<DistanceEstimate> distance;  // SIFT scale ratios (paper 3.3.2)
  cv::Point2d image_point;                   // centre of the object in the image
  std::vector<cv::Point2f> outline;          // training ROI corners mapped (geometric check only)
};

// `image_features` may be given when already extracted from `image`. Set `skip_sanity` to run
// SIFT regardless of the RFCH check (it is still computed and reported). With the geometric
// check, the distance comes from the size of the mapped outline (distance_from_outline) when
// enough matches agree; `tilt_rad` is the camera's tilt for it.
Recognition recognize(const cv::Mat& image, double zoom, const ObjectModel& object,
                      const CameraModel& camera, const VisionOptions& options,
                      const SiftFeatures* image_features = nullptr, bool skip_sanity = false,
                      double tilt_rad = 0.0);

// The matches consistent with one homography (RANSAC, options.ransac_reprojection_px), and the
// training region's outline mapped by it when `outline` is given; empty below 4 matches.
std::vector<SiftMatch> geometric_inliers(const std::vector<SiftMatch>& matches,
                                         const ObjectModel& object, const VisionOptions& options,
                                         std::vector<cv::Point2f>* outline = nullptr);

// Depth of an upright object's front face from its outline in the image (corners top-left,
// top-right, bottom-right, bottom-left): f * H * cos(tilt) / mean vertical edge, or
// f * W / mean horizontal edge when smaller (an outline foreshortened by yaw or tilt only ever
// looks farther). nullopt for a degenerate (non-convex, tiny, non-finite) outline.
std::optional<double> distance_from_outline(const std::vector<cv::Point2f>& outline,
                                            const ObjectModel& object, double focal_px,
                                            double tilt_rad);

}  // namespace lookout::vision
