#include "components/demo/frame_rate_monitor.hpp"

#include <chrono>

#include "components/runtime/registry.hpp"
#include "components/runtime/time.hpp"

namespace lookout::demo {

FrameRateMonitor::FrameRateMonitor(const runtime::NodeOptions& options) : Node(options) {
  const double period =
      declare_parameter<double>("report_period", 1.0, {"seconds between reports", 0.05, 3600.0});
  subscription_ = create_subscription<sensor_msgs::msg::Image>(
      "image", "sensor_data",
      [this](std::shared_ptr<const sensor_msgs::msg::Image> image) { on_image(std::move(image)); });
  timer_ = create_timer(std::chrono::duration<double>(period), [this] { report(); });
}

void FrameRateMonitor::on_image(std::shared_ptr<const sensor_msgs::msg::Image> image) {
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  const double stamp = runtime::to_seconds(image->header.stamp);
  const double latency = std::chrono::duration<double>(now).count() - stamp;
  std::lock_guard lock(mutex_);
  ++total_;
  ++window_frames_;
  window_latency_sum_ += latency;
  last_size_ =
      std::to_string(image->width) + "x" + std::to_string(image->height) + " " + image->encoding;
}

void FrameRateMonitor::report() {
  std::lock_guard lock(mutex_);
  const auto now = runtime::Clock::now();
  const double seconds = std::chrono::duration<double>(now - window_start_).count();
  if (window_frames_ == 0) {
    logger().info("no images on '{}' for {:.1f} s", subscription_->topic_name(), seconds);
  } else {
    logger().info("'{}': {:.1f} Hz, {}, mean latency {:.0f} us, {} frames in all",
                  subscription_->topic_name(), window_frames_ / seconds, last_size_,
                  1e6 * window_latency_sum_ / window_frames_, total_);
  }
  window_frames_ = 0;
  window_latency_sum_ = 0;
  window_start_ = now;
}

}  // namespace lookout::demo

LOOKOUT_REGISTER_COMPONENT(lookout::demo::FrameRateMonitor, "lookout::demo::FrameRateMonitor",
                           "logs the rate, size and latency of sensor_msgs/Image on image")
