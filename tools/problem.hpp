// The planning problem a tool plans: from a world file (its walls and furniture as the line map,
// its navigation graph, its objects and start node), or from what a robot has: a ROS map_server
// map file (read by the planner component's reader, components/search/conversions.hpp) and an
// objects file (vision/objects_file.hpp). The project has no navigation graph file: the graph
// and the start node always come from the world file.
#pragma once

#include <string>
#include <vector>

#include "drivers/sim/world.hpp"
#include "planning/grid_planner.hpp"

namespace lookout::tools {

struct ProblemSources {
  std::string world;         // the world file (already loaded by the caller); named in errors
  std::string map;           // map.yaml; empty: the world's walls and furniture
  std::string objects_file;  // empty: the world's objects
  std::vector<std::string> objects;  // the names to plan for; empty: all
};

// With `map`, problem.grid is that map at `cell_size` and problem.map is empty (the tool knows
// no walls but the map's cells). Throws std::invalid_argument naming an object that is in
// neither source ("--objects: no object named 'sofa' in FILE"), common::YamlError on a bad
// map or objects file.
planning::PlanningProblem planning_problem(const sim::World& world, const ProblemSources& sources,
                                           double cell_size);

}  // namespace lookout::tools
