#include "components/runtime/logging.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

#include <chrono>
#include <stdexcept>

namespace lookout::runtime {
namespace {

std::shared_ptr<spdlog::sinks::sink> console_sink() {
  static auto sink = [] {
    auto s = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
    s->set_pattern("[%H:%M:%S.%e] [%^%l%$] [%n] %v");
    return s;
  }();
  return sink;
}

}  // namespace

std::shared_ptr<spdlog::logger> make_logger(const std::string& name,
                                            spdlog::level::level_enum level) {
  auto logger = std::make_shared<spdlog::logger>(name, console_sink());
  logger->set_level(level);
  logger->flush_on(spdlog::level::warn);
  return logger;
}

spdlog::level::level_enum parse_log_level(const std::string& level) {
  for (auto l :
       {spdlog::level::trace, spdlog::level::debug, spdlog::level::info, spdlog::level::warn,
        spdlog::level::err, spdlog::level::critical, spdlog::level::off}) {
    if (level == spdlog::level::to_string_view(l) ||
        (l == spdlog::level::warn && level == "warn") ||
        (l == spdlog::level::err && level == "error")) {
      return l;
    }
  }
  throw std::invalid_argument("unknown log level '" + level +
                              "' (trace, debug, info, warn, error, critical, off)");
}

bool RateLimitedLog::should_log() {
  ++total_;
  const double now =
      std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  if (now - last_ < period_) {
    ++suppressed_;
    return false;
  }
  last_ = now;
  return true;
}

}  // namespace lookout::runtime
