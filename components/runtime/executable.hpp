// What an executor runs: subscriptions and timers. An executable is run by one thread at a
// time (busy), tells whether it has work (ready), and may carry a DDS condition to wait on.
#pragma once

#include <dds/dds.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <optional>

namespace lookout::runtime {

using Clock = std::chrono::steady_clock;

class Executable {
 public:
  virtual ~Executable() = default;
  virtual bool ready(Clock::time_point now) = 0;
  // Runs one unit of work: one message, or one timer tick.
  virtual void execute() = 0;
  // A DDS read condition that triggers when remote data arrives; 0 if none.
  virtual dds_entity_t condition() const { return 0; }
  // The next time this wants to run without being woken (timers).
  virtual std::optional<Clock::time_point> deadline() const { return std::nullopt; }

  std::atomic<bool> busy{false};
  // Set by the owning node: wakes whichever executor waits for this node.
  std::function<void()> wake;
};

}  // namespace lookout::runtime
