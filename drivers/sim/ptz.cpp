#include "drivers/sim/ptz.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace lookout::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double approach(double from, double to, double max_step) {
  const double d = to - from;
  return std::abs(d) <= max_step ? to : from + std::copysign(max_step, d);
}

}  // namespace

PtzModel::PtzModel(PtzOptions options) : options_(std::move(options)) {
  if (auto err = options_.validate()) {
    throw std::invalid_argument("ptz option " + err->key + ": " + err->message);
  }
  current_.zoom = target_.zoom = options_.zoom_min;
}

bool PtzModel::command(const PtzPose& t) {
  auto check = [&](const char* what, double v, double lo, double hi, double scale,
                   const char* unit) {
    if (std::isfinite(v) && v >= lo * scale - 1e-9 && v <= hi * scale + 1e-9) return true;
    std::ostringstream out;
    out << what << " " << v / scale << unit << " is out of range [" << lo << ", " << hi << "]"
        << unit;
    error_ = out.str();
    return false;
  };
  if (!check("pan", t.pan, options_.pan_min_deg, options_.pan_max_deg, kDeg, " deg") ||
      !check("tilt", t.tilt, options_.tilt_min_deg, options_.tilt_max_deg, kDeg, " deg") ||
      !check("zoom", t.zoom, options_.zoom_min, options_.zoom_max, 1.0, "x")) {
    return false;
  }
  error_.clear();
  target_ = t;
  return true;
}

double PtzModel::time_to_settle() const {
  const double zoom_rate = (options_.zoom_max - options_.zoom_min) / options_.zoom_full_range_s;
  double t = std::abs(target_.pan - current_.pan) / (options_.pan_speed_deg_s * kDeg);
  t = std::max(t, std::abs(target_.tilt - current_.tilt) / (options_.tilt_speed_deg_s * kDeg));
  if (zoom_rate > 0) t = std::max(t, std::abs(target_.zoom - current_.zoom) / zoom_rate);
  return t;
}

bool PtzModel::settled() const {
  return current_.pan == target_.pan && current_.tilt == target_.tilt &&
         current_.zoom == target_.zoom;
}

void PtzModel::advance(double dt) {
  if (!(dt >= 0)) throw std::invalid_argument("PtzModel::advance: dt must be non-negative");
  modeled_time_ += dt;
  const double zoom_rate = (options_.zoom_max - options_.zoom_min) / options_.zoom_full_range_s;
  current_.pan = approach(current_.pan, target_.pan, options_.pan_speed_deg_s * kDeg * dt);
  current_.tilt = approach(current_.tilt, target_.tilt, options_.tilt_speed_deg_s * kDeg * dt);
  current_.zoom =
      zoom_rate > 0 ? approach(current_.zoom, target_.zoom, zoom_rate * dt) : target_.zoom;
}

}  // namespace lookout::sim
