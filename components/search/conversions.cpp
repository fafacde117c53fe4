#include "components/search/conversions.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace lookout::search {

planning::OccupancyGrid to_planning_grid(const nav_msgs::msg::OccupancyGrid& m, double cell_size) {
  const auto& info = m.info;
  const double res = info.resolution;
  const auto& q = info.origin.orientation;
  if (!(std::isfinite(res) && res > 0.0) || info.width == 0 || info.height == 0) {
    throw std::invalid_argument("/map: empty, or its resolution is not positive");
  }
  if (m.data.size() != static_cast<std::size_t>(info.width) * info.height) {
    throw std::invalid_argument("/map: " + std::to_string(m.data.size()) + " cells for " +
                                std::to_string(info.width) + " x " + std::to_string(info.height));
  }
  if (std::abs(q.x) > 1e-6 || std::abs(q.y) > 1e-6 || std::abs(q.z) > 1e-6) {
    throw std::invalid_argument("/map: a rotated origin is not supported");
  }
  const Eigen::Vector2d origin(info.origin.position.x, info.origin.position.y);
  planning::BoundingBox box{origin, origin + Eigen::Vector2d(info.width * res, info.height * res)};
  planning::OccupancyGrid grid(box, cell_size, planning::CellState::kUnknown);
  for (uint32_t j = 0; j < info.height; ++j) {
    for (uint32_t i = 0; i < info.width; ++i) {
      const int8_t v = m.data[static_cast<std::size_t>(j) * info.width + i];
      if (v < 0) continue;
      const auto c = grid.cell_at(origin + Eigen::Vector2d((i + 0.5) * res, (j + 0.5) * res));
      if (!c) continue;
      if (v >= 50) {
        grid.set_state(*c, planning::CellState::kOccupied);
      } else if (grid.state(*c) == planning::CellState::kUnknown) {
        grid.set_state(*c, planning::CellState::kFree);
      }
    }
  }
  return grid;
}

planning::NavigationGraph to_planning_graph(const lookout_msgs::msg::NavGraph& g) {
  planning::NavigationGraph graph;
  for (const auto& n : g.nodes) graph.nodes.push_back({n.id, n.x, n.y, n.is_door});
  for (const auto& e : g.edges) graph.edges.push_back({e.source, e.target});
  return graph;
}

}  // namespace lookout::search
