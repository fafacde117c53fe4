// The camera driver's capture sources and frame grabber (drivers/camera/capture_source.hpp),
// the grabber on opencv-doc's video files.
#include "drivers/camera/capture_source.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace lookout::drivers::camera {
namespace {

using Kind = CaptureSource::Kind;

const std::string kData = "/usr/share/doc/opencv-doc/examples/data/";
const std::string kVideo = kData + "vtest.avi";  // 768x576, 795 frames

void expect_parse_error(const std::string& text, const std::string& words) {
  try {
    parse_capture_source(text);
    ADD_FAILURE() << "'" << text << "' accepted";
  } catch (const CaptureSourceError& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos)
        << "'" << text << "': " << e.what();
  }
}

TEST(CaptureSource, ParsesDevicesStreamsAndFiles) {
  EXPECT_EQ(parse_capture_source("/dev/video0"), (CaptureSource{Kind::kV4l2Device, "/dev/video0"}));
  EXPECT_EQ(parse_capture_source("/dev/v4l/by-id/usb-cam-video-index0").kind, Kind::kV4l2Device);
  EXPECT_EQ(parse_capture_source("0"), (CaptureSource{Kind::kV4l2Index, "", 0}));
  EXPECT_EQ(parse_capture_source(" 2\n"), (CaptureSource{Kind::kV4l2Index, "", 2}));
  EXPECT_EQ(parse_capture_source("rtsp://192.168.0.90:554/stream1"),
            (CaptureSource{Kind::kRtsp, "rtsp://192.168.0.90:554/stream1"}));
  EXPECT_EQ(parse_capture_source("rtsp://admin:secret@cam.lab/h264").kind, Kind::kRtsp);
  EXPECT_EQ(parse_capture_source("RTSPS://cam/x").kind, Kind::kRtsp);
  EXPECT_EQ(parse_capture_source("http://10.0.0.5/mjpg/video.mjpg"),
            (CaptureSource{Kind::kHttp, "http://10.0.0.5/mjpg/video.mjpg"}));
  EXPECT_EQ(parse_capture_source("https://cam:8443").kind, Kind::kHttp);
  EXPECT_EQ(parse_capture_source("file:///tmp/run.avi"),
            (CaptureSource{Kind::kFile, "/tmp/run.avi"}));
  EXPECT_EQ(parse_capture_source("videos/run 1.avi"),
            (CaptureSource{Kind::kFile, "videos/run 1.avi"}));
  EXPECT_EQ(parse_capture_source(kVideo), (CaptureSource{Kind::kFile, kVideo}));
}

TEST(CaptureSource, SaysWhatVideoCaptureShouldUse) {
  EXPECT_EQ(parse_capture_source("/dev/video1").api_preference(), cv::CAP_V4L2);
  EXPECT_EQ(parse_capture_source("3").api_preference(), cv::CAP_V4L2);
  EXPECT_EQ(parse_capture_source("rtsp://cam/x").api_preference(), cv::CAP_FFMPEG);
  EXPECT_EQ(parse_capture_source("http://cam/x").api_preference(), cv::CAP_FFMPEG);
  EXPECT_EQ(parse_capture_source("a.avi").api_preference(), cv::CAP_FFMPEG);
  EXPECT_TRUE(parse_capture_source("0").live());
  EXPECT_TRUE(parse_capture_source("rtsp://cam/x").live());
  EXPECT_FALSE(parse_capture_source("a.avi").live());
  EXPECT_EQ(parse_capture_source("1").describe(), "V4L2 device index 1");
  EXPECT_EQ(parse_capture_source("/dev/video0").describe(), "V4L2 device /dev/video0");
  EXPECT_EQ(parse_capture_source("a.avi").describe(), "video file a.avi");
}

TEST(CaptureSource, RefusesWhatCannotBeOpened) {
  expect_parse_error("", "empty capture source");
  expect_parse_error("  \t", "empty capture source");
  expect_parse_error("-1", "a device index must be 0 to 255");
  expect_parse_error("256", "a device index must be 0 to 255");
  expect_parse_error("99999999999999999999", "a device index must be 0 to 255");
  expect_parse_error("rtsp://", "no host after 'rtsp://'");
  expect_parse_error("rtsp:///stream", "no host");
  expect_parse_error("http://user@/x", "no host");
  expect_parse_error("https://:8080/x", "no host");
  expect_parse_error("ftp://cam/x", "unsupported scheme 'ftp://'");
  expect_parse_error("udp://0.0.0.0:5000", "unsupported scheme 'udp://'");
  expect_parse_error("file://", "no file path");
  expect_parse_error("/dev/", "no device name");
}

