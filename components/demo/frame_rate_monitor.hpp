// FrameRateMonitor: subscribes to images and logs their rate, size and latency.
#pragma once

#include "components/runtime/node.hpp"
#include "msg/sensor_msgs.hpp"

namespace lookout::demo {

class FrameRateMonitor : public runtime::Node {
 public:
  explicit FrameRateMonitor(const runtime::NodeOptions& options);
  uint64_t frames_received() const { return total_; }

 private:
  void on_image(std::shared_ptr<const sensor_msgs::msg::Image> image);
  void report();

  std::shared_ptr<runtime::Subscription<sensor_msgs::msg::Image>> subscription_;
  std::shared_ptr<runtime::Timer> timer_;
  std::mutex mutex_;
  uint64_t total_ = 0;
  uint64_t window_frames_ = 0;
  double window_latency_sum_ = 0;
  std::string last_size_;
  runtime::Clock::time_point window_start_ = runtime::Clock::now();
};

}  // namespace lookout::demo
