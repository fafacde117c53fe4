#include "drivers/sim/options.hpp"

#include <cmath>
#include <sstream>

namespace lookout::sim {
namespace {

// Checks lo <= value <= hi (and finiteness); the message states the allowed range.
std::optional<OptionError> check_range(const char* key, double value, double lo, double hi) {
  if (std::isfinite(value) && value >= lo && value <= hi) return std::nullopt;
  std::ostringstream out;
  out << "value " << value << " is out of range [" << lo << ", " << hi << "]";
  return OptionError{key, out.str()};
}

std::optional<OptionError> first_error(std::initializer_list<std::optional<OptionError>> checks) {
  for (const auto& c : checks) {
    if (c) return c;
  }
  return std::nullopt;
}

}  // namespace

std::optional<OptionError> CameraOptions::validate() const {
  return first_error({check_range("width", width, 8, 4096), check_range("height", height, 8, 4096),
                      check_range("hfov_deg", hfov_deg, 1.0, 170.0),
                      check_range("mount_height", mount_height, 0.05, 3.0),
                      check_range("mount_forward", mount_forward, -1.0, 1.0),
                      check_range("noise_sigma", noise_sigma, 0.0, 50.0),
                      check_range("blur_sigma", blur_sigma, 0.0, 5.0),
                      check_range("lighting_variation", lighting_variation, 0.0, 0.5)});
}

std::optional<OptionError> PtzOptions::validate() const {
  auto e = first_error({check_range("pan_min_deg", pan_min_deg, -180.0, 0.0),
                        check_range("pan_max_deg", pan_max_deg, 0.0, 180.0),
                        check_range("tilt_min_deg", tilt_min_deg, -90.0, 0.0),
                        check_range("tilt_max_deg", tilt_max_deg, 0.0, 90.0),
                        check_range("zoom_min", zoom_min, 1.0, 100.0),
                        check_range("zoom_max", zoom_max, 1.0, 100.0),
                        check_range("pan_speed_deg_s", pan_speed_deg_s, 1.0, 1000.0),
                        check_range("tilt_speed_deg_s", tilt_speed_deg_s, 1.0, 1000.0),
                        check_range("zoom_full_range_s", zoom_full_range_s, 0.01, 60.0)});
  if (e) return e;
  if (zoom_max < zoom_min) {
    return OptionError{"zoom_max", "must be at least zoom_min (" + std::to_string(zoom_min) + ")"};
  }
  return std::nullopt;
}

std::optional<OptionError> LaserOptions::validate() const {
  auto e = first_error({check_range("fov_deg", fov_deg, 1.0, 360.0),
                        check_range("beams", beams, 2, 10000),
                        check_range("mount_height", mount_height, 0.01, 3.0),
                        check_range("mount_forward", mount_forward, -1.0, 1.0),
                        check_range("range_min", range_min, 0.0, 10.0),
                        check_range("range_max", range_max, 0.1, 100.0),
                        check_range("noise_sigma", noise_sigma, 0.0, 1.0)});
  if (e) return e;
  if (range_max <= range_min) {
    return OptionError{"range_max", "must exceed range_min (" + std::to_string(range_min) + ")"};
  }
  return std::nullopt;
}

std::optional<OptionError> BaseOptions::validate() const {
  return check_range("speed", speed, 0.01, 5.0);
}

std::optional<OptionError> ReservationOptions::validate() const {
  if (auto e = first_error({check_range("reservation_timeout", timeout, 0.1, 600.0),
                            check_range("reservation_period", period, 0.01, 60.0),
                            check_range("reservation_settle", settle, 0.0, 10.0)})) {
    return e;
  }
  if (period >= timeout) {
    return OptionError{"reservation_period",
                       "must be shorter than reservation_timeout (" + std::to_string(timeout) +
                           " s), or a live robot would be taken for a silent one"};
  }
  return std::nullopt;
}

}  // namespace lookout::sim