TEST(FrameGrabberOptions, AreValidated) {
  EXPECT_NO_THROW(validate(FrameGrabberOptions{}));
  const auto refuses = [](FrameGrabberOptions o, const std::string& words) {
    try {
      validate(o);
      ADD_FAILURE() << "accepted; expected '" << words << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  refuses({.source = ""}, "source: empty capture source");
  refuses({.source = "ftp://x/y"}, "source: ");
  refuses({.width = -1}, "width, height: must not be negative");
  refuses({.width = 0, .height = 240}, "width, height: give both");
  refuses({.fps = -1}, "fps: ");
  EXPECT_THROW(FrameGrabber(FrameGrabberOptions{.source = "-3"}), std::invalid_argument);
}

TEST(FrameGrabber, ReadsAVideoFileAtTheConfiguredSizeToItsEnd) {
  ASSERT_TRUE(std::filesystem::exists(kVideo)) << "opencv-doc's " << kVideo;
  std::vector<std::string> notices;
  FrameGrabber grabber({.source = kVideo, .width = 320, .height = 240},
                       [&](const std::string& n) { notices.push_back(n); });
  Frame frame;
  EXPECT_EQ(grabber.read(frame), FrameGrabber::Status::kFailed);  // not open yet
  EXPECT_NE(grabber.error().find("is not open"), std::string::npos) << grabber.error();
  grabber.open();
  ASSERT_TRUE(grabber.is_open());
  EXPECT_GT(grabber.source_fps(), 0);

  std::size_t frames = 0;
  std::chrono::system_clock::time_point last;
  const auto before = std::chrono::system_clock::now();
  FrameGrabber::Status status;
  const void* previous_data = nullptr;
  while ((status = grabber.read(frame)) == FrameGrabber::Status::kFrame) {
    ASSERT_EQ(frame.image.type(), CV_8UC3);
    ASSERT_EQ(frame.image.cols, 320);
    ASSERT_EQ(frame.image.rows, 240);
    ASSERT_EQ(frame.sequence, frames);
    if (frames > 0) {
      ASSERT_GT(frame.stamp, last) << frames;
    }
    ASSERT_GE(frame.stamp, before);
    ASSERT_NE(static_cast<const void*>(frame.image.data), previous_data);  // a buffer per frame
    previous_data = frame.image.data;
    last = frame.stamp;
    ++frames;
  }
  EXPECT_EQ(status, FrameGrabber::Status::kEnded) << grabber.error();
  EXPECT_EQ(frames, 795u);
  EXPECT_EQ(grabber.frames_read(), 795u);
  EXPECT_NE(grabber.error().find("ended after 795 frames"), std::string::npos) << grabber.error();
  EXPECT_EQ(grabber.read(frame), FrameGrabber::Status::kEnded);
  EXPECT_LE(last, std::chrono::system_clock::now());
  EXPECT_EQ(grabber.source_size(), cv::Size(768, 576));
  EXPECT_TRUE(grabber.resizing());

  // The resize is said once, with both sizes.
  std::size_t resize_notices = 0;
  for (const auto& n : notices) {
    if (n.find("resizing") != std::string::npos) {
      ++resize_notices;
      EXPECT_NE(n.find("768x576"), std::string::npos) << n;
      EXPECT_NE(n.find("320x240"), std::string::npos) << n;
    }
  }
  EXPECT_EQ(resize_notices, 1u);

  // Opened again, it starts over.
  grabber.open();
  ASSERT_EQ(grabber.read(frame), FrameGrabber::Status::kFrame);
  EXPECT_EQ(frame.sequence, 0u);
  EXPECT_GT(frame.stamp, last);
}

TEST(FrameGrabber, KeepsTheSourcesSizeWhenNoneIsConfigured) {
  const std::string video = kData + "Megamind.avi";
  ASSERT_TRUE(std::filesystem::exists(video)) << "opencv-doc's " << video;
  std::vector<std::string> notices;
  FrameGrabber grabber({.source = video, .width = 0, .height = 0},
                       [&](const std::string& n) { notices.push_back(n); });
  grabber.open();
  Frame frame;
  ASSERT_EQ(grabber.read(frame), FrameGrabber::Status::kFrame) << grabber.error();
  EXPECT_EQ(frame.image.type(), CV_8UC3);
  EXPECT_EQ(frame.image.size(), grabber.source_size());
  EXPECT_GT(frame.image.cols, 0);
  EXPECT_FALSE(grabber.resizing());
  for (const auto& n : notices) EXPECT_EQ(n.find("resizing"), std::string::npos) << n;
  // The same size configured: no resize either.
  FrameGrabber same({.source = video, .width = frame.image.cols, .height = frame.image.rows});
  same.open();
  Frame other;
  ASSERT_EQ(same.read(other), FrameGrabber::Status::kFrame);
  EXPECT_FALSE(same.resizing());
  EXPECT_EQ(cv::norm(frame.image, other.image, cv::NORM_INF), 0);
}

TEST(FrameGrabber, ReportsASourceThatDoesNotOpen) {
  const auto expect_open_error = [](const std::string& source, const std::string& words) {
    FrameGrabber grabber({.source = source, .width = 320, .height = 240});
    try {
      grabber.open();
      ADD_FAILURE() << source << " opened";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
    EXPECT_FALSE(grabber.is_open());
    Frame frame;
    EXPECT_EQ(grabber.read(frame), FrameGrabber::Status::kFailed);
  };
  expect_open_error("/nonexistent/run.avi", "video file /nonexistent/run.avi: no such file");
  expect_open_error("/tmp", "is a directory");
  const auto text = std::filesystem::temp_directory_path() /
                    ("lookout_camera_driver_" + std::to_string(::getpid()) + ".avi");
  std::ofstream(text) << "not a video\n";
  expect_open_error(text.string(), "cannot open video file");
  std::filesystem::remove(text);
  expect_open_error("/dev/video_lookout_none", "cannot open V4L2 device /dev/video_lookout_none");
}

}  // namespace
}  // namespace lookout::drivers::camera
