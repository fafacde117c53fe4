// Shared helpers of the vision tests, benchmark and evaluation: Debian's opencv-doc photographs,
// the carton of box.png as a trained object, and images composited with a pinhole model (an
// object photo scaled to its distance and pasted onto a background) or rendered from a textured
// plane for any pan/tilt/zoom.
#pragma once

#include <cmath>
#include <numbers>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "vision/localization.hpp"
#include "vision/object_database.hpp"
#include "vision/options.hpp"
#include "vision/zoom.hpp"

namespace lookout::vision::testing {

inline std::string data_path(const std::string& name) {
  return "/usr/share/doc/opencv-doc/examples/data/" + name;
}

// Throws when the photo is missing, so a test cannot silently pass without its data.
inline cv::Mat load_photo(const std::string& name, int flags = cv::IMREAD_COLOR) {
  cv::Mat m = cv::imread(data_path(name), flags);
  if (m.empty()) throw std::runtime_error("missing test photo " + data_path(name));
  return m;
}

inline cv::Mat to_camera_size(const cv::Mat& image, const VisionOptions& o = {}) {
  cv::Mat out;
  cv::resize(image, out, cv::Size(o.image_width_px, o.image_height_px), 0, 0, cv::INTER_AREA);
  return out;
}

// The carton of box.png: its face is about 20 cm wide (the photo's aspect gives the height).
constexpr double kBoxWidthM = 0.20;
constexpr double kBoxHeightM = 0.20 * 223.0 / 324.0;

// The carton in box_in_scene.png resized to 320x240 (hand-measured, generous bounding box).
inline cv::Rect box_in_scene_rect() {
  return {56, 97, 117, 95};
}

// Photos that do not contain the carton, used as backgrounds and negatives.
inline std::vector<std::string> background_photos() {
  return {"building.jpg", "fruits.jpg", "home.jpg", "baboon.jpg", "aloeL.jpg", "graf1.png"};
}

inline ObjectTrainingInput box_training_input(bool with_backgrounds = true) {
  ObjectTrainingInput in;
  in.name = "box";
  in.image = load_photo("box.png");
  in.width_m = kBoxWidthM;
  in.height_m = kBoxHeightM;
  if (with_backgrounds) {
    for (const auto& p : background_photos()) in.backgrounds.push_back(load_photo(p));
  }
  return in;
}

// A second face of the same size as the carton's, for objects trained on two photos: the
// butterfly of butterfly.jpg cropped to the carton's aspect (493 x 339 of 493 x 356) and scaled
// to 240 px wide, so its pixels give the face's width in another ratio than the carton's 320.
inline cv::Mat second_face_photo() {
  cv::Mat face;
  cv::resize(load_photo("butterfly.jpg")(cv::Rect(0, 8, 493, 339)), face, cv::Size(240, 165), 0, 0,
             cv::INTER_AREA);
  return face;
}

// The carton (box.png, first) and second_face_photo() as two training photos of one object
// `name`, kBoxWidthM x kBoxHeightM.
inline ObjectTrainingInput two_photo_training_input(const std::string& name = "twofaced",
                                                    bool with_backgrounds = true) {
  ObjectTrainingInput in = box_training_input(with_backgrounds);
  in.name = name;
  in.more_photos.push_back({second_face_photo(), std::nullopt});
  return in;
}

// Pinhole composite: `object` (width_m wide) at `distance_m` straight ahead of a camera at `zoom`,
// its centre at `centre_px`, pasted onto `background` resized to the camera image, plus Gaussian
// noise of `noise_sigma` grey levels. Returns the object's rectangle in `rect_out`.
inline cv::Mat composite(const cv::Mat& object, double width_m, double distance_m,
                         const cv::Mat& background, cv::Point2d centre_px, double zoom,
                         double noise_sigma, cv::RNG& rng, const VisionOptions& o,
                         cv::Rect* rect_out = nullptr) {
  const CameraModel cam(o);
  cv::Mat out = to_camera_size(background, o);
  if (out.channels() == 1) cv::cvtColor(out, out, cv::COLOR_GRAY2BGR);
  const double w_px = cam.focal_px(zoom) * width_m / distance_m;
  const double scale = w_px / object.cols;
  cv::Mat obj;
  cv::resize(object, obj, cv::Size(), scale, scale, scale < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
  if (obj.channels() == 1) cv::cvtColor(obj, obj, cv::COLOR_GRAY2BGR);
  cv::Rect r(static_cast<int>(std::lround(centre_px.x - obj.cols / 2.0)),
             static_cast<int>(std::lround(centre_px.y - obj.rows / 2.0)), obj.cols, obj.rows);
  const cv::Rect clipped = r & cv::Rect(0, 0, out.cols, out.rows);
  if (clipped.area() > 0) obj(clipped - r.tl()).copyTo(out(clipped));
  if (rect_out) *rect_out = clipped;
  if (noise_sigma > 0) {
    cv::Mat noise(out.size(), CV_16SC3);
    rng.fill(noise, cv::RNG::NORMAL, 0, noise_sigma);
    cv::Mat o16;
    out.convertTo(o16, CV_16SC3);
    o16 += noise;
    o16.convertTo(out, CV_8UC3);
  }
  return out;
}

// A textured plane facing the camera at `depth_m` (plane x = depth in base_link), `texture`
// covering `width_m` metres centred on the optical axis at pan = tilt = 0, the camera at the
// mount. render() gives the 320x240 frame for any pan/tilt/zoom by casting each pixel's ray.
class PlaneScene {
 public:
  PlaneScene(cv::Mat texture, double width_m, double depth_m, const VisionOptions& o)
      : width_m_(width_m), depth_m_(depth_m), camera_(o) {
    pyramid_.push_back(std::move(texture));
    while (pyramid_.back().cols > 64) {
      cv::Mat next;
      cv::pyrDown(pyramid_.back(), next);
      pyramid_.push_back(next);
    }
  }

  cv::Mat render(const CameraState& state) const {
    cv::Mat mapx(camera_.height_px(), camera_.width_px(), CV_32F);
    cv::Mat mapy(camera_.height_px(), camera_.width_px(), CV_32F);
    // The coarsest pyramid level that still has a texel per pixel avoids aliasing.
    const double needed = camera_.focal_px(state.zoom) / depth_m_;
    size_t level = 0;
    while (level + 1 < pyramid_.size() && pyramid_[level + 1].cols / width_m_ >= needed) ++level;
    const cv::Mat& texture_ = pyramid_[level];
    const double px_per_m = texture_.cols / width_m_;
    for (int v = 0; v < camera_.height_px(); ++v) {
      for (int u = 0; u < camera_.width_px(); ++u) {
        const Eigen::Vector3d ray = pixel_ray(state, {u + 0.5, v + 0.5}, camera_);
        float tx = -1, ty = -1;
        if (ray.x() > 1e-6) {
          const double t = depth_m_ / ray.x();
          const double right_m = -ray.y() * t;  // base_link y is to the left
          const double up_m = ray.z() * t;
          tx = static_cast<float>(texture_.cols / 2.0 + right_m * px_per_m);
          ty = static_cast<float>(texture_.rows / 2.0 - up_m * px_per_m);
        }
        mapx.at<float>(v, u) = tx;
        mapy.at<float>(v, u) = ty;
      }
    }
    cv::Mat out;
    cv::remap(texture_, out, mapx, mapy, cv::INTER_LINEAR, cv::BORDER_CONSTANT,
              cv::Scalar(255, 255, 255));
    return out;
  }
  const CameraModel& camera() const { return camera_; }

 private:
  std::vector<cv::Mat> pyramid_;
  double width_m_;
  double depth_m_;
  CameraModel camera_;
};

}  // namespace lookout::vision::testing
