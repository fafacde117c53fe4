#include "vision/recognition.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <set>
#include <sstream>
#include <utility>

#include "vision/rfch.hpp"

namespace lookout::vision {

const char* to_string(RecognitionReason reason) {
  switch (reason) {
    case RecognitionReason::Accepted:
      return "accepted";
    case RecognitionReason::SanityFailed:
      return "sanity check failed";
    case RecognitionReason::TooFewMatches:
      return "too few matches";
    case RecognitionReason::FractionTooLow:
      return "matches under the fraction of training features";
    case RecognitionReason::TooFewInliers:
      return "too few matches on one plane";
    case RecognitionReason::OutlineNotConvex:
      return "outline twisted or not convex";
    case RecognitionReason::OutlineArea:
      return "outline area implausible";
    case RecognitionReason::OutlineAspect:
      return "outline aspect unlike the object's";
    case RecognitionReason::ScaleInconsistent:
      return "outline size inconsistent with the distance";
  }
  return "?";
}

std::string describe(const Recognition& r) {
  std::ostringstream s;
  s.precision(3);
  s << (r.found ? "accepted" : "refused") << " (" << to_string(r.reason) << "): sanity "
    << r.sanity_similarity << ", " << r.ratio_matches << " matches";
  if (!r.outline.empty() || r.inliers > 0) s << ", " << r.inliers << " inliers";
  s << " of " << r.training_features << " training features";
  if (r.photos > 1) s << " (photo " << r.photo + 1 << " of " << r.photos << ")";
  if (!r.outline.empty())
    s << ", outline " << r.outline_area_px << " px2, aspect x" << r.aspect_change;
  if (r.depth_spread > 0.0) s << ", depth spread x" << r.depth_spread;
  if (r.outline_distance_m) s << ", outline at " << *r.outline_distance_m << " m";
  if (r.corners_distance_m) s << " (corners " << *r.corners_distance_m << " m)";
  if (r.expected_distance_m) s << " (estimate " << *r.expected_distance_m << " m)";
  if (r.distance) {
    s << ", SIFT distance " << r.distance->distance_m << " m from " << r.distance->matches
      << " matches";
  }
  return s.str();
}

int distinct_matches(const std::vector<SiftMatch>& matches) {
  std::set<std::pair<long, long>> at;
  for (const auto& m : matches)
    at.emplace(std::lround(m.image_point.x), std::lround(m.image_point.y));
  return static_cast<int>(at.size());
}

std::vector<SiftMatch> geometric_inliers(const std::vector<SiftMatch>& matches,
                                         const PhotoModel& photo, const VisionOptions& options,
                                         std::vector<cv::Point2f>* outline, cv::Mat* homography) {
  if (outline) outline->clear();
  if (homography) homography->release();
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
  if (homography) *homography = h;
  if (outline) {
    const cv::Rect& r = photo.roi;
    std::vector<cv::Point2f> corners{{float(r.x), float(r.y)},
                                     {float(r.x + r.width), float(r.y)},
                                     {float(r.x + r.width), float(r.y + r.height)},
                                     {float(r.x), float(r.y + r.height)}};
    cv::perspectiveTransform(corners, *outline, h);
  }
  return kept;
}

double outline_depth_spread(const cv::Mat& h, const cv::Rect& roi) {
  const double inf = std::numeric_limits<double>::infinity();
  if (h.rows != 3 || h.cols != 3) return inf;
  cv::Mat m;
  h.convertTo(m, CV_64F);
  double lo = inf, hi = 0.0;
  for (const double x : {double(roi.x), double(roi.x + roi.width)}) {
    for (const double y : {double(roi.y), double(roi.y + roi.height)}) {
      const double w = m.at<double>(2, 0) * x + m.at<double>(2, 1) * y + m.at<double>(2, 2);
      if (!std::isfinite(w) || w <= 0.0) return inf;
      lo = std::min(lo, w), hi = std::max(hi, w);
    }
  }
  return hi / lo;
}

std::vector<cv::Point2f> local_outline(const cv::Mat& h, const cv::Rect& roi, cv::Point2f at) {
  if (h.rows != 3 || h.cols != 3) return {};
  cv::Mat m;
  h.convertTo(m, CV_64F);
  if (!cv::checkRange(m)) return {};
  // p(x) = (A x + t) / w(x) with w(x) = v.x + h33; its Jacobian at c is (A - p(c) v^T) / w(c).
  const double x = at.x, y = at.y;
  const double w = m.at<double>(2, 0) * x + m.at<double>(2, 1) * y + m.at<double>(2, 2);
  if (!(w > 0.0)) return {};
  const double px = (m.at<double>(0, 0) * x + m.at<double>(0, 1) * y + m.at<double>(0, 2)) / w;
  const double py = (m.at<double>(1, 0) * x + m.at<double>(1, 1) * y + m.at<double>(1, 2)) / w;
  const double j00 = (m.at<double>(0, 0) - px * m.at<double>(2, 0)) / w;
  const double j01 = (m.at<double>(0, 1) - px * m.at<double>(2, 1)) / w;
  const double j10 = (m.at<double>(1, 0) - py * m.at<double>(2, 0)) / w;
  const double j11 = (m.at<double>(1, 1) - py * m.at<double>(2, 1)) / w;
  std::vector<cv::Point2f> out;
  for (const auto& [cx, cy] :
       {std::pair{roi.x, roi.y}, std::pair{roi.x + roi.width, roi.y},
        std::pair{roi.x + roi.width, roi.y + roi.height}, std::pair{roi.x, roi.y + roi.height}}) {
    const double dx = cx - x, dy = cy - y;
    out.emplace_back(static_cast<float>(px + j00 * dx + j01 * dy),
                     static_cast<float>(py + j10 * dx + j11 * dy));
  }
  return out;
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

namespace {

// The geometric rules on the outline, in order; Accepted when it passes them all.
RecognitionReason check_outline(Recognition& out, const ObjectModel& object,
                                const PhotoModel& photo, const cv::Mat& h, cv::Point2f inliers_at,
                                const cv::Mat& image, const CameraModel& camera, double zoom,
                                double tilt_rad, const VisionOptions& o) {
  const auto& q = out.outline;
  if (q.size() != 4) return RecognitionReason::OutlineNotConvex;
  for (const auto& p : q) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || std::abs(p.x) > 1e6 || std::abs(p.y) > 1e6) {
      return RecognitionReason::OutlineNotConvex;
    }
  }
  // The training corners run clockwise in image coordinates (y down): a mapped outline that runs
  // the other way is the object seen mirrored, which no camera does.
  const double signed_area = cv::contourArea(q, true);
  if (!cv::isContourConvex(q) || signed_area <= 0.0) return RecognitionReason::OutlineNotConvex;
  out.outline_area_px = signed_area;
  if (out.outline_area_px < o.recognition_min_outline_px ||
      out.outline_area_px > o.recognition_max_outline_image_area * image.cols * image.rows) {
    return RecognitionReason::OutlineArea;
  }
  const double w_px = (cv::norm(q[1] - q[0]) + cv::norm(q[2] - q[3])) / 2.0;
  const double h_px = (cv::norm(q[3] - q[0]) + cv::norm(q[2] - q[1])) / 2.0;
  const double change = (w_px / h_px) / (static_cast<double>(photo.roi.width) / photo.roi.height);
  out.aspect_change = std::max(change, 1.0 / change);
  if (out.aspect_change > o.recognition_max_aspect_change) return RecognitionReason::OutlineAspect;
  const double focal = camera.focal_px(zoom);
  out.corners_distance_m = distance_from_outline(q, object, focal, tilt_rad);
  if (!out.corners_distance_m) return RecognitionReason::OutlineNotConvex;
  // The size where the matches are, not at the corners a loosely fitted perspective extrapolates
  // to: a held-out world's aloe 7.1 m away, matched on a band a quarter of its photo tall, had an
  // outline whose top edge was twice its bottom one (depth spread 1.9, where a 0.43 x 0.39 m face
  // at that distance spans at most 1.09) and whose corners put it at 4.7 m; at its inliers 7.0 m.
  out.depth_spread = outline_depth_spread(h, photo.roi);
  out.outline_distance_m =
      distance_from_outline(local_outline(h, photo.roi, inliers_at), object, focal, tilt_rad);
  if (!out.outline_distance_m) out.outline_distance_m = out.corners_distance_m;
  if (out.expected_distance_m && *out.expected_distance_m > 0.0 &&
      o.recognition_max_distance_ratio > 0.0) {
    const double ratio = *out.outline_distance_m / *out.expected_distance_m;
    if (std::max(ratio, 1.0 / ratio) > o.recognition_max_distance_ratio) {
      return RecognitionReason::ScaleInconsistent;
    }
  }
  return RecognitionReason::Accepted;
}

// recognize() on one training photo. `features` gives the image's SIFT features, extracted at
// most once whatever the number of photos.
Recognition recognize_photo(const cv::Mat& image, double zoom, const ObjectModel& object,
                            const PhotoModel& photo, const CameraModel& camera,
                            const VisionOptions& options,
                            const std::function<const SiftFeatures&()>& features, bool skip_sanity,
                            double tilt_rad, std::optional<double> expected_distance_m) {
  Recognition out;
  out.training_features = static_cast<int>(photo.sift.size());
  out.expected_distance_m = expected_distance_m;
  out.sanity_similarity = image_similarity(image, photo.rfch);
  out.sanity_passed = out.sanity_similarity >= options.sanity_check_factor * photo.threshold;
  out.reason = RecognitionReason::SanityFailed;
  if (!out.sanity_passed && !skip_sanity) return out;
  std::vector<SiftMatch> matches = match_sift(photo.sift, features(), options.sift_ratio);
  out.ratio_matches = static_cast<int>(matches.size());
  cv::Mat h;
  if (options.geometric_check) {
    matches = geometric_inliers(matches, photo, options, &out.outline, &h);
    out.inliers = distinct_matches(matches);
  }
  out.matches = static_cast<int>(matches.size());
  out.fraction =
      out.training_features > 0 ? static_cast<double>(out.matches) / out.training_features : 0.0;
  if (out.ratio_matches < options.recognition_min_matches) {
    out.reason = RecognitionReason::TooFewMatches;
  } else if (!options.geometric_check) {
    // The paper's rule, kept without the geometric check (nothing else then tells chance matches
    // from the object's).
    out.reason = out.fraction >= options.recognition_fraction ? RecognitionReason::Accepted
                                                              : RecognitionReason::FractionTooLow;
  } else if (out.inliers < options.recognition_min_inliers) {
    out.reason = RecognitionReason::TooFewInliers;
  } else {
    cv::Point2f at(0, 0);
    for (const auto& m : matches) at += m.training_point;
    at *= 1.0f / static_cast<float>(matches.size());
    out.reason = check_outline(out, object, photo, h, at, image, camera, zoom, tilt_rad, options);
  }
  out.found = out.reason == RecognitionReason::Accepted;
  if (!matches.empty()) {
    cv::Point2d sum(0, 0);
    for (const auto& m : matches) sum += cv::Point2d(m.image_point);
    out.image_point = sum / static_cast<double>(matches.size());
  }
  if (out.found && !h.empty()) {
    // The training region's centre mapped by the inliers' homography: the object's centre even
    // when the inliers cluster on one part of it or the frame shows only a part.
    const cv::Rect& r = photo.roi;
    std::vector<cv::Point2f> c{{r.x + r.width / 2.0f, r.y + r.height / 2.0f}}, mapped;
    cv::perspectiveTransform(c, mapped, h);
    if (std::isfinite(mapped[0].x) && std::isfinite(mapped[0].y)) out.image_point = mapped[0];
  }
  if (!out.found) return out;
  // The photo's own size-to-pixel relation: its region shows the object's width.
  out.distance = estimate_distance_from_sift(matches, object.width_m, photo.roi.width, image.cols,
                                             camera.hfov_rad(zoom), options);
  // A SIFT distance from a handful of matches (the paper's "rough" one, from 4) moved objects
  // metres away: below the minimum the estimate that led here stands.
  if (out.distance && out.distance->matches < options.sift_distance_min_inliers) {
    out.distance.reset();
  }
  if (out.outline_distance_m) {
    // The homography maps the whole training region: its size in the image measures the
    // distance far better than the median of single keypoints' scale ratios (a keypoint's
    // scale is quantized and biased by which scales survive matching), and it passed the checks
    // above, the estimate's 3x among them. Without it a recognition from 6-9 inliers kept the
    // vote matrix's estimate, 0.8-2.4 m off on office_room and three_rooms.
    if (!out.distance) {
      out.distance.emplace();
      out.distance->method = DistanceEstimate::Method::Sift;
      out.distance->matches = out.inliers;
    }
    out.distance->quality = out.inliers >= options.sift_distance_min_inliers
                                ? DistanceEstimate::Quality::Adequate
                                : DistanceEstimate::Quality::Rough;
    out.distance->distance_m = *out.outline_distance_m;
    out.distance->apparent_width_px =
        object.width_m * camera.focal_px(zoom) / *out.outline_distance_m;
  }
  return out;
}

// How far a decision got: accepted above every refusal, a refusal further down the rules above
// an earlier one (the enumeration's order), then more inliers, more matches, a higher sanity
// similarity relative to the photo's threshold.
bool better(const Recognition& a, double a_threshold, const Recognition& b, double b_threshold) {
  auto stage = [](const Recognition& r) { return r.found ? 1000 : static_cast<int>(r.reason); };
  if (stage(a) != stage(b)) return stage(a) > stage(b);
  if (a.inliers != b.inliers) return a.inliers > b.inliers;
  if (a.matches != b.matches) return a.matches > b.matches;
  if (a.ratio_matches != b.ratio_matches) return a.ratio_matches > b.ratio_matches;
  const auto relative = [](double similarity, double threshold) {
    return threshold > 0.0 ? similarity / threshold : similarity;
  };
  return relative(a.sanity_similarity, a_threshold) > relative(b.sanity_similarity, b_threshold);
}

}  // namespace

