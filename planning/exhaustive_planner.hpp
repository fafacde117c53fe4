// The baseline that shows what view planning saves: every node, every pan direction, every
// object, level camera (the search the paper's planner replaces). Same plan format and
// execution order as the planners, so the search manager runs it unchanged.
#pragma once

#include "planning/view_planner.hpp"

namespace lookout::planning {

class ExhaustiveViewPlanner final : public ViewPlanner {
 public:
  explicit ExhaustiveViewPlanner(PlannerOptions options = {});
  std::string name() const override { return "exhaustive"; }
  ViewPlan plan(const PlanningProblem& problem) const override;

 private:
  PlannerOptions options_;
};

}  // namespace lookout::planning
