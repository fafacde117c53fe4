#include "tools/problem.hpp"

#include <set>
#include <stdexcept>

#include "components/search/conversions.hpp"
#include "drivers/sim/planning_map.hpp"
#include "vision/objects_file.hpp"

namespace lookout::tools {

planning::PlanningProblem planning_problem(const sim::World& world, const ProblemSources& sources,
                                           double cell_size) {
  const sim::PlanningInput input = sim::to_planning_input(world);
  planning::PlanningProblem problem;
  problem.graph = input.graph;
  problem.start_node = world.start_node;
  if (sources.map.empty()) {
    problem.map = input.map;
  } else {
    problem.grid = search::to_planning_grid(search::load_map_file(sources.map), cell_size);
  }
  std::vector<planning::ObjectModel> all;
  if (sources.objects_file.empty()) {
    for (const auto& o : world.objects)
      all.push_back({o.name, o.box.width, o.box.height, o.unique, {}, {}, {}, {}});
  } else {
    for (const auto& k : vision::load_objects_file(sources.objects_file))
      all.push_back({k.name, k.width_m, k.height_m, k.unique, {}, {}, {}, {}});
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