Recognition recognize(const cv::Mat& image, double zoom, const ObjectModel& object,
                      const CameraModel& camera, const VisionOptions& options,
                      const SiftFeatures* image_features, bool skip_sanity, double tilt_rad,
                      std::optional<double> expected_distance_m) {
  SiftFeatures own;
  const std::function<const SiftFeatures&()> features = [&]() -> const SiftFeatures& {
    if (image_features == nullptr) {
      own = extract_sift(image);
      image_features = &own;
    }
    return *image_features;
  };
  // Each photo shows the object's face in its own view or scale; the object is recognized when
  // one of them is (as a second object would be), so the photos are not pooled: each keeps its
  // own homography, outline and size-to-pixel relation, which pooled matches would mix.
  Recognition best;
  const size_t photos = object.photo_count();
  for (size_t i = 0; i < photos; ++i) {
    Recognition r = recognize_photo(image, zoom, object, object.photo(i), camera, options, features,
                                    skip_sanity, tilt_rad, expected_distance_m);
    r.photo = static_cast<int>(i);
    r.photos = static_cast<int>(photos);
    if (i == 0 || better(r, object.photo(i).threshold, best,
                         object.photo(static_cast<size_t>(best.photo)).threshold)) {
      best = std::move(r);
    }
  }
  return best;
}

}  // namespace lookout::vision
