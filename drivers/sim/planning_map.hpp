// Converts a simulated world into the planner's input types (planning/map.hpp): the 2D line map a
// robot would build with its laser, and the navigation graph with its door nodes.
#pragma once

#include "drivers/sim/world.hpp"
#include "planning/map.hpp"
#include "planning/options.hpp"

namespace lookout::sim {

struct PlanningInput {
  planning::LineMap map;
  planning::NavigationGraph graph;
};

// Line features: every wall, and the outline of every box (furniture, objects) that the laser
// sees, i.e. whose vertical extent crosses world.laser.mount_height, as a laser-built map would.
PlanningInput to_planning_input(const World& world);

// The planner's options for this world's camera and head: image size, field of view, camera
// height, zoom range and tilt limits (clamped to +-90 deg) replace those of `base`.
planning::PlannerOptions planner_options(const World& world, planning::PlannerOptions base = {});

}  // namespace lookout::sim
