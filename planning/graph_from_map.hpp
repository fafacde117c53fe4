// A navigation graph from a saved 2D map (issue 24), like the one a robot drops while exploring:
// nodes about every `spacing` metres in free space the robot fits in, edges between near nodes
// whose straight segment keeps the robot's clearance, and a door node in the middle of each
// narrow passage between two rooms, so that split_rooms (paper section 2) finds the map's rooms.
//
// How rooms and doors are found (distance transform): every free cell's clearance is its
// distance to the nearest occupied or unknown cell. The open parts of rooms are the connected
// areas whose clearance is at least door_width / 2 (a doorway's middle has less); each such area
// of at least min_room_area seeds a room, and the rest of the navigable space is flooded from
// the seeds in order of falling clearance (a watershed), so two rooms' floods meet at the
// narrowest point between them: the doorway. Where they meet, the door node goes at the cell of
// largest clearance.
#pragma once

#include <cstddef>

#include "planning/map.hpp"
#include "planning/occupancy_grid.hpp"

namespace lookout::planning {

struct GraphFromMapOptions {
  // Distance between neighbouring nodes (metres).
  double spacing = 1.0;
  // The robot's radius: nodes and edges keep at least this clearance from occupied and unknown
  // cells.
  double robot_radius = 0.3;
  // A passage narrower than this between two rooms is a doorway and gets a door node.
  double door_width = 1.2;
  // Open area (clearance >= door_width / 2, m^2) a region needs to be a room of its own rather
  // than part of the passage or room around it.
  double min_room_area = 1.0;
  // Navigable area (m^2) a connected region needs to get nodes; smaller pockets (free specks
  // the laser saw past furniture, which the robot could not use) are left out.
  double min_region_area = 1.0;
  // Longest edge; 0 means 1.5 x spacing (a lattice's diagonals).
  double max_edge_length = 0.0;
};

// Throws std::invalid_argument naming the option that is out of range.
void validate(const GraphFromMapOptions& options);

struct MapGraph {
  NavigationGraph graph;    // node ids 1.., door nodes flagged
  std::size_t regions = 0;  // connected navigable regions kept, each one connected graph
  std::size_t rooms = 0;    // room areas found (seeded floods)
  std::size_t doors = 0;
};

// The graph of `map` (free cells are free, occupied and unknown ones are not). Deterministic.
// Throws std::invalid_argument on bad options, an empty map, a map without free cells or one
// where no free cell is robot_radius from the nearest obstacle.
MapGraph graph_from_map(const OccupancyGrid& map, const GraphFromMapOptions& options = {});

// Each cell's clearance in metres: the distance from its centre to the nearest occupied or
// unknown cell (or the map's edge), less half a cell; 0 for cells that are not free.
std::vector<double> clearance(const OccupancyGrid& map);

}  // namespace lookout::planning
