// The one planning core (paper 2, 2.1.4) that the grid, OctoMap and exhaustive planners share:
// the planning problem, the rooms of its navigation graph (cut at the door nodes), the loop that
// plans room by room, and the navigation plan in execution order. The planners differ only in
// what they do for one room.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <vector>

#include "planning/map.hpp"
#include "planning/object_constraints.hpp"
#include "planning/occupancy_grid.hpp"
#include "planning/rooms.hpp"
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

// GraphIndex position the robot starts from: problem.start_node, else the first non-door node.
// Throws std::invalid_argument when the start node is not in the graph.
std::size_t start_index(const GraphIndex& graph, const PlanningProblem& problem);

// Per room of `rooms`, whether the problem asks to search it. Throws std::invalid_argument naming
// a room id that is not in the graph.
std::vector<bool> rooms_to_search(const RoomSegmentation& rooms, const PlanningProblem& problem);

// What every planner reads from a problem first: its graph (validated against the map), the
// rooms, where the robot starts and which rooms to search. Throws std::invalid_argument naming a
// bad graph, a node outside the map, an unknown start node or an unknown room.
struct SearchRooms {
  explicit SearchRooms(const PlanningProblem& problem);
  GraphIndex graph;
  RoomSegmentation rooms;
  std::size_t start = 0;       // GraphIndex position
  std::vector<bool> searched;  // per room
  // GraphIndex position -> node id.
  std::vector<int> node_ids() const;
};

// What a planner makes of one room: its views by node (GraphIndex position), in the order it
// made them, and the (object, cell) pairs no view covers.
struct RoomPlan {
  std::map<std::size_t, std::vector<View>> views;
  std::vector<ObjectCellPair> uncovered;
};

// Plans one room; may fill any of the room's statistics but room, nodes, nodes_used, searches
// and plan_seconds, which plan_rooms does.
using RoomPlanner = std::function<RoomPlan(const Room& room, RoomStats& stats)>;

// The per-room loop and the plan assembly: `plan_room` for every room the problem searches,
// then each node's views swept by pan then tilt, the nodes visited next closest room first and
// nearest node first from the start (2.1.4), and each room's searches counted.
ViewPlan plan_rooms(const SearchRooms& search, const std::vector<ObjectModel>& objects,
                    const RoomPlanner& plan_room);

}  // namespace lookout::planning
