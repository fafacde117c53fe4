// Grid-based view planning (paper 2.1): from a line map (or a given occupancy grid), a navigation
// graph and the sought objects, plan per room the views that cover every (object, cell) pair,
// add tilt views for near cells, and order them for execution room by room, node by node.
#pragma once

#include <map>
#include <optional>
#include <vector>

#include "planning/map.hpp"
#include "planning/object_constraints.hpp"
#include "planning/occupancy_grid.hpp"
#include "planning/options.hpp"
#include "planning/rooms.hpp"
#include "planning/set_cover.hpp"
#include "planning/view_plan.hpp"

namespace lookout::planning {

struct PlanningProblem {
  LineMap map;
  NavigationGraph graph;
  std::vector<ObjectModel> objects;
  // When absent the grid is rasterized from `map` with options.cell_size (then `map` must have
  // segments); a grid from laser scans can be given instead.
  std::optional<OccupancyGrid> grid;
  // Node id the robot starts from; the first non-door node when absent.
  std::optional<int> start_node;
  // Rooms to search (ids of split_rooms(graph)); empty: every room.
  std::vector<int> rooms;
};

// The plan and what it was computed from, for display and for tests.
struct GridPlan {
  ViewPlan plan;
  OccupancyGrid grid;
  RoomSegmentation rooms;
  std::vector<int> room_of_cell;               // per grid cell
  std::vector<int> node_ids;                   // GraphIndex position -> node id
  std::vector<ObjectConstraints> constraints;  // per object
};

// Cells whose (object, cell) pairs a room's plan must cover: its occupied cells, plus its free
// cells reachable from its nodes when options.cover_free_cells.
std::vector<std::size_t> target_cells(const OccupancyGrid& grid,
                                      const std::vector<int>& room_of_cell, const GraphIndex& graph,
                                      const Room& room, const PlannerOptions& options,
                                      double* area = nullptr);

// GraphIndex position the robot starts from: problem.start_node, else the first non-door node.
// Throws std::invalid_argument when the start node is not in the graph.
std::size_t start_index(const GraphIndex& graph, const PlanningProblem& problem);

// Per room of `rooms`, whether the problem asks to search it. Throws std::invalid_argument naming
// a room id that is not in the graph.
std::vector<bool> rooms_to_search(const RoomSegmentation& rooms, const PlanningProblem& problem);

// Views chosen per room and node, in the order a planner made them.
using RoomNodeViews = std::vector<std::map<std::size_t, std::vector<View>>>;

// The plan both planners return: each node's views swept by pan then tilt, nodes visited next
// closest room first and nearest node first from `start` (a GraphIndex position), and each
// room's searches counted into `stats`.
ViewPlan assemble_plan(const GraphIndex& graph, RoomNodeViews views_by_node, std::size_t start,
                       const std::vector<ObjectModel>& objects, std::vector<RoomStats> stats,
                       std::vector<ObjectCellPair> uncovered);

// Plans every room. Throws std::invalid_argument (naming what is wrong) on bad options, a bad
// graph, a node outside the map, a bad object or an unknown start node.
GridPlan plan_views(const PlanningProblem& problem, const PlannerOptions& options = {},
                    const SetCoverSolver& solver = lazy_greedy_cover);

}  // namespace lookout::planning
