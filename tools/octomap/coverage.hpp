// True coverage of a view plan in a simulated world (issue 7, docs/EVALUATION.md): over every
// (object, possible location) pair — the object standing on the floor or on a furniture top
// within the planner's height bounds, where its box fits — the fraction that some planned view
// searching for that object really sees: the segment from the camera to the object's centre is
// free in the world's true geometry, the centre is inside the view's 1x frustum and its distance
// is within the object's interval. Only pairs that some node can see at all (at some pan and
// reachable tilt) count; the others are reported apart.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <vector>

#include "drivers/sim/octomap_builder.hpp"
#include "drivers/sim/planning_map.hpp"
#include "drivers/sim/world.hpp"
#include "planning/grid_planner.hpp"
#include "planning/options.hpp"
#include "planning/view_plan.hpp"

namespace lookout::tools {

// Line map, graph, every object (name, size, unique) and the start node of a world.
planning::PlanningProblem planning_problem(const sim::World& world);

struct TrueLocation {
  Eigen::Vector3d surface{0, 0, 0};  // where the object's bottom centre would stand
  int support = -1;                  // furniture index, -1 for the floor
};

// Sample points every `spacing` metres on the floor (inside the walls' bounding box, outside
// furniture) and on furniture tops within the height bounds.
std::vector<TrueLocation> true_locations(const sim::World& world,
                                         const planning::PlannerOptions& options, double spacing);

// A pan and tilt of the head (map frame, radians), at 1x.
struct CameraView {
  double pan = 0.0, tilt = 0.0;
};

// A point an object shows the camera: its centre (the locations of true_coverage), or its front
// face's centre with the face's normal, and then the viewing angle counts too.
struct SightTarget {
  Eigen::Vector3d point{0, 0, 0};
  std::optional<Eigen::Vector2d> normal;
};

// Whether a camera sees a target, or the first check that fails, in this order: the distance is
// outside the object's interval (range); no tilt of the head frames it (tilt: with a view, only
// options.tilt_at_final_zoom's test, the view's own frustum being the frustum check); the face is
// seen at more than sim::kMaxFaceViewAngle (angle); it is outside the view's 1x frustum
// (frustum); something lies in between in the caster's geometry (occluded). Without a view, at
// any pan and the tilt within the limits nearest to the target's elevation.
enum class Sight { kRange, kTilt, kAngle, kFrustum, kOccluded, kSeen };
const char* name_of(Sight sight);

Sight sight(const sim::WorldRayCaster& caster, const Eigen::Vector3d& camera,
            const SightTarget& target, const planning::ObjectConstraints& constraints,
            const planning::PlannerOptions& options, const std::optional<CameraView>& view = {});

struct CoverageResult {
  std::size_t pairs = 0;      // (object, location) pairs where the object fits
  std::size_t coverable = 0;  // of those, visible from some node at all
  std::size_t covered = 0;    // of those, seen by a planned view searching for the object
  // Coverable but missed, by the first reason for the best view: not in any planned view's
  // frustum or range, or in one's frustum and range but occluded.
  std::size_t missed_occluded = 0;
  std::size_t missed_outside = 0;
  std::size_t views = 0;  // active views of the plan
  double coverage() const {
    return coverable ? static_cast<double>(covered) / static_cast<double>(coverable) : 1.0;
  }
};

// `graph`: the graph the plan was made on when it is not the world's (a graph file, or one built
// from a map): the cameras stand at its nodes.
CoverageResult true_coverage(const sim::World& world, const planning::ViewPlan& plan,
                             const std::vector<planning::ObjectModel>& objects,
                             const planning::PlannerOptions& options, double spacing = 0.05,
                             const planning::NavigationGraph* graph = nullptr);

}  // namespace lookout::tools
