// Rooms (paper section 2): the navigation graph is split into rooms by cutting out its door nodes;
// every map feature and grid cell belongs to the room of its nearest (non-door) node; rooms and
// the nodes in them are visited next-closest-first by path distance on the graph.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "planning/map.hpp"
#include "planning/occupancy_grid.hpp"

namespace lookout::planning {

struct Room {
  int id = 0;
  // Positions in GraphIndex of the room's nodes, ascending.
  std::vector<std::size_t> nodes;
};

struct RoomSegmentation {
  std::vector<Room> rooms;
  // Room id of each node (by GraphIndex position); -1 for door nodes.
  std::vector<int> room_of_node;
};

// Connected components of the graph without its door nodes, numbered 0.. in the order of their
// first node in the graph's node list. Throws std::invalid_argument if every node is a door.
RoomSegmentation split_rooms(const GraphIndex& graph);

// Room of the non-door node nearest to p.
int room_of_point(const GraphIndex& graph, const RoomSegmentation& rooms, const Eigen::Vector2d& p);

// Room of each line segment: that of the node nearest to the segment (point-segment distance).
std::vector<int> assign_features(const LineMap& map, const GraphIndex& graph,
                                 const RoomSegmentation& rooms);

// Room of each grid cell: that of the node nearest to the cell centre.
std::vector<int> assign_cells(const OccupancyGrid& grid, const GraphIndex& graph,
                              const RoomSegmentation& rooms);

// A room to visit and its nodes, in visiting order (GraphIndex positions).
struct RoomVisit {
  int room = 0;
  std::vector<std::size_t> nodes;
};

// Execution order (2.1.4): from `start`, go to the room holding the nearest node to visit (path
// distance on the whole graph, doors included), visit that room's nodes nearest-first, continue
// from the last one to the next closest room. `nodes_to_visit[r]` lists room r's nodes to visit;
// rooms with none are left out. Unreachable rooms come last, in room order.
std::vector<RoomVisit> order_visits(const GraphIndex& graph,
                                    const std::vector<std::vector<std::size_t>>& nodes_to_visit,
                                    std::size_t start);

// Next-closest-room-first order of all rooms, visiting every node of each.
std::vector<RoomVisit> order_rooms(const GraphIndex& graph, const RoomSegmentation& rooms,
                                   std::size_t start);

}  // namespace lookout::planning
