#include "components/search/scan_localizer.hpp"

#include "components/runtime/time.hpp"
#include "components/search/conversions.hpp"

namespace lookout::search {

ScanLocalizer::ScanLocalizer(localization::ScanMatchOptions options, double laser_mount_forward)
    : options_(options), mount_forward_(laser_mount_forward) {
  options_.validate();
}

void ScanLocalizer::set_map(const nav_msgs::msg::OccupancyGrid& map) {
  field_.emplace(to_occupied_cells(map));
  last_.reset();
}

void ScanLocalizer::add_scan(const sensor_msgs::msg::LaserScan& msg) {
  const double t = runtime::to_seconds(msg.header.stamp);
  if (t < scan_time_) return;
  localization::Scan s;
  s.angle_min = msg.angle_min;
  s.angle_increment = msg.angle_increment;
  s.range_min = msg.range_min;
  s.range_max = msg.range_max;
  s.mount_forward = mount_forward_;
  s.ranges = msg.ranges;
  scan_ = std::move(s);
  scan_time_ = t;
}

localization::ScanMatch ScanLocalizer::refine(const geometry_msgs::msg::Pose2D& estimate,
                                              double rest_since) {
  if (last_ && last_->first == rest_since) return last_->second;
  const localization::Pose2D guess{estimate.x, estimate.y, estimate.theta};
  if (!field_ || !scan_ || scan_time_ < rest_since) {
    // Not kept: a map or a scan may still come during this rest.
    localization::ScanMatch none;
    none.pose = guess;
    none.reason = !field_ ? "no map" : "no laser scan taken since the robot stopped";
    return none;
  }
  last_.emplace(rest_since, localization::match_scan(*field_, *scan_, guess, options_));
  return last_->second;
}

}  // namespace lookout::search
