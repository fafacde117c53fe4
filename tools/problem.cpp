#include "tools/problem.hpp"

#include <optional>
#include <set>
#include <stdexcept>

#include "components/search/conversions.hpp"
#include "drivers/sim/planning_map.hpp"
#include "planning/graph_file.hpp"
#include "planning/rooms.hpp"
#include "vision/objects_file.hpp"

namespace lookout::tools {

planning::PlanningProblem planning_problem(const sim::World* world, const ProblemSources& sources,
                                           double cell_size) {
  planning::PlanningProblem problem;
  std::optional<sim::PlanningInput> input;
  if (world) input = sim::to_planning_input(*world);
  std::optional<nav_msgs::msg::OccupancyGrid> map;
  if (!sources.map.empty()) map = search::load_map_file(sources.map);

  if (!sources.graph.empty()) {
    problem.graph = planning::load_graph_file(sources.graph);
    try {
      planning::validate(problem.graph, {});
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(sources.graph + ": " + e.what());
    }
  } else if (input) {
    problem.graph = input->graph;
    problem.start_node = world->start_node;
  } else if (map) {
    problem.graph =
        planning::graph_from_map(search::to_native_grid(*map), sources.graph_options).graph;
  } else {
    throw std::invalid_argument("no navigation graph: give --world, --graph or --map");
  }
  if (!problem.start_node) {
    const planning::GraphIndex index(problem.graph);
    const Eigen::Vector2d at = world && world->graph.find(world->start_node)
                                   ? world->graph.find(world->start_node)->position
                                   : index.node(0).position();
    problem.start_node = index.node(index.nearest_node(at, true)).id;
  }

  if (map) {
    problem.grid = search::to_planning_grid(*map, cell_size);
  } else if (input) {
    problem.map = input->map;
  } else {
    throw std::invalid_argument("no map: give --world or --map");
  }

  std::vector<planning::ObjectModel> all;
  if (!sources.objects_file.empty()) {
    for (const auto& k : vision::load_objects_file(sources.objects_file))
      all.push_back({k.name, k.width_m, k.height_m, k.unique, {}, {}, {}, {}});
  } else if (world) {
    for (const auto& o : world->objects)
      all.push_back({o.name, o.box.width, o.box.height, o.unique, {}, {}, {}, {}});
  } else {
    throw std::invalid_argument("no objects: give --world or --objects-file");
  }
  const std::string from = sources.objects_file.empty() ? sources.world : sources.objects_file;
  const std::set<std::string> wanted(sources.objects.begin(), sources.objects.end());
  for (const std::string& name : wanted) {
    bool known = false;
    for (const auto& o : all) known = known || o.name == name;
    if (!known) throw std::invalid_argument("--objects: no object named '" + name + "' in " + from);
  }
  for (auto& o : all)
    if (wanted.empty() || wanted.count(o.name)) problem.objects.push_back(std::move(o));
  return problem;
}

}  // namespace lookout::tools
