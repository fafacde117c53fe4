#include "planning/exhaustive_planner.hpp"

#include "planning/rooms.hpp"

namespace lookout::planning {

ExhaustiveViewPlanner::ExhaustiveViewPlanner(PlannerOptions options) : options_(options) {
  options_.validate();
}

ViewPlan ExhaustiveViewPlanner::plan(const PlanningProblem& problem) const {
  validate(problem.graph, problem.map);
  const GraphIndex graph(problem.graph);
  const RoomSegmentation rooms = split_rooms(graph);
  const std::vector<bool> searched = rooms_to_search(rooms, problem);
  RoomNodeViews views_by_node(rooms.rooms.size());
  std::vector<int> all_objects;
  for (std::size_t o = 0; o < problem.objects.size(); ++o)
    all_objects.push_back(static_cast<int>(o));
  for (std::size_t n = 0; n < graph.size(); ++n) {
    const int room = rooms.room_of_node[n];
    // Door nodes stand between rooms.
    if (room < 0 || !searched[static_cast<std::size_t>(room)]) continue;
    for (int k = 0; k < options_.pan_directions; ++k) {
      View v;
      v.node_id = graph.node(n).id;
      v.room = room;
      v.pan = candidate_pan(k, options_.pan_directions);
      v.objects = all_objects;
      views_by_node[static_cast<std::size_t>(room)][n].push_back(std::move(v));
    }
  }
  std::vector<RoomStats> stats(rooms.rooms.size());
  for (std::size_t r = 0; r < stats.size(); ++r) {
    stats[r].room = static_cast<int>(r);
    stats[r].nodes = static_cast<int>(rooms.rooms[r].nodes.size());
  }
  return assemble_plan(graph, std::move(views_by_node), start_index(graph, problem),
                       problem.objects, std::move(stats), {});
}

}  // namespace lookout::planning
