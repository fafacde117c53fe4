// A periodic timer run by the executor on the steady clock.
#pragma once

#include <functional>
#include <mutex>

#include "components/runtime/executable.hpp"

namespace lookout::runtime {

class Timer : public Executable {
 public:
  Timer(Clock::duration period, std::function<void()> callback);
  bool ready(Clock::time_point now) override;
  void execute() override;
  std::optional<Clock::time_point> deadline() const override;
  void cancel();
  // Restarts the period from now.
  void reset();
  bool cancelled() const;
  Clock::duration period() const { return period_; }

 private:
  Clock::duration period_;
  std::function<void()> callback_;
  mutable std::mutex mutex_;
  Clock::time_point next_;
  bool cancelled_ = false;
};

}  // namespace lookout::runtime
