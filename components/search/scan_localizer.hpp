// Where the robot stops to look, its pose estimate (a real AMCL's: about 5 cm and 2 degrees) is
// refined once by matching a laser scan taken at rest against /map (localization/); the search
// manager places what vision found from the refined pose. No map, no scan at rest, or a scan
// that does not pin the pose down: the estimate stands, and the log says why.
#pragma once

#include <map>
#include <optional>
#include <string>

#include "localization/scan_matcher.hpp"
#include "msg/geometry_msgs.hpp"
#include "msg/nav_msgs.hpp"
#include "msg/sensor_msgs.hpp"

namespace lookout::search {

class ScanLocalizer {
 public:
  ScanLocalizer(localization::ScanMatchOptions options, double laser_mount_forward);

  // Throws std::invalid_argument naming what is wrong with the map; the old one is kept.
  void set_map(const nav_msgs::msg::OccupancyGrid& map);
  // Scans are kept while they are newer than the one held.
  void add_scan(const sensor_msgs::msg::LaserScan& scan);

  // The pose the robot had while at rest since `rest_since` (robot time, seconds), refined from
  // the newest scan of that rest; matched once per rest.
  localization::ScanMatch refine(const geometry_msgs::msg::Pose2D& estimate, double rest_since);

 private:
  localization::ScanMatchOptions options_;
  double mount_forward_ = 0.0;
  std::optional<localization::LikelihoodField> field_;
  std::optional<localization::Scan> scan_;
  double scan_time_ = -1.0;
  std::optional<std::pair<double, localization::ScanMatch>> last_;  // rest it is for, and match
};

}  // namespace lookout::search
