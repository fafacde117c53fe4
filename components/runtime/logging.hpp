// Logging: spdlog, one named logger per component, all writing to one console sink.
#pragma once

#include <spdlog/spdlog.h>

#include <memory>
#include <string>

namespace lookout::runtime {

// A logger named `name` (e.g. "camera") writing to the process's console sink.
std::shared_ptr<spdlog::logger> make_logger(const std::string& name,
                                            spdlog::level::level_enum level = spdlog::level::info);

// "trace", "debug", "info", "warn", "error", "critical", "off"; throws std::invalid_argument.
spdlog::level::level_enum parse_log_level(const std::string& level);

// Logs at most once per period; counts what it suppressed and says how many in the next line.
class RateLimitedLog {
 public:
  explicit RateLimitedLog(double period_seconds = 1.0) : period_(period_seconds) {}
  template <class... Args>
  void warn(spdlog::logger& log, spdlog::format_string_t<Args...> fmt, Args&&... args) {
    if (!should_log()) return;
    log.warn(fmt, std::forward<Args>(args)...);
    if (suppressed_ > 0) log.warn("({} similar messages suppressed)", suppressed_);
    suppressed_ = 0;
  }
  uint64_t total() const { return total_; }

 private:
  bool should_log();
  double period_;
  double last_ = -1e300;
  uint64_t suppressed_ = 0;
  uint64_t total_ = 0;
};

}  // namespace lookout::runtime
