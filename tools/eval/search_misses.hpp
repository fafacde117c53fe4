// Why a whole search missed an object (issue 23, `lookout eval search`), from the world's true
// geometry and the views the search looked through (results.json's `searched_views`: node, and
// pan and tilt in the map frame, as the planner planned them). Each miss falls in one class:
//   not coverable: no node of the navigation graph sees the object's front face at all, with
//     the reason at the best node (range, tilt, viewing angle, occlusion);
//   not covered by the plan: some node could see it, but no searched view had it in its 1x
//     frustum, in range, within the viewing angle and unoccluded; with the best view's reason;
//   covered but not recognized: a searched view saw it all that way: that view is named.
// The checks are tools/octomap/coverage.hpp's `sight`, with the planner's options (distance
// interval, tilt limits, field of view) and the generator's largest viewing angle.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "drivers/sim/octomap_builder.hpp"
#include "drivers/sim/world.hpp"
#include "planning/object_constraints.hpp"
#include "planning/options.hpp"
#include "tools/octomap/coverage.hpp"

namespace lookout::tools {

enum class MissClass { kNotCoverable, kNotCovered, kNotRecognized };
const char* name_of(MissClass c);  // not_coverable, not_covered, not_recognized

struct SearchedView {
  int node = -1;
  double pan = 0.0, tilt = 0.0;  // map frame, radians
};

struct MissReason {
  MissClass kind = MissClass::kNotCoverable;
  // At the best node (not coverable) or the best searched view (the others; kSeen when not
  // recognized). The best is the one that passes the most checks, then the nearest.
  Sight sight = Sight::kRange;
  int node = -1;
  int view = -1;                   // index into searched_views; -1 for not coverable
  std::optional<CameraView> pose;  // the view's pan and tilt
  Eigen::Vector2d node_position{0, 0};
  double distance_m = 0.0;                            // camera to the front face's centre
  double angle = 0.0;                                 // viewing angle off the face's normal (rad)
  double elevation = 0.0;                             // of the face's centre above the camera (rad)
  double min_distance_m = 0.0, max_distance_m = 0.0;  // the object's interval
  // With a view: where the face's centre falls in its 1x image (pixels from the top left; off
  // the image when outside the frustum), and whether the whole face (its four corners) is in it.
  Eigen::Vector2d image_px{-1, -1};
  bool whole_face_in_frame = false;
  // Nodes that see it (not covered, not recognized).
  std::vector<int> seeing_nodes;
  // How many of the graph's nodes fail at each check (Sight's order; the last, kSeen, see it).
  std::array<int, 6> nodes_by_sight{};
};

// `caster` must hold the world's objects too (they occlude each other). `options` are the
// planner's for this world (sim::planner_options). Throws std::invalid_argument when a view names
// a node the world does not have.
MissReason classify_miss(const sim::World& world, const sim::WorldRayCaster& caster,
                         const sim::SimObject& object,
                         const planning::ObjectConstraints& constraints,
                         const planning::PlannerOptions& options,
                         const std::vector<SearchedView>& views);

// One line for the report, e.g. "not coverable (tilt: node 4, 1.10 m away, ...)" or "covered but
// not recognized (view 12 (pan 30.0 deg, tilt -20.0 deg): node 4, 2.31 m away, 25 deg off the
// face; lookout render --world W --pose 1.000,2.000,30.0 --pan 0 --tilt -20.0 ...)": the robot
// turned to the view's pan, so the command renders what that view saw.
std::string describe(const MissReason& reason, const std::string& world_file);

}  // namespace lookout::tools
