// Seconds (robot or wall time, as a double) to and from builtin_interfaces Time and Duration.
#pragma once

#include <cmath>
#include <cstdint>

#include "msg/builtin_interfaces.hpp"

namespace lookout::runtime {

// Rounded to the nanosecond; non-positive (or NaN) seconds give zero.
template <class Stamp = builtin_interfaces::msg::Time>
Stamp to_stamp(double seconds) {
  Stamp t;
  if (!(seconds > 0)) return t;
  double whole = std::floor(seconds);
  auto nanos = static_cast<int64_t>(std::llround((seconds - whole) * 1e9));
  if (nanos >= 1000000000) {
    whole += 1;
    nanos -= 1000000000;
  }
  t.sec = static_cast<int32_t>(whole);
  t.nanosec = static_cast<uint32_t>(nanos);
  return t;
}

template <class Stamp>
double to_seconds(const Stamp& stamp) {
  return stamp.sec + stamp.nanosec * 1e-9;
}

}  // namespace lookout::runtime
