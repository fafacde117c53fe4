// The planning problem a tool plans: from a world file (its walls and furniture as the line map,
// its navigation graph, its objects and start node), or from what a robot has: a ROS map_server
// map file (read by the planner component's reader, components/search/conversions.hpp), a
// navigation graph file (planning/graph_file.hpp) or a graph built from the map
// (planning/graph_from_map.hpp), and an objects file (vision/objects_file.hpp). The world is
// then optional.
#pragma once

#include <string>
#include <vector>

#include "drivers/sim/world.hpp"
#include "planning/graph_from_map.hpp"
#include "planning/grid_planner.hpp"

namespace lookout::tools {

struct ProblemSources {
  std::string world;         // the world file (already loaded by the caller); named in errors
  std::string map;           // map.yaml; empty: the world's walls and furniture
  std::string objects_file;  // empty: the world's objects
  std::vector<std::string> objects;  // the names to plan for; empty: all
  std::string graph;  // a navigation graph file; empty: the world's graph, else one built from map
  planning::GraphFromMapOptions graph_options;  // for a graph built from the map
};

// With `map`, problem.grid is that map at `cell_size` and problem.map is empty (the tool knows
// no walls but the map's cells). `world` may be null when the map, the objects file and (given
// or built from the map) the graph say everything; the start node is then the graph's first
// non-door node, or with a world the graph's node nearest the world's start. Throws
// std::invalid_argument naming an object that is in neither source ("--objects: no object named
// 'sofa' in FILE") or what is missing, common::YamlError on a bad map, graph or objects file.
planning::PlanningProblem planning_problem(const sim::World* world, const ProblemSources& sources,
                                           double cell_size);
inline planning::PlanningProblem planning_problem(const sim::World& world,
                                                  const ProblemSources& sources, double cell_size) {
  return planning_problem(&world, sources, cell_size);
}

}  // namespace lookout::tools
