#include "planning/exhaustive_planner.hpp"

#include "planning/view_planning.hpp"

namespace lookout::planning {

ExhaustiveViewPlanner::ExhaustiveViewPlanner(PlannerOptions options) : options_(options) {
  options_.validate();
}

ViewPlan ExhaustiveViewPlanner::plan(const PlanningProblem& problem) const {
  const PlanSetup setup = set_up(problem);
  RoomNodeViews views_by_node(setup.rooms.rooms.size());
  std::vector<int> all_objects;
  for (std::size_t o = 0; o < problem.objects.size(); ++o)
    all_objects.push_back(static_cast<int>(o));
  for (std::size_t n = 0; n < setup.graph.size(); ++n) {
    const int room = setup.rooms.room_of_node[n];
    // Door nodes stand between rooms.
    if (room < 0 || !setup.searched[static_cast<std::size_t>(room)]) continue;
    for (int k = 0; k < options_.pan_directions; ++k) {
      View v;
      v.node_id = setup.node_ids[n];
      v.room = room;
      v.pan = candidate_pan(k, options_.pan_directions);
      v.objects = all_objects;
      views_by_node[static_cast<std::size_t>(room)][n].push_back(std::move(v));
    }
  }
  // No cover, so nothing is left uncovered.
  return assemble_plan(setup.graph, std::move(views_by_node), setup.start, problem.objects,
                       room_stats(setup.rooms), {});
}

}  // namespace lookout::planning
