#include "drivers/camera/components/camera_driver.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/yaml_reader.hpp"
#include "components/runtime/registry.hpp"
#include "drivers/image_message.hpp"

namespace lookout::drivers::camera {
namespace {

builtin_interfaces::msg::Time to_time(std::chrono::system_clock::time_point t) {
  const auto ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
  builtin_interfaces::msg::Time m;
  m.sec = static_cast<int32_t>(ns / 1000000000);
  m.nanosec = static_cast<uint32_t>(ns % 1000000000);
  return m;
}

// A zoom table file: `zoom_table: [[zoom, hfov_deg], ...]`.
ZoomTable read_zoom_table_file(const std::string& path) {
  const common::YamlReader r(path);
  const YAML::Node root = common::YamlReader::load_file(path, r);
  r.allow_keys(root, "", {"zoom_table"});
  return ZoomTable::from_yaml(r.require(root, "zoom_table", ""), r, "zoom_table");
}

}  // namespace

CameraDriverOptions CameraDriver::load_options() {
  CameraDriverOptions o;
  o.source = declare_parameter<std::string>(
      "source", o.source,
      {"capture source: a V4L2 device (/dev/video0) or index (0), rtsp://..., http(s)://..., or "
       "a video file"});
  o.calibration_file = declare_parameter<std::string>(
      "calibration_file", o.calibration_file,
      {"ROS camera_calibration YAML of the camera; empty: an ideal pinhole of width x height "
       "and hfov_deg"});
  o.width = declare_parameter<int>("width", o.width,
                                   {"image width without a calibration file; 0: 320", 0, 16384});
  o.height = declare_parameter<int>("height", o.height,
                                    {"image height without a calibration file; 0: 240", 0, 16384});
  o.hfov_deg = declare_parameter<double>(
      "hfov_deg", o.hfov_deg,
      {"horizontal field of view at the calibration zoom without a calibration file, degrees", 1.0,
       179.0});
  const auto table_zoom = declare_parameter<std::vector<double>>(
      "zoom_table.zoom", {}, {"zoom table: the zooms (as the head reports them), increasing"});
  const auto table_hfov = declare_parameter<std::vector<double>>(
      "zoom_table.hfov_deg", {},
      {"zoom table: the horizontal field of view at each zoom, degrees, decreasing"});
  const auto table_file = declare_parameter<std::string>(
      "zoom_table_file", "", {"YAML file with zoom_table: [[zoom, hfov_deg], ...]; empty: none"});
  o.calibration_zoom = declare_parameter<double>(
      "calibration_zoom", o.calibration_zoom,
      {"the zoom the calibration was taken at; 0: the zoom table's widest, else 1", 0.0, 1000.0});
  o.rate = declare_parameter<double>(
      "rate", o.rate,
      {"frames per second published; 0: a file's own rate, or every frame a device gives", 0.0,
       1000.0});
  o.loop = declare_parameter<bool>("loop", o.loop, {"a video file starts again at its end"});
  o.frame_id = declare_parameter<std::string>("frame_id", o.frame_id, {"camera frame id"});
  o.camera_height = declare_parameter<double>(
      "camera_height", o.camera_height,
      {"the camera's optical centre above the floor, metres", 0.01, 100.0});
  o.settle_delay = declare_parameter<double>(
      "settle_delay", o.settle_delay,
      {"a frame is settled when the head was settled this long before its capture, seconds", 0.0,
       10.0});
  o.reconnect_delay = declare_parameter<double>(
      "reconnect_delay", o.reconnect_delay,
      {"seconds between attempts to reopen a live source that failed", 0.01, 600.0});

  if (o.frame_id.empty()) reject_parameter("frame_id", "must not be empty");
  try {
    (void)parse_capture_source(o.source);
  } catch (const CaptureSourceError& e) {
    reject_parameter("source", e.what());
  }
  if ((o.width == 0) != (o.height == 0)) {
    reject_parameter(o.width == 0 ? "width" : "height",
                     "width and height are given together, or neither");
  }
  if (table_zoom.size() != table_hfov.size()) {
    reject_parameter("zoom_table.hfov_deg", "has " + std::to_string(table_hfov.size()) +
                                                " values for " + std::to_string(table_zoom.size()) +
                                                " zooms");
  }
  if (!table_zoom.empty() && !table_file.empty()) {
    reject_parameter("zoom_table_file", "give the zoom table in a file or as zoom_table, not both");
  }
  if (!table_zoom.empty()) {
    std::vector<ZoomTable::Point> points;
    for (std::size_t i = 0; i < table_zoom.size(); ++i)
      points.push_back({table_zoom[i], table_hfov[i]});
    try {
      o.zoom_table.emplace(std::move(points));
    } catch (const std::invalid_argument& e) {
      reject_parameter("zoom_table.zoom", e.what());
    }
  } else if (!table_file.empty()) {
    try {
      o.zoom_table.emplace(read_zoom_table_file(table_file));
    } catch (const common::YamlError& e) {
      reject_parameter("zoom_table_file", e.what());
    }
  }
  return o;
}

CameraDriver::CameraDriver(const runtime::NodeOptions& node_options) : Node(node_options) {
  options_ = load_options();
  const CameraDriverOptions& o = options_;
  if (o.calibration_file.empty()) {
    const int w = o.width > 0 ? o.width : kPaperCamera.width_px;
    const int h = o.height > 0 ? o.height : kPaperCamera.height_px;
    calibration_ = ideal_calibration(w, h, o.hfov_deg, name());
    logger().warn("no calibration_file: an ideal pinhole {}x{} of {:.1f} deg is published", w, h,
                  o.hfov_deg);
  } else {
    try {
      // A malformed file throws YamlError, "FILE:LINE: KEY: message".
      calibration_ = read_calibration(o.calibration_file);
    } catch (const common::YamlError& e) {
      reject_parameter("calibration_file", e.what());
    }
    if (o.width > 0 &&
        (o.width != calibration_.image_width || o.height != calibration_.image_height)) {
      reject_parameter("width", "the calibration file '" + o.calibration_file + "' is for " +
                                    std::to_string(calibration_.image_width) + "x" +
                                    std::to_string(calibration_.image_height) + " images, not " +
                                    std::to_string(o.width) + "x" + std::to_string(o.height));
    }
  }
  calibration_zoom_ = o.calibration_zoom > 0 ? o.calibration_zoom
                      : o.zoom_table         ? o.zoom_table->zoom_min()
                                             : 1.0;

  FrameGrabberOptions g;
  g.source = o.source;
  g.width = calibration_.image_width;
  g.height = calibration_.image_height;
  g.fps = o.rate;
  grabber_ = std::make_unique<FrameGrabber>(
      g, [this](const std::string& notice) { logger().info("{}", notice); });
  if (!grabber_->source().live()) {
    // A file that is not there is a mistake in the launch file: say so at start. A live source
    // may come later (a camera plugged in, a stream starting): the capture thread retries.
    try {
      grabber_->open();
    } catch (const std::runtime_error& e) {
      reject_parameter("source", e.what());
    }
  }

  image_pub_ = create_publisher<sensor_msgs::msg::Image>("camera/image_raw", "sensor_data");
  camera_info_pub_ =
      create_publisher<sensor_msgs::msg::CameraInfo>("camera/camera_info", "sensor_data");
  frame_info_pub_ =
      create_publisher<lookout_msgs::msg::CameraFrameInfo>("camera/frame_info", "default");
  ptz_sub_ = create_subscription<lookout_msgs::msg::PtzState>(
      "ptz/state", "default", [this](const lookout_msgs::msg::PtzState& s) { on_ptz_state(s); });
  base_sub_ = create_subscription<lookout_msgs::msg::BaseState>(
      "base/state", "default", [this](const lookout_msgs::msg::BaseState& s) { on_base_state(s); });

  logger().info("camera {} ({}x{}, {:.1f} deg at zoom {}{}), publishing on '{}'",
                grabber_->source().describe(), calibration_.image_width, calibration_.image_height,
                horizontal_fov_deg(calibration_), calibration_zoom_,
                o.zoom_table ? ", zoom table" : "", image_pub_->topic_name());
  thread_ = std::thread([this] { run(); });
}

CameraDriver::~CameraDriver() {
  {
    std::lock_guard lock(stop_mutex_);
    stopping_ = true;
  }
  stop_cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

bool CameraDriver::pause(double seconds) {
  std::unique_lock lock(stop_mutex_);
  return !stop_cv_.wait_for(lock, std::chrono::duration<double>(seconds),
                            [this] { return stopping_; });
}

bool CameraDriver::open_source() {
  try {
    grabber_->open();
    if (failed_opens_ > 0) logger().info("{} is back", grabber_->source().describe());
    failed_opens_ = 0;
    return true;
  } catch (const std::exception& e) {
    // Said at once, then once a minute or so: a camera that stays away does not flood the log.
    const int every = std::max(1, static_cast<int>(60.0 / options_.reconnect_delay));
    if (failed_opens_++ % every == 0) {
      logger().error("{}; retrying every {} s", e.what(), options_.reconnect_delay);
    }
    return false;
  }
}

void CameraDriver::run() {
  const bool live = grabber_->source().live();
  // Frames are paced for a file (it would give them as fast as it decodes) and for a device
  // asked for a rate it does not keep; a device without a rate gives its own pace.
  auto period = [&] {
    const double rate = options_.rate > 0                     ? options_.rate
                        : !live && grabber_->source_fps() > 0 ? grabber_->source_fps()
                        : !live                               ? 30.0
                                                              : 0.0;
    return rate > 0 ? std::chrono::duration<double>(1.0 / rate) : std::chrono::duration<double>(0);
  };
  auto next = std::chrono::steady_clock::now();
  Frame frame;
  while (pause(0)) {
    if (!grabber_->is_open()) {
      if (!open_source()) {
        if (!pause(options_.reconnect_delay)) break;
        continue;
      }
    }
    const auto status = grabber_->read(frame);
    if (status == FrameGrabber::Status::kFrame) {
      const auto p = period();
      if (p.count() > 0) {
        const auto now = std::chrono::steady_clock::now();
        if (live && now < next) continue;  // a device faster than the rate: drop the frame
        next = std::max(next + std::chrono::duration_cast<std::chrono::steady_clock::duration>(p),
                        now - std::chrono::duration_cast<std::chrono::steady_clock::duration>(p));
      }
      try {
        publish(frame);
      } catch (const std::exception& e) {
        logger().error("publishing frame {} failed: {}", frame.sequence, e.what());
      }
      if (!live && p.count() > 0) {
        std::unique_lock lock(stop_mutex_);
        if (stop_cv_.wait_until(lock, next, [this] { return stopping_; })) break;
      }
      continue;
    }
    if (status == FrameGrabber::Status::kEnded || !live) {
      if (options_.loop && frames_published_.load() > 0) {
        logger().info("{}; looping", grabber_->error());
        grabber_->close();
        continue;
      }
      logger().warn("{}; no more frames", grabber_->error());
      grabber_->close();
      break;
    }
    logger().error("{}; reopening in {} s", grabber_->error(), options_.reconnect_delay);
    grabber_->close();
    if (!pause(options_.reconnect_delay)) break;
  }
  finished_ = true;
}

lookout_msgs::msg::PtzState CameraDriver::head_at(std::chrono::system_clock::time_point stamp) {
  std::lock_guard lock(mutex_);
  lookout_msgs::msg::PtzState s;
  if (head_) {
    s = *head_;
    const auto delay = std::chrono::duration_cast<std::chrono::system_clock::duration>(
        std::chrono::duration<double>(options_.settle_delay));
    s.settled = head_->settled && settled_since_ && *settled_since_ + delay <= stamp;
  } else {
    // No head (yet): a fixed camera at its calibration zoom, never settled.
    if (!warned_no_head_) {
      logger().warn("no head state on '{}' yet: frames go out unsettled at zoom {}",
                    ptz_sub_->topic_name(), calibration_zoom_);
      warned_no_head_ = true;
    }
    s.zoom = s.zoom_min = s.zoom_max = calibration_zoom_;
  }
  return s;
}

void CameraDriver::publish(const Frame& frame) {
  std_msgs::msg::Header header;
  header.stamp = to_time(frame.stamp);
  header.frame_id = options_.frame_id;

  auto info = std::make_unique<lookout_msgs::msg::CameraFrameInfo>();
  info->header = header;
  info->frame_seq = frames_published_.load() + 1;
  info->ptz = head_at(frame.stamp);
  {
    std::lock_guard lock(mutex_);
    if (base_) info->base_pose = base_->pose;
  }
  info->camera_height = options_.camera_height;

  // The camera's own optics at the head's zoom: the zoom table's, not the head's idea of them.
  const CameraCalibration at_zoom = calibration_at_zoom(
      calibration_, calibration_zoom_, info->ptz.zoom > 0 ? info->ptz.zoom : calibration_zoom_,
      options_.zoom_table ? &*options_.zoom_table : nullptr);
  info->ptz.horizontal_fov = pinhole::fov_of(at_zoom.image_width, at_zoom.fx());
  info->ptz.vertical_fov = pinhole::fov_of(at_zoom.image_height, at_zoom.fy());

  auto cam = std::make_unique<sensor_msgs::msg::CameraInfo>();
  cam->header = header;
  cam->width = static_cast<uint32_t>(at_zoom.image_width);
  cam->height = static_cast<uint32_t>(at_zoom.image_height);
  cam->distortion_model = at_zoom.distortion_model;
  cam->d = at_zoom.D;
  std::copy(at_zoom.K.begin(), at_zoom.K.end(), cam->k.begin());
  std::copy(at_zoom.R.begin(), at_zoom.R.end(), cam->r.begin());
  std::copy(at_zoom.P.begin(), at_zoom.P.end(), cam->p.begin());

  const cv::Mat& pixels = frame.image;  // BGR 8-bit at the calibration's size
  auto image = std::make_unique<sensor_msgs::msg::Image>();
  image->header = header;
  fill_image(pixels, "bgr8", *image);  // what vision wraps without a copy

  // The infos go first: a consumer that gets the image can already pair it by stamp.
  frame_info_pub_->publish(std::move(info));
  camera_info_pub_->publish(std::move(cam));
  image_pub_->publish(std::move(image));
  ++frames_published_;
}

void CameraDriver::on_ptz_state(const lookout_msgs::msg::PtzState& s) {
  std::lock_guard lock(mutex_);
  // A new command starts a new settling; a settled head's small position jitter does not.
  const bool moved = !head_ || head_->command_id != s.command_id;
  if (!s.settled) {
    settled_since_.reset();
  } else if (!settled_since_ || moved) {
    settled_since_ = std::chrono::system_clock::now();
  }
  head_ = s;
}

void CameraDriver::on_base_state(const lookout_msgs::msg::BaseState& s) {
  std::lock_guard lock(mutex_);
  base_ = s;
}

}  // namespace lookout::drivers::camera

LOOKOUT_REGISTER_COMPONENT(lookout::drivers::camera::CameraDriver,
                           "lookout::drivers::camera::CameraDriver",
                           "a V4L2, RTSP/HTTP or video file camera: image_raw, camera_info at the "
                           "head's zoom, frame_info with the head state at capture")
