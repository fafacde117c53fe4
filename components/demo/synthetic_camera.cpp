#include "components/demo/synthetic_camera.hpp"

#include <chrono>

#include "components/runtime/registry.hpp"

namespace lookout::demo {

SyntheticCamera::SyntheticCamera(const runtime::NodeOptions& options) : Node(options) {
  width_ = declare_parameter<int>("width", 320, {"image width, pixels", 1, 8192});
  height_ = declare_parameter<int>("height", 240, {"image height, pixels", 1, 8192});
  const double rate = declare_parameter<double>("rate", 30.0, {"frames per second", 0.1, 1000.0});
  frame_id_ = declare_parameter<std::string>("frame_id", "camera", {"frame of the images"});
  publisher_ = create_publisher<sensor_msgs::msg::Image>("image_raw", "sensor_data");
  timer_ = create_timer(std::chrono::duration<double>(1.0 / rate), [this] { publish_frame(); });
  logger().info("publishing {}x{} rgb8 at {} Hz on '{}'", width_, height_, rate,
                publisher_->topic_name());
}

void SyntheticCamera::publish_frame() {
  auto image = std::make_unique<sensor_msgs::msg::Image>();
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  image->header.stamp.sec =
      static_cast<int32_t>(std::chrono::duration_cast<std::chrono::seconds>(now).count());
  image->header.stamp.nanosec = static_cast<uint32_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(now).count() % 1000000000);
  image->header.frame_id = frame_id_;
  image->width = static_cast<uint32_t>(width_);
  image->height = static_cast<uint32_t>(height_);
  image->encoding = "rgb8";
  image->step = image->width * 3;
  image->data.resize(static_cast<std::size_t>(image->step) * image->height);
  // Diagonal colour bands that move one pixel per frame: motion is visible in any viewer.
  const int shift = static_cast<int>(frames_ % 256);
  for (int y = 0; y < height_; ++y) {
    uint8_t* row = image->data.data() + static_cast<std::size_t>(y) * image->step;
    for (int x = 0; x < width_; ++x) {
      const int v = (x + y + shift) & 0xff;
      row[3 * x + 0] = static_cast<uint8_t>(v);
      row[3 * x + 1] = static_cast<uint8_t>(255 - v);
      row[3 * x + 2] = static_cast<uint8_t>((x * 255) / std::max(1, width_ - 1));
    }
  }
  publisher_->publish(std::move(image));
  ++frames_;
}

}  // namespace lookout::demo

LOOKOUT_REGISTER_COMPONENT(lookout::demo::SyntheticCamera, "lookout::demo::SyntheticCamera",
                           "publishes a moving test pattern as sensor_msgs/Image on image_raw")
