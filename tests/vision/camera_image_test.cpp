#include "vision/camera_image.hpp"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

namespace lookout::vision {
namespace {

// Grey, BGR and BGRA images come out grey or BGR, as cv::cvtColor converts them, and shared
// (not copied) when they already have the channels asked for.
TEST(CameraImage, ConvertsGreyBgrAndBgraToGreyOrBgr) {
  cv::Mat bgr(4, 5, CV_8UC3);
  cv::randu(bgr, 0, 256);
  cv::Mat grey, bgra, expected;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  cv::cvtColor(bgr, bgra, cv::COLOR_BGR2BGRA);
  EXPECT_EQ(camera_image_as(bgr, 3, "test").data, bgr.data);
  EXPECT_EQ(camera_image_as(grey, 1, "test").data, grey.data);
  EXPECT_EQ(cv::norm(camera_image_as(bgr, 1, "test"), grey, cv::NORM_INF), 0.0);
  cv::cvtColor(bgra, expected, cv::COLOR_BGRA2GRAY);
  EXPECT_EQ(cv::norm(camera_image_as(bgra, 1, "test"), expected, cv::NORM_INF), 0.0);
  cv::cvtColor(bgra, expected, cv::COLOR_BGRA2BGR);
  EXPECT_EQ(cv::norm(camera_image_as(bgra, 3, "test"), expected, cv::NORM_INF), 0.0);
  cv::cvtColor(grey, expected, cv::COLOR_GRAY2BGR);
  const cv::Mat grey_as_bgr = camera_image_as(grey, 3, "test");
  EXPECT_EQ(grey_as_bgr.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(grey_as_bgr, expected, cv::NORM_INF), 0.0);
}

// Refusals name the caller and what is wrong.
TEST(CameraImage, RefusesEmptyImagesOtherDepthsAndChannels) {
  auto message = [](const cv::Mat& image) {
    try {
      camera_image_as(image, 3, "RFCH");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message(cv::Mat()), "RFCH: empty image");
  EXPECT_EQ(message(cv::Mat(2, 2, CV_16UC3, cv::Scalar::all(0))),
            "RFCH: image must be 8-bit, got depth 2");
  EXPECT_EQ(message(cv::Mat(2, 2, CV_8UC2, cv::Scalar::all(0))),
            "RFCH: image must have 1, 3 or 4 channels, got 2");
}

}  // namespace
}  // namespace lookout::vision
