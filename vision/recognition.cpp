#include "vision/recognition.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>

#include "vision/rfch.hpp"

namespace lookout::vision {

std::vector<SiftMatch> geometric_inliers(const std::vector<SiftMatch>& matches,
                                         const ObjectModel& object, const VisionOptions& options,
                                         std::vector<cv::Point2f>* outline) {
  if (outline) outline->clear();
  if (matches.size() < 4) return {};
  std::vector<cv::Point2f> src, dst;
  for (const auto& m : matches) {
    src.push_back(m.training_point);
    dst.push_back(m.image_point);
  }
  std::vector<uint8_t> inlier;
  const cv::Mat h =
      cv::findHomography(src, dst, cv::RANSAC, options.ransac_reprojection_px, inlier);
  std::vector<SiftMatch> kept;
  if (h.empty()) return kept;
  for (size_t i = 0; i < matches.size(); ++i) {
    if (inlier[i]) kept.push_back(matches[i]);
  }
  if (outline) {
    const cv::Rect& r = object.roi;
    std::vector<cv::Point2f> corners{{float(r.x), float(r.y)},
                                     {float(r.x + r.width), float(r.y)},
                                     {float(r.x + r.width), float(r.y + r.height)},
                                     {float(r.x), float(r.y + r.height)}};
    cv::perspectiveTransform(corners, *outline, h);
  }
  return kept;
}

std::optional<double> distance_from_outline(const std::vector<cv::Point2f>& outline,
                                            const ObjectModel& object, double focal_px,
                                            double tilt_rad) {
  if (outline.size() != 4 || !(focal_px > 0.0)) return std::nullopt;
  for (const auto& p : outline) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return std::nullopt;
  }
  if (!cv::isContourConvex(outline)) return std::nullopt;
  // Corners in training order: top-left, top-right, bottom-right, bottom-left. The front face
  // stands upright, so its vertical edges shrink only with the camera's tilt (cos tilt), not
  // with the object's yaw; its horizontal edges shrink with the yaw.
  const double left = cv::norm(outline[3] - outline[0]);
  const double right = cv::norm(outline[2] - outline[1]);
  const double top = cv::norm(outline[1] - outline[0]);
  const double bottom = cv::norm(outline[2] - outline[3]);
  const double h_px = (left + right) / 2.0, w_px = (top + bottom) / 2.0;
  if (!(h_px > 1.0) || !(w_px > 1.0)) return std::nullopt;
  const double from_height = focal_px * object.height_m * std::cos(tilt_rad) / h_px;
  const double from_width = focal_px * object.width_m / w_px;
  return std::min(from_height, from_width);
}

Recognition recognize(const cv::Mat& image, double zoom, const ObjectModel& object,
                      const CameraModel& camera, const VisionOptions& options,
                      const SiftFeatures* image_features, bool skip_sanity, double tilt_rad) {
  Recognition out;
  out.training_features = static_cast<int>(object.sift.size());
  out.sanity_similarity = image_similarity(image, object.rfch);
  out.sanity_passed = out.sanity_similarity >= options.sanity_check_factor * object.threshold;
  if (!out.sanity_passed && !skip_sanity) return out;
  SiftFeatures own;
  if (image_features == nullptr) {
    own = extract_sift(image);
    image_features = &own;
  }
  std::vector<SiftMatch> matches = match_sift(object.sift, *image_features, options.sift_ratio);
  if (options.geometric_check) matches = geometric_inliers(matches, object, options, &out.outline);
  out.matches = static_cast<int>(matches.size());
  out.fraction =
      out.training_features > 0 ? static_cast<double>(out.matches) / out.training_features : 0.0;
  out.found = out.matches > 0 && out.fraction >= options.recognition_fraction;
  if (!matches.empty()) {
    cv::Point2d sum(0, 0);
    for (const auto& m : matches) sum += cv::Point2d(m.image_point);
    out.image_point = sum / static_cast<double>(matches.size());
  }
  if (!out.outline.empty()) {
    cv::Point2d c(0, 0);
    for (const auto& p : out.outline) c += cv::Point2d(p);
    out.image_point = c / 4.0;
  }
  out.distance = estimate_distance_from_sift(matches, object.width_m, object.roi.width, image.cols,
                                             camera.hfov_rad(zoom), options);
  if (auto d = distance_from_outline(out.outline, object, camera.focal_px(zoom), tilt_rad);
      d && out.distance && out.matches >= options.sift_adequate_matches) {
    // The homography maps the whole training region: its size in the image measures the
    // distance far better than the median of single keypoints' scale ratios (a keypoint's
    // scale is quantized and biased by which scales survive matching).
    out.distance->distance_m = *d;
    out.distance->apparent_width_px = object.width_m * camera.focal_px(zoom) / *d;
  }
  return out;
}

}  // namespace lookout::vision
