#include "drivers/camera/capture_source.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>

namespace lookout::drivers::camera {

namespace {

constexpr const char* kAccepted =
    "give /dev/videoN (or another V4L2 device under /dev/), a device index such as 0, "
    "rtsp://host/path, http(s)://host/path, or a video file's path";

constexpr int kMaxIndex = 255;  // V4L2's video minors

std::string trim(const std::string& s) {
  const auto blank = [](unsigned char c) { return std::isspace(c) != 0; };
  const auto b = std::find_if_not(s.begin(), s.end(), blank);
  const auto e = std::find_if_not(s.rbegin(), s.rend(), blank).base();
  return b < e ? std::string(b, e) : std::string();
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool all_digits(const std::string& s, std::size_t from) {
  return s.size() > from && std::all_of(s.begin() + static_cast<std::ptrdiff_t>(from), s.end(),
                                        [](unsigned char c) { return std::isdigit(c) != 0; });
}

std::string size_text(cv::Size s) {
  return std::to_string(s.width) + "x" + std::to_string(s.height);
}

}  // namespace

CaptureSource parse_capture_source(const std::string& text) {
  const std::string s = trim(text);
  if (s.empty()) throw CaptureSourceError("empty capture source: " + std::string(kAccepted));

  if (all_digits(s, 0) || (s[0] == '-' && all_digits(s, 1))) {
    int index = -1;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), index);
    if (ec != std::errc() || end != s.data() + s.size() || index < 0 || index > kMaxIndex) {
      throw CaptureSourceError("capture source '" + s + "': a device index must be 0 to " +
                               std::to_string(kMaxIndex));
    }
    return {CaptureSource::Kind::kV4l2Index, "", index};
  }

  if (const auto sep = s.find("://"); sep != std::string::npos) {
    const std::string scheme = lower(s.substr(0, sep));
    const std::string rest = s.substr(sep + 3);
    if (scheme == "file") {
      if (rest.empty()) throw CaptureSourceError("capture source '" + s + "': no file path");
      return {CaptureSource::Kind::kFile, rest, -1};
    }
    CaptureSource::Kind kind;
    if (scheme == "rtsp" || scheme == "rtsps") {
      kind = CaptureSource::Kind::kRtsp;
    } else if (scheme == "http" || scheme == "https") {
      kind = CaptureSource::Kind::kHttp;
    } else {
      throw CaptureSourceError("capture source '" + s + "': unsupported scheme '" + scheme +
                               "://' (accepted: rtsp://, rtsps://, http://, https://, file://); " +
                               kAccepted);
    }
    // The authority: up to the path, without user:password@.
    std::string host = rest.substr(0, rest.find_first_of("/?#"));
    if (const auto at = host.rfind('@'); at != std::string::npos) host = host.substr(at + 1);
    if (host.empty() || host[0] == ':') {
      throw CaptureSourceError("capture source '" + s + "': no host after '" + scheme + "://'");
    }
    return {kind, s, -1};
  }

  if (s.rfind("/dev/", 0) == 0) {
    if (s.size() == 5) throw CaptureSourceError("capture source '/dev/': no device name");
    return {CaptureSource::Kind::kV4l2Device, s, -1};
  }
  return {CaptureSource::Kind::kFile, s, -1};
}

int CaptureSource::api_preference() const {
  switch (kind) {
    case Kind::kV4l2Index:
    case Kind::kV4l2Device:
      return cv::CAP_V4L2;
    case Kind::kRtsp:
    case Kind::kHttp:
    case Kind::kFile:
      // FFmpeg for files too: CAP_ANY would probe every camera backend on a file it cannot
      // read (libdc1394 through libusb, which leaks its device list).
      return cv::CAP_FFMPEG;
  }
  return cv::CAP_ANY;
}

std::string CaptureSource::describe() const {
  switch (kind) {
    case Kind::kV4l2Index:
      return "V4L2 device index " + std::to_string(index);
    case Kind::kV4l2Device:
      return "V4L2 device " + location;
    case Kind::kRtsp:
      return "RTSP stream " + location;
    case Kind::kHttp:
      return "HTTP stream " + location;
    case Kind::kFile:
      break;
  }
  return "video file " + location;
}

void validate(const FrameGrabberOptions& o) {
  try {
    parse_capture_source(o.source);
  } catch (const CaptureSourceError& e) {
    throw std::invalid_argument(std::string("source: ") + e.what());
  }
  if (o.width < 0 || o.height < 0) {
    throw std::invalid_argument("width, height: must not be negative, got " +
                                std::to_string(o.width) + "x" + std::to_string(o.height));
  }
  if ((o.width == 0) != (o.height == 0)) {
    throw std::invalid_argument(
        "width, height: give both, or both 0 for the source's own size, got " +
        std::to_string(o.width) + "x" + std::to_string(o.height));
  }
  if (!std::isfinite(o.fps) || o.fps < 0) {
    throw std::invalid_argument("fps: must be 0 (the device's default) or positive, got " +
                                std::to_string(o.fps));
  }
}

FrameGrabber::FrameGrabber(FrameGrabberOptions options, Notice notice)
    : options_(std::move(options)), notice_(std::move(notice)) {
  validate(options_);
  source_ = parse_capture_source(options_.source);
}

void FrameGrabber::note(const std::string& message) const {
  if (notice_) notice_(message);
}

