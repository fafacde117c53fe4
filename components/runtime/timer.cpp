#include "components/runtime/timer.hpp"

#include <stdexcept>

namespace lookout::runtime {

Timer::Timer(Clock::duration period, std::function<void()> callback)
    : period_(period), callback_(std::move(callback)), next_(Clock::now() + period) {
  if (period <= Clock::duration::zero()) throw std::invalid_argument("timer period must be > 0");
}

bool Timer::ready(Clock::time_point now) {
  std::lock_guard lock(mutex_);
  return !cancelled_ && now >= next_;
}

void Timer::execute() {
  {
    std::lock_guard lock(mutex_);
    if (cancelled_) return;
    const auto now = Clock::now();
    next_ += period_;
    // Falling behind by a whole period: skip the missed ticks rather than bursting.
    if (next_ <= now) next_ = now + period_;
  }
  callback_();
}

std::optional<Clock::time_point> Timer::deadline() const {
  std::lock_guard lock(mutex_);
  if (cancelled_) return std::nullopt;
  return next_;
}

void Timer::cancel() {
  std::lock_guard lock(mutex_);
  cancelled_ = true;
}

void Timer::reset() {
  {
    std::lock_guard lock(mutex_);
    cancelled_ = false;
    next_ = Clock::now() + period_;
  }
  if (wake) wake();
}

bool Timer::cancelled() const {
  std::lock_guard lock(mutex_);
  return cancelled_;
}

}  // namespace lookout::runtime
