#include "drivers/ptz_visca/head_options.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "drivers/ptz_visca/visca.hpp"

namespace lookout::visca {
namespace {

template <typename T>
void require(bool ok, const std::string& key, T value, const char* rule) {
  if (ok) return;
  std::ostringstream s;
  s << "ptz_visca option " << key << " = " << value << ": " << rule;
  throw std::invalid_argument(s.str());
}

bool finite(double v) {
  return std::isfinite(v);
}

// Degrees to units on one axis: the nearest unit, clamped to the units nearest the limits (a
// limit need not be a whole number of units: the EVI-D70's own +170 degrees is 08DBh, 170.025),
// then VISCA's sign.
std::int16_t to_units(double deg, double min_deg, double max_deg, double per_unit, bool invert) {
  const double units = std::clamp(std::round(deg / per_unit), std::round(min_deg / per_unit),
                                  std::round(max_deg / per_unit));
  return static_cast<std::int16_t>(invert ? -units : units);
}

}  // namespace

double ViscaHeadOptions::max_zoom() const {
  return zoom_table.empty() ? 1.0 : zoom_table.back().magnification;
}

void ViscaHeadOptions::validate() const {
  require(address >= 1 && address <= 7, "address", address, "must be in 1..7");
  require(finite(pan_deg_per_unit) && pan_deg_per_unit > 0.0 && pan_deg_per_unit <= 1.0,
          "pan_deg_per_unit", pan_deg_per_unit, "must be in (0, 1] degrees");
  require(finite(tilt_deg_per_unit) && tilt_deg_per_unit > 0.0 && tilt_deg_per_unit <= 1.0,
          "tilt_deg_per_unit", tilt_deg_per_unit, "must be in (0, 1] degrees");
  require(finite(pan_min_deg) && pan_min_deg >= -180.0 && pan_min_deg < pan_max_deg, "pan_min_deg",
          pan_min_deg, "must be in [-180, pan_max_deg)");
  require(finite(pan_max_deg) && pan_max_deg > pan_min_deg && pan_max_deg <= 180.0, "pan_max_deg",
          pan_max_deg, "must be in (pan_min_deg, 180]");
  require(finite(tilt_min_deg) && tilt_min_deg >= -90.0 && tilt_min_deg < tilt_max_deg,
          "tilt_min_deg", tilt_min_deg, "must be in [-90, tilt_max_deg)");
  require(finite(tilt_max_deg) && tilt_max_deg > tilt_min_deg && tilt_max_deg <= 90.0,
          "tilt_max_deg", tilt_max_deg, "must be in (tilt_min_deg, 90]");
  // The limits must be positions a signed 16-bit value can carry.
  const double pan_reach = std::max(-pan_min_deg, pan_max_deg) / pan_deg_per_unit;
  require(pan_reach <= 32767.0, "pan_deg_per_unit", pan_deg_per_unit,
          "too small: the pan limits pass +-32767 units");
  const double tilt_reach = std::max(-tilt_min_deg, tilt_max_deg) / tilt_deg_per_unit;
  require(tilt_reach <= 32767.0, "tilt_deg_per_unit", tilt_deg_per_unit,
          "too small: the tilt limits pass +-32767 units");
  require(pan_speed >= 1 && pan_speed <= kMaxPanSpeed, "pan_speed", pan_speed,
          "must be in 1..24 (0x01..0x18)");
  require(tilt_speed >= 1 && tilt_speed <= kMaxTiltSpeed, "tilt_speed", tilt_speed,
          "must be in 1..23 (0x01..0x17)");
  require(zoom_table.size() >= 2, "zoom_table", zoom_table.size(),
          "needs at least 2 entries (the wide and tele ends)");
  require(zoom_table.front().position == 0x0000, "zoom_table[0].position",
          zoom_table.front().position, "must be 0 (0x0000, the wide end)");
  require(zoom_table.front().magnification == 1.0, "zoom_table[0].magnification",
          zoom_table.front().magnification, "must be 1 (the wide end)");
  for (std::size_t i = 1; i < zoom_table.size(); ++i) {
    const std::string entry = "zoom_table[" + std::to_string(i) + "]";
    require(zoom_table[i].position > zoom_table[i - 1].position && zoom_table[i].position <= 0x4000,
            entry + ".position", zoom_table[i].position,
            "must be above the entry before and at most 16384 (0x4000, the optical tele end)");
    require(finite(zoom_table[i].magnification) &&
                zoom_table[i].magnification > zoom_table[i - 1].magnification,
            entry + ".magnification", zoom_table[i].magnification,
            "must be above the entry before");
  }
}

std::int16_t pan_units(const ViscaHeadOptions& o, double pan_deg) {
  return to_units(pan_deg, o.pan_min_deg, o.pan_max_deg, o.pan_deg_per_unit, o.invert_pan);
}

std::int16_t tilt_units(const ViscaHeadOptions& o, double tilt_deg) {
  return to_units(tilt_deg, o.tilt_min_deg, o.tilt_max_deg, o.tilt_deg_per_unit, o.invert_tilt);
}

double pan_degrees(const ViscaHeadOptions& o, std::int16_t units) {
  return units * o.pan_deg_per_unit * (o.invert_pan ? -1.0 : 1.0);
}

double tilt_degrees(const ViscaHeadOptions& o, std::int16_t units) {
  return units * o.tilt_deg_per_unit * (o.invert_tilt ? -1.0 : 1.0);
}

std::uint16_t zoom_position(const ViscaHeadOptions& o, double magnification) {
  const auto& t = o.zoom_table;
  if (!(magnification > t.front().magnification)) return t.front().position;  // NaN: wide
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (magnification <= t[i].magnification) {
      const double f =
          (magnification - t[i - 1].magnification) / (t[i].magnification - t[i - 1].magnification);
      return static_cast<std::uint16_t>(
          std::lround(t[i - 1].position + f * (t[i].position - t[i - 1].position)));
    }
  }
  return t.back().position;
}

double zoom_magnification(const ViscaHeadOptions& o, std::uint16_t position) {
  const auto& t = o.zoom_table;
  if (position <= t.front().position) return t.front().magnification;
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (position <= t[i].position) {
      const double f =
          static_cast<double>(position - t[i - 1].position) / (t[i].position - t[i - 1].position);
      return t[i - 1].magnification + f * (t[i].magnification - t[i - 1].magnification);
    }
  }
  return t.back().magnification;
}

}  // namespace lookout::visca
