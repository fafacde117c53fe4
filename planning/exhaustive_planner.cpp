#include "planning/exhaustive_planner.hpp"

#include "planning/view_planning.hpp"

namespace lookout::planning {

ExhaustiveViewPlanner::ExhaustiveViewPlanner(PlannerOptions options) : options_(options) {
  options_.validate();
}

ViewPlan ExhaustiveViewPlanner::plan(const PlanningProblem& problem) const {
  const SearchRooms search(problem);
  std::vector<int> all_objects;
  for (std::size_t o = 0; o < problem.objects.size(); ++o)
    all_objects.push_back(static_cast<int>(o));
  // Every view: each node of the room, each pan direction, every object, level camera.
  return plan_rooms(search, problem.objects, [&](const Room& room, RoomStats&) {
    RoomPlan planned;
    for (std::size_t n : room.nodes) {
      for (int k = 0; k < options_.pan_directions; ++k) {
        View v;
        v.node_id = search.graph.node(n).id;
        v.room = room.id;
        v.pan = candidate_pan(k, options_.pan_directions);
        v.objects = all_objects;
        planned.views[n].push_back(std::move(v));
      }
    }
    return planned;
  });
}

}  // namespace lookout::planning
