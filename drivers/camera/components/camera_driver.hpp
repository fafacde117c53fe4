// CameraDriver: a real camera (V4L2 device, RTSP/HTTP stream or video file) as the simulator's
// camera is seen by the search: camera/image_raw (bgr8, zero-copy in one process),
// camera/camera_info (the calibration file's, at the head's current zoom through the zoom table)
// and camera/frame_info (the head state and base pose the frame was captured with), all three of
// one frame under the same stamp, taken at capture. It listens to ptz/state and base/state.
// A stream that drops is reopened; a file ends, or loops.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "components/runtime/node.hpp"
#include "drivers/camera/calibration.hpp"
#include "drivers/camera/capture_source.hpp"
#include "msg/lookout_msgs.hpp"
#include "msg/sensor_msgs.hpp"

namespace lookout::drivers::camera {

// Every parameter of the driver, with its default; CameraDriver loads and checks them in one
// place (load_options).
struct CameraDriverOptions {
  std::string source = "/dev/video0";  // parse_capture_source's forms
  std::string calibration_file;        // ROS camera_calibration YAML; empty: ideal pinhole
  // Without a calibration file: the image size (0: 320x240, the paper's camera) and field of
  // view of an ideal pinhole. With one, frames are resized to its size.
  int width = 0;
  int height = 0;
  double hfov_deg = kPaperCamera.hfov_deg;
  // Field of view per zoom (the zoom the head reports, magnification); none: an ideal lens.
  std::optional<ZoomTable> zoom_table;
  // The zoom the calibration was taken at; 0: the zoom table's widest, else 1.
  double calibration_zoom = 0;
  double rate = 0;    // frames per second published; 0: a file's own rate, or as a device gives
  bool loop = false;  // a video file starts again at its end instead of stopping
  std::string frame_id = "camera";
  double camera_height = kPaperCamera.mount_height_m;  // metres above the floor
  // A frame is settled when the head state before its capture was settled for this long (frames
  // buffered in the device were exposed a little before they are grabbed).
  double settle_delay = 0.1;
  double reconnect_delay = 1.0;  // seconds between attempts to reopen a live source
};

class CameraDriver : public runtime::Node {
 public:
  explicit CameraDriver(const runtime::NodeOptions& options);
  ~CameraDriver() override;

  const CameraDriverOptions& options() const { return options_; }
  const CameraCalibration& calibration() const { return calibration_; }
  std::uint64_t frames_published() const { return frames_published_.load(); }
  // True once the capture thread has stopped for good (a file's end without loop).
  bool finished() const { return finished_.load(); }

 private:
  CameraDriverOptions load_options();
  void run();
  // Opens the source; false (after logging why) when it cannot.
  bool open_source();
  void publish(const Frame& frame);
  lookout_msgs::msg::PtzState head_at(std::chrono::system_clock::time_point stamp);
  // Waits `seconds` unless the driver stops first; false when it stopped.
  bool pause(double seconds);
  void on_ptz_state(const lookout_msgs::msg::PtzState& s);
  void on_base_state(const lookout_msgs::msg::BaseState& s);

  CameraDriverOptions options_;
  CameraCalibration calibration_;
  double calibration_zoom_ = 1.0;
  std::unique_ptr<FrameGrabber> grabber_;

  std::shared_ptr<runtime::Publisher<sensor_msgs::msg::Image>> image_pub_;
  std::shared_ptr<runtime::Publisher<sensor_msgs::msg::CameraInfo>> camera_info_pub_;
  std::shared_ptr<runtime::Publisher<lookout_msgs::msg::CameraFrameInfo>> frame_info_pub_;
  std::shared_ptr<runtime::Subscription<lookout_msgs::msg::PtzState>> ptz_sub_;
  std::shared_ptr<runtime::Subscription<lookout_msgs::msg::BaseState>> base_sub_;

  std::mutex mutex_;  // the head and base state below
  std::optional<lookout_msgs::msg::PtzState> head_;
  // When the head was first seen settled in its current pose (the wall clock).
  std::optional<std::chrono::system_clock::time_point> settled_since_;
  std::optional<lookout_msgs::msg::BaseState> base_;
  bool warned_no_head_ = false;
  int failed_opens_ = 0;  // attempts to open the source in a row that failed (capture thread)

  std::mutex stop_mutex_;
  std::condition_variable stop_cv_;
  bool stopping_ = false;
  std::atomic<std::uint64_t> frames_published_{0};
  std::atomic<bool> finished_{false};
  std::thread thread_;
};

}  // namespace lookout::drivers::camera
