#include "vision/sift.hpp"

#include <map>
#include <stdexcept>
#include <string>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

namespace lookout::vision {

SiftFeatures extract_sift(const cv::Mat& image, const cv::Mat& mask) {
  if (image.empty()) throw std::invalid_argument("SIFT: empty image");
  if (image.depth() != CV_8U) throw std::invalid_argument("SIFT: image must be 8-bit");
  cv::Mat grey;
  switch (image.channels()) {
    case 1:
      grey = image;
      break;
    case 3:
      cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
      break;
    case 4:
      cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
      break;
    default:
      throw std::invalid_argument("SIFT: image must have 1, 3 or 4 channels, got " +
                                  std::to_string(image.channels()));
  }
  SiftFeatures out;
  cv::Ptr<cv::SIFT> sift = cv::SIFT::create();
  sift->detectAndCompute(grey, mask, out.keypoints, out.descriptors);
  return out;
}

SiftFeatures extract_sift_in(const cv::Mat& image, const cv::Rect& region) {
  if (image.empty()) throw std::invalid_argument("SIFT: empty image");
  const cv::Rect r = region & cv::Rect(0, 0, image.cols, image.rows);
  if (r.area() <= 0) return {};
  SiftFeatures out = extract_sift(image(r));
  for (auto& k : out.keypoints)
    k.pt += cv::Point2f(static_cast<float>(r.x), static_cast<float>(r.y));
  return out;
}

std::vector<SiftMatch> match_sift(const SiftFeatures& training, const SiftFeatures& image,
                                  double ratio) {
  std::vector<SiftMatch> out;
  if (training.size() < 2 || image.size() == 0) return out;
  cv::BFMatcher matcher(cv::NORM_L2);
  std::vector<std::vector<cv::DMatch>> knn;
  matcher.knnMatch(image.descriptors, training.descriptors, knn, 2);
  std::map<int, SiftMatch> best_per_training;
  for (const auto& m : knn) {
    if (m.size() < 2 || m[0].distance >= ratio * m[1].distance) continue;
    const cv::KeyPoint& t = training.keypoints[m[0].trainIdx];
    const cv::KeyPoint& i = image.keypoints[m[0].queryIdx];
    SiftMatch s{t.pt, i.pt, t.size, i.size, m[0].distance};
    auto it = best_per_training.find(m[0].trainIdx);
    if (it == best_per_training.end() || it->second.descriptor_distance > s.descriptor_distance) {
      best_per_training[m[0].trainIdx] = s;
    }
  }
  out.reserve(best_per_training.size());
  for (const auto& [idx, s] : best_per_training) out.push_back(s);
  return out;
}

}  // namespace lookout::vision
