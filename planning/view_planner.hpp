// The planner interface the search manager runs (issue 7): one problem in, one ViewPlan out, so
// the grid planner (paper 2.1) and the OctoMap 3D-aware planner are interchangeable behind
// `planner: grid | octomap`. Both use the same greedy cover, unique-object removal (ViewPlan) and
// room-by-room, node-by-node execution order (order_visits).
#pragma once

#include <string>

#include "planning/grid_planner.hpp"
#include "planning/options.hpp"
#include "planning/set_cover.hpp"
#include "planning/view_plan.hpp"

namespace lookout::planning {

class ViewPlanner {
 public:
  virtual ~ViewPlanner() = default;
  // "grid" or "octomap": what a launch file or --planner names.
  virtual std::string name() const = 0;
  // Throws std::invalid_argument (naming what is wrong) on a bad problem or bad options.
  virtual ViewPlan plan(const PlanningProblem& problem) const = 0;
};

// The grid planner behind the interface: plan_views(problem, options, solver).plan.
class GridViewPlanner final : public ViewPlanner {
 public:
  explicit GridViewPlanner(PlannerOptions options = {}, SetCoverSolver solver = lazy_greedy_cover);
  std::string name() const override { return "grid"; }
  ViewPlan plan(const PlanningProblem& problem) const override;
  const PlannerOptions& options() const { return options_; }

 private:
  PlannerOptions options_;
  SetCoverSolver solver_;
};

}  // namespace lookout::planning
