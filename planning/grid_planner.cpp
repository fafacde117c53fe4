#include "planning/grid_planner.hpp"

#include <algorithm>
#include <deque>
#include <set>
#include <stdexcept>

namespace lookout::planning {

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
  options.validate();
  const SearchRooms search(problem);
  const GraphIndex& graph = search.graph;
  GridPlan out;
  out.constraints = compute_constraints(problem.objects, options);
  out.rooms = search.rooms;
  if (problem.grid) {
    out.grid = *problem.grid;
  } else {
    if (problem.map.segments.empty())
      throw std::invalid_argument("planning problem: line map has no segments and no grid given");
    out.grid = rasterize(problem.map, options.cell_size);
  }
  out.room_of_cell = assign_cells(out.grid, graph, out.rooms);
  out.node_ids = search.node_ids();
  std::vector<Eigen::Vector2d> node_positions;
  for (std::size_t n = 0; n < graph.size(); ++n) node_positions.push_back(graph.node(n).position());

  const std::size_t n_obj = problem.objects.size();
  out.plan = plan_rooms(search, problem.objects, [&](const Room& room, RoomStats& st) {
    RoomPlan planned;
    const auto cells = target_cells(out.grid, out.room_of_cell, graph, room, options, &st.area);
    std::vector<Eigen::Vector2d> centres;
    for (std::size_t c : cells) centres.push_back(out.grid.centre(c));
    const CandidateViews cands =
        candidate_views(node_positions, room.nodes, centres, out.constraints, options);
    SetCoverInstance inst{n_obj * cells.size(), cands.pairs, options.views_per_pair};
    SetCoverResult cover = solver(inst);
    if (options.improve_by_swaps)
      cover = improve_by_swaps(inst, cover);
    else if (options.prune_redundant_views)
      cover = prune_redundant(inst, cover);
    st.candidate_views = static_cast<int>(cands.views.size());
    st.pairs = static_cast<int>(inst.num_elements);
    auto pair_of = [&](std::uint32_t id) {
      return ObjectCellPair{static_cast<int>(id / cells.size()), cells[id % cells.size()]};
    };
    for (std::size_t k = 0; k < cover.chosen.size(); ++k) {
      const auto& cand = cands.views[cover.chosen[k]];
      const Eigen::Vector2d origin = node_positions[cand.node];
      View base;
      base.node_id = graph.node(cand.node).id;
      base.room = room.id;
      base.pan = cand.pan;
      View near = base;
      near.tilt_view = true;
      std::set<std::size_t> near_cells;
      for (std::uint32_t id : cover.contributed[k]) {
        const ObjectCellPair p = pair_of(id);
        base.pairs.push_back(p);
        base.objects.push_back(p.object);
        if ((out.grid.centre(p.cell) - origin).norm() < options.tilt_distance) {
          near.pairs.push_back(p);
          near.objects.push_back(p.object);
          near_cells.insert(p.cell);
        }
      }
      for (View* v : {&base, &near}) {
        std::sort(v->objects.begin(), v->objects.end());
        v->objects.erase(std::unique(v->objects.begin(), v->objects.end()), v->objects.end());
      }
      auto& at_node = planned.views[cand.node];
      at_node.push_back(base);
      if (near_cells.empty()) continue;
      double sum = 0.0;
      for (std::size_t c : near_cells) sum += (out.grid.centre(c) - origin).norm();
      for (double tilt : select_tilts(sum / static_cast<double>(near_cells.size()), options)) {
        near.tilt = tilt;
        at_node.push_back(near);
        ++st.tilt_views;
      }
    }
    for (std::uint32_t id : cover.uncovered) planned.uncovered.push_back(pair_of(id));
    st.uncovered_pairs = static_cast<int>(cover.uncovered.size());
    return planned;
  });
  return out;
}

}  // namespace lookout::planning
