#include "tests/bench/building/instant_vision.hpp"

#include "components/runtime/registry.hpp"

namespace lookout::bench {

InstantVision::InstantVision(const runtime::NodeOptions& options) : Node(options) {
  result_pub_ = create_publisher<lookout_msgs::msg::LookResult>("vision/result", "default");
  base_sub_ = create_subscription<lookout_msgs::msg::BaseState>(
      "base/state", "default", [this](const lookout_msgs::msg::BaseState& s) {
        std::lock_guard lock(mutex_);
        last_stamp_ = s.header.stamp;
      });
  look_sub_ = create_subscription<lookout_msgs::msg::LookRequest>(
      "vision/look", "default", [this](const lookout_msgs::msg::LookRequest& r) { on_look(r); });
}

void InstantVision::on_look(const lookout_msgs::msg::LookRequest& request) {
  const auto t0 = std::chrono::steady_clock::now();
  lookout_msgs::msg::LookResult r;
  {
    std::lock_guard lock(mutex_);
    r.header.stamp = last_stamp_;
  }
  r.request_id = request.request_id;
  r.view_id = request.view_id;
  r.status = lookout_msgs::msg::LookResult::COMPLETED;
  result_pub_->publish(std::move(r));
  ++answered_;
  nanoseconds_ +=
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - t0)
          .count();
}

}  // namespace lookout::bench

LOOKOUT_REGISTER_COMPONENT(lookout::bench::InstantVision, "lookout::bench::InstantVision",
                           "a vision stand-in that answers each look at once, nothing found")
