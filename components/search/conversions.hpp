// The map and navigation graph messages as the planning library's types.
#pragma once

#include "msg/lookout_msgs.hpp"
#include "msg/nav_msgs.hpp"
#include "planning/map.hpp"
#include "planning/occupancy_grid.hpp"

namespace lookout::search {

// The map as the planner's grid at `cell_size`: a cell is occupied when any map cell whose centre
// lies in it is, else free when any is free, else unknown. Throws std::invalid_argument on a map
// the planner cannot use.
planning::OccupancyGrid to_planning_grid(const nav_msgs::msg::OccupancyGrid& map, double cell_size);

// Nodes and edges as they are; planning::validate checks them.
planning::NavigationGraph to_planning_graph(const lookout_msgs::msg::NavGraph& graph);

}  // namespace lookout::search
