#include "planning/grid_planner.hpp"

#include <deque>
#include <set>
#include <stdexcept>
#include <utility>

namespace lookout::planning {
namespace {

// The grid's visibility model in one room (2.1.2, 2.1.5): a pair for every object and target
// cell, seen from a node when the cell centre is inside the field of view at a distance the
// object admits (occupied cells do not block the view: they come from a laser below the camera,
// 2.1.1); tilt views from the mean distance of the cells nearer than tilt_distance.
class GridCoverage final : public CoverageModel {
 public:
  GridCoverage(const OccupancyGrid& grid, std::vector<std::size_t> cells,
               const std::vector<Eigen::Vector2d>& node_positions, const Room& room,
               const std::vector<ObjectConstraints>& objects, const PlannerOptions& options)
      : grid_(grid),
        cells_(std::move(cells)),
        node_positions_(node_positions),
        room_(room),
        objects_(objects),
        options_(options) {
    for (std::size_t c : cells_) centres_.push_back(grid_.centre(c));
  }

  std::size_t pair_count() const override { return objects_.size() * cells_.size(); }

  ObjectCellPair pair(std::uint32_t id) const override {
    return {static_cast<int>(id / cells_.size()), cells_[id % cells_.size()]};
  }

  void seen_from(std::size_t k, SeenPairs& per_direction) const override {
    seen_in_plane(node_positions_[room_.nodes[k]], centres_, objects_, options_, per_direction);
  }

  std::vector<View> tilt_views(std::size_t node, double,
                               const std::vector<std::uint32_t>& pairs) const override {
    const Eigen::Vector2d origin = node_positions_[node];
    View base, near;
    near.tilt_view = true;
    std::set<std::size_t> near_cells;
    for (std::uint32_t id : pairs) {
      const ObjectCellPair p = pair(id);
      base.pairs.push_back(p);
      if ((grid_.centre(p.cell) - origin).norm() < options_.tilt_distance) {
        near.pairs.push_back(p);
        near_cells.insert(p.cell);
      }
    }
    std::vector<View> out{std::move(base)};
    if (near_cells.empty()) return out;
    double sum = 0.0;
    for (std::size_t c : near_cells) sum += (grid_.centre(c) - origin).norm();
    for (double tilt : select_tilts(sum / static_cast<double>(near_cells.size()), options_)) {
      near.tilt = tilt;
      out.push_back(near);
    }
    return out;
  }

 private:
  const OccupancyGrid& grid_;
  std::vector<std::size_t> cells_;
  std::vector<Eigen::Vector2d> centres_;
  const std::vector<Eigen::Vector2d>& node_positions_;
  const Room& room_;
  const std::vector<ObjectConstraints>& objects_;
  const PlannerOptions& options_;
};

}  // namespace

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
  const SearchRooms search = begin_cover_plan(problem, options, out);
  const GraphIndex& graph = search.graph;
  if (problem.grid) {
    out.grid = *problem.grid;
  } else {
    if (problem.map.segments.empty())
      throw std::invalid_argument("planning problem: line map has no segments and no grid given");
    out.grid = rasterize(problem.map, options.cell_size);
  }
  out.room_of_cell = assign_cells(out.grid, graph, out.rooms);
  std::vector<Eigen::Vector2d> node_positions;
  for (std::size_t n = 0; n < graph.size(); ++n) node_positions.push_back(graph.node(n).position());
  out.plan = plan_rooms(search, problem.objects, [&](const Room& room, RoomStats& st) {
    const GridCoverage model(
        out.grid, target_cells(out.grid, out.room_of_cell, graph, room, options, &st.area),
        node_positions, room, out.constraints, options);
    return cover_room(room, graph, model, options, solver, st);
  });
  return out;
}

}  // namespace lookout::planning