void FrameGrabber::open() {
  close();
  error_.clear();
  if (source_.kind == CaptureSource::Kind::kFile) {
    std::error_code ec;
    if (!std::filesystem::exists(source_.location, ec)) {
      throw std::runtime_error(source_.describe() + ": no such file");
    }
    if (std::filesystem::is_directory(source_.location, ec)) {
      throw std::runtime_error(source_.describe() + ": is a directory, not a video file");
    }
  }
  const bool opened = source_.kind == CaptureSource::Kind::kV4l2Index
                          ? capture_.open(source_.index, source_.api_preference())
                          : capture_.open(source_.location, source_.api_preference());
  if (!opened || !capture_.isOpened()) {
    capture_.release();
    throw std::runtime_error("cannot open " + source_.describe() +
                             (source_.live() ? " (is it connected, and is the address right?)"
                                             : " (not a video OpenCV can read)"));
  }
  if (source_.kind == CaptureSource::Kind::kV4l2Index ||
      source_.kind == CaptureSource::Kind::kV4l2Device) {
    // Asked of the device; what it gives is checked frame by frame.
    if (options_.width > 0) {
      capture_.set(cv::CAP_PROP_FRAME_WIDTH, options_.width);
      capture_.set(cv::CAP_PROP_FRAME_HEIGHT, options_.height);
    }
    if (options_.fps > 0) capture_.set(cv::CAP_PROP_FPS, options_.fps);
  }
  sequence_ = 0;
  note("opened " + source_.describe() + " (" + capture_.getBackendName() +
       "): " + std::to_string(static_cast<int>(capture_.get(cv::CAP_PROP_FRAME_WIDTH))) + "x" +
       std::to_string(static_cast<int>(capture_.get(cv::CAP_PROP_FRAME_HEIGHT))) + " at " +
       std::to_string(source_fps()) + " fps");
}

void FrameGrabber::close() {
  if (capture_.isOpened()) capture_.release();
}

double FrameGrabber::source_fps() const {
  if (!capture_.isOpened()) return 0;
  const double fps = capture_.get(cv::CAP_PROP_FPS);
  return std::isfinite(fps) && fps > 0 ? fps : 0;
}

FrameGrabber::Status FrameGrabber::read(Frame& frame) {
  if (!capture_.isOpened()) {
    error_ = source_.describe() + " is not open";
    return Status::kFailed;
  }
  if (!capture_.grab()) {
    if (source_.live()) {
      error_ = source_.describe() + " gave no frame after " + std::to_string(sequence_) +
               " (unplugged, or the stream dropped)";
      return Status::kFailed;
    }
    error_ = source_.describe() + " ended after " + std::to_string(sequence_) + " frames";
    return Status::kEnded;
  }
  // Stamped at capture: the grab has the frame, decoding it comes after.
  auto stamp = std::chrono::system_clock::now();
  if (last_stamp_ && stamp <= *last_stamp_) stamp = *last_stamp_ + std::chrono::microseconds(1);

  cv::Mat raw;
  if (!capture_.retrieve(raw) || raw.empty()) {
    error_ = source_.describe() + ": frame " + std::to_string(sequence_) + " could not be decoded";
    return Status::kFailed;
  }
  cv::Mat image;
  if (!convert(raw, image)) {
    error_ = source_.describe() + ": frame " + std::to_string(sequence_) +
             " has an unsupported pixel format (type " + std::to_string(raw.type()) + ")";
    return Status::kFailed;
  }
  last_stamp_ = stamp;
  frame.image = image;
  frame.stamp = stamp;
  frame.sequence = sequence_++;
  return Status::kFrame;
}

bool FrameGrabber::convert(const cv::Mat& raw, cv::Mat& out) {
  cv::Mat eight;
  switch (raw.depth()) {
    case CV_8U:
      eight = raw;
      break;
    case CV_16U:
      raw.convertTo(eight, CV_8U, 1.0 / 256.0);
      break;
    default:
      return false;
  }
  cv::Mat bgr;
  switch (eight.channels()) {
    case 1:
      cv::cvtColor(eight, bgr, cv::COLOR_GRAY2BGR);
      break;
    case 3:
      bgr = eight;
      break;
    case 4:
      cv::cvtColor(eight, bgr, cv::COLOR_BGRA2BGR);
      break;
    default:
      return false;
  }
  const cv::Size target =
      options_.width > 0 ? cv::Size(options_.width, options_.height) : bgr.size();
  if (raw.size() != source_size_) {
    source_size_ = raw.size();
    resize_noted_ = false;
  }
  resizing_ = bgr.size() != target;
  if (resizing_) {
    if (!resize_noted_) {
      note(source_.describe() + " gives " + size_text(bgr.size()) + " frames; resizing them to " +
           size_text(target));
      resize_noted_ = true;
    }
    const bool shrinking = target.width < bgr.cols || target.height < bgr.rows;
    cv::resize(bgr, out, target, 0, 0, shrinking ? cv::INTER_AREA : cv::INTER_LINEAR);
  } else {
    out = bgr;
  }
  // Every frame its own buffer: a frame handed on is never overwritten by the next capture.
  if (out.data == raw.data && out.u == nullptr) out = out.clone();
  return true;
}

}  // namespace lookout::drivers::camera
