#include "planning/grid_planner.hpp"

#include <cmath>
#include <deque>
#include <memory>
#include <numeric>
#include <optional>
#include <set>
#include <stdexcept>

namespace lookout::planning {
namespace {

// The grid planner's visibility (2.1.2, 2.1.5): a cell is seen in a pan direction when its centre
// is in the 1x camera's horizontal field of view at a distance the object admits; the cells of a
// view nearer than tilt_distance also get tilt views, from their mean distance.
class GridSight final : public RoomSight {
 public:
  GridSight(const std::vector<Eigen::Vector2d>& node_positions, std::vector<std::size_t> cells,
            std::vector<Eigen::Vector2d> centres, const std::vector<ObjectConstraints>& objects,
            const PlannerOptions& options, double area)
      : node_positions_(node_positions),
        cells_(std::move(cells)),
        centres_(std::move(centres)),
        objects_(objects),
        options_(options),
        area_(area) {}

  std::size_t cells() const override { return centres_.size(); }
  std::size_t cell_id(std::size_t c) const override { return cells_[c]; }
  double area() const override { return area_; }

  void seen_in(std::size_t node, std::size_t object, std::size_t c, std::vector<int>& directions,
               std::optional<double>& bearing) const override {
    const Eigen::Vector2d d = centres_[c] - node_positions_[node];
    const double dist = d.norm();
    if (dist == 0.0 || !objects_[object].admits(dist)) return;
    bearing = std::atan2(d.y(), d.x());
    const int n_dir = options_.pan_directions;
    for (int dir = 0; dir < n_dir; ++dir) {
      if (std::abs(wrap_angle(*bearing - candidate_pan(dir, n_dir))) <=
          options_.horizontal_fov / 2.0 + 1e-12)
        directions.push_back(dir);
    }
  }

  // The cell's far corner: an object anywhere in the cell is at most that far.
  double reach(std::size_t node, std::size_t /*object*/, std::size_t c) const override {
    return (centres_[c] - node_positions_[node]).norm() + options_.cell_size * std::sqrt(0.5);
  }

  std::vector<Shot> shots(std::size_t node, double /*pan*/,
                          const std::vector<ObjectCellPair>& pairs) const override {
    const Eigen::Vector2d origin = node_positions_[node];
    Shot level;
    Shot near{0.0, true, {}};
    std::set<std::size_t> near_cells;
    for (std::size_t q = 0; q < pairs.size(); ++q) {
      level.pairs.push_back(q);
      if ((centres_[pairs[q].cell] - origin).norm() < options_.tilt_distance) {
        near.pairs.push_back(q);
        near_cells.insert(pairs[q].cell);
      }
    }
    std::vector<Shot> out{level};
    if (near_cells.empty()) return out;
    double sum = 0.0;
    for (std::size_t c : near_cells) sum += (centres_[c] - origin).norm();
    for (double tilt : select_tilts(sum / static_cast<double>(near_cells.size()), options_)) {
      near.tilt = tilt;
      out.push_back(near);
    }
    return out;
  }

 private:
  const std::vector<Eigen::Vector2d>& node_positions_;  // per GraphIndex position
  std::vector<std::size_t> cells_;                      // room cell -> grid cell
  std::vector<Eigen::Vector2d> centres_;                // per room cell
  const std::vector<ObjectConstraints>& objects_;
  const PlannerOptions& options_;
  double area_;
};

}  // namespace

CandidateViews candidate_views(const std::vector<Eigen::Vector2d>& node_positions,
                               const std::vector<std::size_t>& nodes,
                               const std::vector<Eigen::Vector2d>& cell_centres,
                               const std::vector<ObjectConstraints>& objects,
                               const PlannerOptions& options) {
  std::vector<std::size_t> cells(cell_centres.size());
  std::iota(cells.begin(), cells.end(), std::size_t{0});
  const GridSight sight(node_positions, std::move(cells), cell_centres, objects, options, 0.0);
  return offer_views(nodes, objects.size(), sight, options);
}

std::vector<std::size_t> target_cells(const OccupancyGrid& grid,
                                      const std::vector<int>& room_of_cell, const GraphIndex& graph,
                                      const Room& room, const PlannerOptions& options,
                                      double* area) {
  // Flood the room's free space from its nodes, staying inside the room's cells.
  std::vector<bool> reached(grid.size(), false);
  std::deque<std::size_t> queue;
  for (std::size_t n : room.nodes) {
    auto c = grid.cell_at(graph.node(n).position());
    if (c && !reached[*c] && grid.state(*c) == CellState::kFree && room_of_cell[*c] == room.id) {
      reached[*c] = true;
      queue.push_back(*c);
    }
  }
  std::vector<std::size_t> free_cells;
  std::set<std::size_t> boundary;
  while (!queue.empty()) {
    const std::size_t c = queue.front();
    queue.pop_front();
    free_cells.push_back(c);
    const int i = grid.column(c), j = grid.row(c);
    const int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
    for (int k = 0; k < 4; ++k) {
      if (!grid.in_bounds(i + di[k], j + dj[k])) continue;
      const std::size_t nb = grid.index(i + di[k], j + dj[k]);
      if (reached[nb] || room_of_cell[nb] != room.id) continue;
      if (grid.state(nb) != CellState::kFree) continue;
      reached[nb] = true;
      queue.push_back(nb);
    }
    // Walls bounding the free space, corners included (8-neighbourhood).
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (!grid.in_bounds(i + dx, j + dy)) continue;
        const std::size_t nb = grid.index(i + dx, j + dy);
        if (grid.occupied(nb) && room_of_cell[nb] == room.id) boundary.insert(nb);
      }
    }
  }
  const double cell_area = grid.resolution() * grid.resolution();
  if (area) *area = (static_cast<double>(free_cells.size()) + 0.5 * boundary.size()) * cell_area;
  std::vector<std::size_t> out;
  for (std::size_t c = 0; c < grid.size(); ++c) {
    if (room_of_cell[c] != room.id) continue;
    if (grid.occupied(c) || (options.cover_free_cells && reached[c])) out.push_back(c);
  }
  return out;
}

GridPlan plan_views(const PlanningProblem& problem, const PlannerOptions& options,
                    const SetCoverSolver& solver) {
  GridPlan out;
  const PlanSetup setup = begin_cover_plan(problem, options, out);
  if (problem.grid) {
    out.grid = *problem.grid;
  } else {
    if (problem.map.segments.empty())
      throw std::invalid_argument("planning problem: line map has no segments and no grid given");
    out.grid = rasterize(problem.map, options.cell_size);
  }
  out.room_of_cell = assign_cells(out.grid, setup.graph, out.rooms);
  std::vector<Eigen::Vector2d> node_positions;
  for (std::size_t n = 0; n < setup.graph.size(); ++n)
    node_positions.push_back(setup.graph.node(n).position());
  out.plan = plan_rooms(setup, problem.objects, options, solver, [&](const Room& room) {
    double area = 0.0;
    std::vector<std::size_t> cells =
        target_cells(out.grid, out.room_of_cell, setup.graph, room, options, &area);
    std::vector<Eigen::Vector2d> centres;
    for (std::size_t c : cells) centres.push_back(out.grid.centre(c));
    return std::make_unique<GridSight>(node_positions, std::move(cells), std::move(centres),
                                       out.constraints, options, area);
  });
  return out;
}

}  // namespace lookout::planning
