// InstantVision: a stand-in for the vision component that answers each look request at once,
// COMPLETED with nothing found and no image taken, so a search driven through it measures
// Lookout's own overhead (planner, search manager, base), not the modeled robot's vision.
//
//   subscribes  vision/look     lookout_msgs/LookRequest  default
//               base/state      lookout_msgs/BaseState    default (the modeled clock: the result
//                                                         is stamped with the base's last stamp)
//   publishes   vision/result   lookout_msgs/LookResult   default
#pragma once

#include <atomic>
#include <chrono>
#include <mutex>

#include "components/runtime/node.hpp"
#include "msg/lookout_msgs.hpp"

namespace lookout::bench {

class InstantVision : public runtime::Node {
 public:
  explicit InstantVision(const runtime::NodeOptions& options);
  // Requests answered, and the wall time spent answering them (the whole callback).
  std::uint64_t answered() const { return answered_; }
  double seconds_in_vision() const { return nanoseconds_ * 1e-9; }

 private:
  void on_look(const lookout_msgs::msg::LookRequest& request);

  std::shared_ptr<runtime::Publisher<lookout_msgs::msg::LookResult>> result_pub_;
  std::shared_ptr<runtime::Subscription<lookout_msgs::msg::LookRequest>> look_sub_;
  std::shared_ptr<runtime::Subscription<lookout_msgs::msg::BaseState>> base_sub_;
  std::mutex mutex_;
  builtin_interfaces::msg::Time last_stamp_{};
  std::atomic<std::uint64_t> answered_{0};
  std::atomic<std::int64_t> nanoseconds_{0};
};

}  // namespace lookout::bench
