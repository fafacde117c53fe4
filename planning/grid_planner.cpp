#include "planning/grid_planner.hpp"

#include <algorithm>
#include <chrono>
#include <deque>
#include <map>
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
  validate(problem.graph, problem.map);
  GridPlan out;
  out.constraints = compute_constraints(problem.objects, options);
  const GraphIndex graph(problem.graph);
  out.rooms = split_rooms(graph);
  if (problem.grid) {
    out.grid = *problem.grid;
  } else {
    if (problem.map.segments.empty())
      throw std::invalid_argument("planning problem: line map has no segments and no grid given");
    out.grid = rasterize(problem.map, options.cell_size);
  }
  out.room_of_cell = assign_cells(out.grid, graph, out.rooms);
  std::vector<Eigen::Vector2d> node_positions;
  for (std::size_t n = 0; n < graph.size(); ++n) {
    node_positions.push_back(graph.node(n).position());
    out.node_ids.push_back(graph.node(n).id);
  }
  const std::size_t start = start_index(graph, problem);
  const std::vector<bool> searched = rooms_to_search(out.rooms, problem);

  const std::size_t n_rooms = out.rooms.rooms.size();
  std::vector<std::map<std::size_t, std::vector<View>>> views_by_node(n_rooms);
  std::vector<RoomStats> stats(n_rooms);
  std::vector<ObjectCellPair> uncovered;
  const std::size_t n_obj = problem.objects.size();
  for (const Room& room : out.rooms.rooms) {
    const auto t0 = std::chrono::steady_clock::now();
    RoomStats& st = stats[room.id];
    st.room = room.id;
    st.nodes = static_cast<int>(room.nodes.size());
    if (!searched[static_cast<std::size_t>(room.id)]) continue;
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
      auto& at_node = views_by_node[room.id][cand.node];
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
    for (std::uint32_t id : cover.uncovered) uncovered.push_back(pair_of(id));
    st.uncovered_pairs = static_cast<int>(cover.uncovered.size());
    st.plan_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  out.plan = assemble_plan(graph, std::move(views_by_node), start, problem.objects,
                           std::move(stats), std::move(uncovered));
  return out;
}

std::size_t start_index(const GraphIndex& graph, const PlanningProblem& problem) {
  if (problem.start_node) {
    if (!graph.contains(*problem.start_node)) {
      throw std::invalid_argument("planning problem: start node " +
                                  std::to_string(*problem.start_node) + " is not in the graph");
    }
    return graph.index_of(*problem.start_node);
  }
  for (std::size_t n = 0; n < graph.size(); ++n) {
    if (!graph.node(n).is_door) return n;
  }
  return 0;
}

std::vector<bool> rooms_to_search(const RoomSegmentation& rooms, const PlanningProblem& problem) {
  const std::size_t n = rooms.rooms.size();
  std::vector<bool> out(n, problem.rooms.empty());
  for (int r : problem.rooms) {
    if (r < 0 || static_cast<std::size_t>(r) >= n) {
      throw std::invalid_argument(
          "planning problem: room " + std::to_string(r) + " is not in the graph (" +
          (n == 1 ? std::string("room 0 only") : "rooms 0 to " + std::to_string(n - 1)) + ")");
    }
    out[static_cast<std::size_t>(r)] = true;
  }
  return out;
}

ViewPlan assemble_plan(const GraphIndex& graph, RoomNodeViews views_by_node, std::size_t start,
                       const std::vector<ObjectModel>& objects, std::vector<RoomStats> stats,
                       std::vector<ObjectCellPair> uncovered) {
  const std::size_t n_rooms = views_by_node.size();
  std::vector<std::vector<std::size_t>> to_visit(n_rooms);
  for (std::size_t r = 0; r < n_rooms; ++r) {
    if (r < stats.size()) stats[r].nodes_used = static_cast<int>(views_by_node[r].size());
    for (auto& [node, vs] : views_by_node[r]) {
      to_visit[r].push_back(node);
      if (r < stats.size()) stats[r].searches += static_cast<int>(vs.size());
      // Sweep the pan once per node: by pan, then tilt.
      std::stable_sort(vs.begin(), vs.end(), [](const View& a, const View& b) {
        return a.pan != b.pan ? a.pan < b.pan : a.tilt < b.tilt;
      });
    }
  }
  std::vector<View> ordered;
  std::vector<int> room_order;
  for (const RoomVisit& visit : order_visits(graph, to_visit, start)) {
    room_order.push_back(visit.room);
    for (std::size_t node : visit.nodes) {
      for (View& v : views_by_node[visit.room][node]) ordered.push_back(std::move(v));
    }
  }
  std::vector<std::string> names;
  for (const auto& o : objects) names.push_back(o.name);
  ViewPlan plan(std::move(names), std::move(ordered));
  plan.room_stats = std::move(stats);
  plan.room_order = std::move(room_order);
  plan.uncovered = std::move(uncovered);
  return plan;
}

}  // namespace lookout::planning
