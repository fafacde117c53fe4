// Small hand-checkable maps shared by the planning tests.
#pragma once

#include <initializer_list>
#include <utility>

#include "planning/grid_planner.hpp"

namespace lookout::planning::testing {

// Closed polygon of walls through the given corners.
inline LineMap polygon(std::initializer_list<std::pair<double, double>> corners) {
  LineMap map;
  std::vector<Eigen::Vector2d> pts;
  for (auto [x, y] : corners) pts.emplace_back(x, y);
  for (std::size_t i = 0; i < pts.size(); ++i)
    map.segments.push_back({pts[i], pts[(i + 1) % pts.size()]});
  return map;
}

// An object whose planning interval is exactly [lo, hi] metres.
inline ObjectModel object_in(const std::string& name, double lo, double hi) {
  ObjectModel o;
  o.name = name;
  o.width = 0.2;
  o.height = 0.2;
  o.detection_min = lo;
  o.recognition_min = lo;
  o.detection_max = hi;
  o.recognition_max = hi;
  return o;
}

inline NavigationNode node(int id, double x, double y, bool door = false) {
  return NavigationNode{id, x, y, door};
}

}  // namespace lookout::planning::testing
