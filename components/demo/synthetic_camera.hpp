// SyntheticCamera: publishes sensor_msgs/Image frames of a moving test pattern at a fixed
// rate. A real source of images for the pipeline before the simulator takes over.
#pragma once

#include "components/runtime/node.hpp"
#include "msg/sensor_msgs.hpp"

namespace lookout::demo {

class SyntheticCamera : public runtime::Node {
 public:
  explicit SyntheticCamera(const runtime::NodeOptions& options);
  uint64_t frames_published() const { return frames_; }

 private:
  void publish_frame();

  int width_;
  int height_;
  std::string frame_id_;
  std::shared_ptr<runtime::Publisher<sensor_msgs::msg::Image>> publisher_;
  std::shared_ptr<runtime::Timer> timer_;
  uint64_t frames_ = 0;
};

}  // namespace lookout::demo
