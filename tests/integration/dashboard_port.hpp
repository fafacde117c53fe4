// The port a lookout_dashboard child reports once it listens (it prints "serving
// http://127.0.0.1:PORT" on stderr); nothing when it ends or 20 s pass first.
#pragma once

#include <chrono>
#include <optional>
#include <string>

#include "tests/integration/child_process.hpp"

namespace lookout::testing {

inline std::optional<int> wait_for_dashboard_port(ChildProcess& p) {
  const std::string marker = "serving http://127.0.0.1:";
  for (int i = 0; i < 400 && !p.wait(std::chrono::milliseconds(50)); ++i) {
    const std::string err = p.err();
    if (const auto at = err.find(marker); at != std::string::npos) {
      return std::stoi(err.substr(at + marker.size()));
    }
  }
  return std::nullopt;
}

}  // namespace lookout::testing
