#include "dashboard/images.hpp"

#include <chrono>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "idl/validation.hpp"

namespace lookout::dashboard {

std::shared_ptr<const std::string> encode_map_png(const nav_msgs::msg::OccupancyGrid& grid) {
  const std::size_t w = grid.info.width, h = grid.info.height;
  if (w == 0 || h == 0 || grid.data.size() != w * h) {
    throw std::invalid_argument("occupancy grid of " + std::to_string(w) + "x" + std::to_string(h) +
                                " cells has " + std::to_string(grid.data.size()) + " values");
  }
  cv::Mat img(static_cast<int>(h), static_cast<int>(w), CV_8UC1);
  for (std::size_t i = 0; i < grid.data.size(); ++i) {
    const int v = grid.data[i];
    // Probability of occupancy in percent; -1 (or anything out of range) is unknown.
    img.data[i] = v < 0 || v > 100 ? 170 : static_cast<uint8_t>(255 - v * 255 / 100);
  }
  std::vector<uchar> out;
  if (!cv::imencode(".png", img, out)) throw std::runtime_error("PNG encoding failed");
  return std::make_shared<const std::string>(out.begin(), out.end());
}

std::string encode_jpeg(const sensor_msgs::msg::Image& image, int quality) {
  if (const std::string why = idl::validate(image); !why.empty()) {
    throw std::invalid_argument(why);
  }
  int type = 0;
  int conversion = -1;
  const std::string& e = image.encoding;
  if (e == "bgr8") {
    type = CV_8UC3;
  } else if (e == "rgb8") {
    type = CV_8UC3;
    conversion = cv::COLOR_RGB2BGR;
  } else if (e == "bgra8") {
    type = CV_8UC4;
    conversion = cv::COLOR_BGRA2BGR;
  } else if (e == "rgba8") {
    type = CV_8UC4;
    conversion = cv::COLOR_RGBA2BGR;
  } else if (e == "mono8") {
    type = CV_8UC1;
  } else {
    throw std::invalid_argument("cannot show an image of encoding '" + e + "'");
  }
  const int bpp = CV_ELEM_SIZE(type);
  if (image.width == 0 || image.height == 0 ||
      image.step < static_cast<uint64_t>(image.width) * static_cast<uint64_t>(bpp) ||
      image.data.size() < static_cast<std::size_t>(image.step) * image.height) {
    throw std::invalid_argument("image of " + std::to_string(image.width) + "x" +
                                std::to_string(image.height) + " pixels has " +
                                std::to_string(image.data.size()) + " bytes");
  }
  // The buffer is only read: encode straight from the message.
  const cv::Mat view(static_cast<int>(image.height), static_cast<int>(image.width), type,
                     const_cast<uint8_t*>(image.data.data()), image.step);
  cv::Mat bgr = view;
  if (conversion >= 0) cv::cvtColor(view, bgr, conversion);
  std::vector<uchar> out;
  if (!cv::imencode(".jpg", bgr, out, {cv::IMWRITE_JPEG_QUALITY, quality})) {
    throw std::runtime_error("JPEG encoding failed");
  }
  return std::string(out.begin(), out.end());
}

FrameEncoder::FrameEncoder(double rate_hz, Sink sink, std::shared_ptr<spdlog::logger> log)
    : rate_hz_(rate_hz), sink_(std::move(sink)), log_(std::move(log)) {
  if (!(rate_hz_ > 0)) throw std::invalid_argument("the frame rate must be positive");
  thread_ = std::thread([this] { run(); });
}

FrameEncoder::~FrameEncoder() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

void FrameEncoder::submit(std::shared_ptr<const sensor_msgs::msg::Image> image) {
  {
    std::lock_guard lock(mutex_);
    ++submitted_;
    if (pending_) ++dropped_;
    pending_ = std::move(image);
  }
  cv_.notify_one();
}

uint64_t FrameEncoder::submitted() const {
  std::lock_guard lock(mutex_);
  return submitted_;
}
uint64_t FrameEncoder::encoded() const {
  std::lock_guard lock(mutex_);
  return encoded_;
}
uint64_t FrameEncoder::dropped() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}

void FrameEncoder::run() {
  using Clock = std::chrono::steady_clock;
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz_));
  Clock::time_point next = Clock::now();
  uint64_t seq = 0;
  std::unique_lock lock(mutex_);
  while (true) {
    // Wait for the next slot first, then take whatever frame is newest by then.
    cv_.wait_until(lock, next, [this] { return stop_; });
    if (stop_) return;
    cv_.wait(lock, [this] { return stop_ || pending_; });
    if (stop_) return;
    auto image = std::move(pending_);
    pending_.reset();
    lock.unlock();
    EncodedFrame f;
    bool ok = false;
    try {
      f.jpeg = std::make_shared<const std::string>(encode_jpeg(*image));
      f.seq = ++seq;
      f.stamp = stamp_key(image->header.stamp);
      f.width = image->width;
      f.height = image->height;
      ok = true;
    } catch (const std::exception& e) {
      if (log_) log_->warn("camera frame not shown: {}", e.what());
    }
    if (ok) sink_(std::move(f));
    next = Clock::now() + period;
    lock.lock();
    if (ok) {
      ++encoded_;
    } else {
      ++failed_;
    }
  }
}

}  // namespace lookout::dashboard
