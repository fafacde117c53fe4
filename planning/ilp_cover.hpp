// Exact set multicover by integer programming (GLPK), to measure the greedy planner's gap on small
// instances: minimize the number of chosen sets such that every element is covered
// min(required, sets containing it) times. Built only when GLPK is found
// (target lookout_planning_ilp, macro LOOKOUT_HAVE_GLPK).
#pragma once

#include "planning/set_cover.hpp"

namespace lookout::planning {

struct IlpOptions {
  // GLPK time limit; throws std::runtime_error when no optimum is proven in time.
  double time_limit_seconds = 60.0;
};

// Optimal cover; chosen sets are returned largest first, with `contributed` and `uncovered` as
// account() computes them.
SetCoverResult ilp_cover(const SetCoverInstance& instance, const IlpOptions& options = {});

}  // namespace lookout::planning
