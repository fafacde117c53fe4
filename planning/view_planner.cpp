#include "planning/view_planner.hpp"

#include <utility>

namespace lookout::planning {

GridViewPlanner::GridViewPlanner(PlannerOptions options, SetCoverSolver solver)
    : options_(options), solver_(std::move(solver)) {}

ViewPlan GridViewPlanner::plan(const PlanningProblem& problem) const {
  return plan_views(problem, options_, solver_).plan;
}

}  // namespace lookout::planning
