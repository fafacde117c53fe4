// Grid-based view planning (paper 2.1): from a line map (or a given occupancy grid), a navigation
// graph and the sought objects, plan per room the views that cover every (object, cell) pair,
// add tilt views for near cells, and order them for execution room by room, node by node. The
// loop, the cover and the order are the planning core's (view_planning.hpp); this planner gives
// it the 2D visibility of grid cells.
#pragma once

#include <cstddef>
#include <vector>

#include "planning/map.hpp"
#include "planning/object_constraints.hpp"
#include "planning/occupancy_grid.hpp"
#include "planning/options.hpp"
#include "planning/rooms.hpp"
#include "planning/set_cover.hpp"
#include "planning/view_plan.hpp"
#include "planning/view_planning.hpp"

namespace lookout::planning {

// The plan and what it was computed from, for display and for tests.
struct GridPlan : CoverPlan {
  OccupancyGrid grid;
  std::vector<int> room_of_cell;  // per grid cell
};

// Cells whose (object, cell) pairs a room's plan must cover: its occupied cells, plus its free
// cells reachable from its nodes when options.cover_free_cells.
std::vector<std::size_t> target_cells(const OccupancyGrid& grid,
                                      const std::vector<int>& room_of_cell, const GraphIndex& graph,
                                      const Room& room, const PlannerOptions& options,
                                      double* area = nullptr);

// Plans every room. Throws std::invalid_argument (naming what is wrong) on bad options, a bad
// graph, a node outside the map, a bad object or an unknown start node.
GridPlan plan_views(const PlanningProblem& problem, const PlannerOptions& options = {},
                    const SetCoverSolver& solver = lazy_greedy_cover);

}  // namespace lookout::planning
