// Where the camera driver's frames come from, and the OpenCV VideoCapture that reads them: a V4L2
// device (`/dev/video0`, `/dev/v4l/by-id/...`, or an index `0`), an RTSP stream (`rtsp://...`),
// an HTTP(S) stream (`http://...`, MJPEG cameras), or a video file. Frames come out BGR 8-bit at
// the configured size, stamped at capture. Pure: OpenCV, no DDS, no runtime.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>

namespace lookout::drivers::camera {

// A capture source string that cannot be used; the message says why and what is accepted.
class CaptureSourceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CaptureSource {
  enum class Kind {
    kV4l2Index,   // `0`: the V4L2 device of that index
    kV4l2Device,  // `/dev/video0`, any path under /dev/
    kRtsp,        // `rtsp://host[:port]/path` (also rtsps://)
    kHttp,        // `http://...` or `https://...`
    kFile,        // anything else: a video file's path
  };
  Kind kind = Kind::kFile;
  std::string location;  // the string VideoCapture opens (the path or URL); empty for an index
  int index = -1;        // kV4l2Index only

  // A live camera (a device or a stream): it gives frames until it fails. A file ends.
  bool live() const { return kind != Kind::kFile; }
  // What VideoCapture's backend should be: cv::CAP_V4L2 for devices, cv::CAP_FFMPEG for files
  // and streams (no probing of camera backends on a file it cannot read).
  int api_preference() const;
  // For messages: "V4L2 device /dev/video0", "RTSP stream rtsp://...", "video file x.avi".
  std::string describe() const;

  bool operator==(const CaptureSource&) const = default;
};

// Parses a capture source string (surrounding blanks ignored). Throws CaptureSourceError on an
// empty string, a negative or oversized index, a URL without a host, or a scheme OpenCV cannot
// open here (ftp://, udp://, ...). A file's existence is checked when it is opened, not here.
CaptureSource parse_capture_source(const std::string& text);

// One captured frame.
struct Frame {
  cv::Mat image;  // CV_8UC3, BGR, the configured size
  // When it was captured: the wall clock right after the grab; never earlier than the previous
  // frame's (a clock stepped back gives the previous stamp plus a microsecond).
  std::chrono::system_clock::time_point stamp;
  std::uint64_t sequence = 0;  // 0, 1, 2, ... from open()
};

struct FrameGrabberOptions {
  std::string source = "/dev/video0";
  // The frame size handed on; 0 x 0 keeps the source's own. A live device is asked for this size;
  // frames of another size are resized (and `notice` says so once).
  int width = 640;
  int height = 480;
  // Frames per second asked of a device (0: its default).
  double fps = 0;
};

// Throws std::invalid_argument naming the option when `o` cannot work (a source string that does
// not parse, a negative size, one of width and height zero, a negative or non-finite fps).
void validate(const FrameGrabberOptions& o);

// Reads frames from a capture source.
class FrameGrabber {
 public:
  enum class Status {
    kFrame,   // a frame was read
    kEnded,   // a video file reached its end
    kFailed,  // a live source gave no frame (unplugged, stream dropped) or a frame was unusable
  };
  // Notices for the operator (a resize, the source's properties); the component logs them.
  using Notice = std::function<void(const std::string&)>;

  explicit FrameGrabber(FrameGrabberOptions options, Notice notice = {});

  // Opens the source; throws std::runtime_error naming it when it cannot (a missing file, a
  // device that does not open, a stream that does not answer).
  void open();
  bool is_open() const { return capture_.isOpened(); }
  void close();

  // Reads the next frame into `frame` (kFrame), or says why there is none. After kEnded or
  // kFailed, error() says what happened; open() again to retry.
  Status read(Frame& frame);

  const CaptureSource& source() const { return source_; }
  const std::string& error() const { return error_; }
  // The source's own frame size (0 x 0 before the first frame) and whether frames are resized.
  cv::Size source_size() const { return source_size_; }
  bool resizing() const { return resizing_; }
  // The source's frame rate as OpenCV reports it (0 when it does not know).
  double source_fps() const;
  std::uint64_t frames_read() const { return sequence_; }

 private:
  // The frame as BGR 8-bit at the configured size, or false when it cannot be converted.
  bool convert(const cv::Mat& raw, cv::Mat& out);
  void note(const std::string& message) const;

  FrameGrabberOptions options_;
  CaptureSource source_;
  Notice notice_;
  cv::VideoCapture capture_;
  std::string error_;
  cv::Size source_size_;
  bool resizing_ = false;
  bool resize_noted_ = false;
  std::uint64_t sequence_ = 0;
  std::optional<std::chrono::system_clock::time_point> last_stamp_;
};

}  // namespace lookout::drivers::camera
