// Views (paper 2.1.2, 2.1.5): a view is a node to travel to, a camera direction (pan, tilt) and the
// objects to search for in the image. A grid cell is visible in a view when its centre lies inside
// the 1x camera's horizontal field of view and within the object's distance interval.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "planning/object_constraints.hpp"
#include "planning/options.hpp"

namespace lookout::planning {

// Angle wrapped to (-pi, pi].
double wrap_angle(double a);

// Pan of candidate direction k of n: k * 2 pi / n (map frame, counter-clockwise from +x).
double candidate_pan(int k, int n);

// Whether `target` lies within half_fov of the bearing `pan` seen from `origin`.
bool in_field_of_view(const Eigen::Vector2d& origin, double pan, double half_fov,
                      const Eigen::Vector2d& target);

// An (object, cell) pair: an object index and a grid cell index (2.1.4).
struct ObjectCellPair {
  int object = 0;
  std::size_t cell = 0;
  friend bool operator==(const ObjectCellPair&, const ObjectCellPair&) = default;
};

// Candidate views of a set of nodes over a set of cells. Pair ids are object * cells.size() + k
// for cell k of `cells`.
struct CandidateViews {
  struct Candidate {
    std::size_t node = 0;  // GraphIndex position
    int direction = 0;     // pan = candidate_pan(direction, pan_directions)
    double pan = 0.0;
  };
  std::vector<Candidate> views;
  // Pair ids each candidate covers, ascending (parallel to `views`).
  std::vector<std::vector<std::uint32_t>> pairs;
};

// For every node position in `nodes` and every pan direction, the pairs (object, cell) such that
// the cell centre is in the field of view and at a distance the object admits: the grid planner's
// candidates (grid_planner.cpp, through the planning core's offer_views). With views_per_pair > 1
// a node offers each pair in one direction only (offered_direction: the middle of the run of
// directions that see it), so that a pair's views come from different nodes.
CandidateViews candidate_views(const std::vector<Eigen::Vector2d>& node_positions,
                               const std::vector<std::size_t>& nodes,
                               const std::vector<Eigen::Vector2d>& cell_centres,
                               const std::vector<ObjectConstraints>& objects,
                               const PlannerOptions& options);

// Tilt angles of the extra views for cells at mean horizontal distance `mean_distance` from the
// node (2.1.5): the tilt-0 view covers [-v/2, v/2] (v the vertical field of view); extra views
// tile outward from it without overlap until the angles to the lower and upper object height
// bounds are inside, clamped to the camera's tilt range. Empty when tilt 0 already covers both.
std::vector<double> select_tilts(double mean_distance, const PlannerOptions& options);

}  // namespace lookout::planning
