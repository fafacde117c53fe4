// Views (paper 2.1.2, 2.1.5): a view is a node to travel to, a camera direction (pan, tilt) and the
// objects to search for in the image. A grid cell is visible in a view when its centre lies inside
// the 1x camera's horizontal field of view and within the object's distance interval.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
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

// Candidate views of a set of nodes, each with the (object, cell) pairs it sees.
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

// A pair a candidate view sees, and how far off its optical axis: the angle between the pan and
// the pair's bearing, or for a pair of several points the largest such angle.
struct SeenPair {
  std::uint32_t id = 0;
  double off_axis = 0.0;
};
// Per pan direction (as candidate_pan numbers them), the pairs seen, ids ascending.
using SeenPairs = std::vector<std::vector<SeenPair>>;

// Candidate views of `nodes` (GraphIndex positions): `seen_from(k, per_direction)` lists what
// node nodes[k] sees at each pan direction, and every direction seeing a pair is a candidate. With
// views_per_pair > 1 a pair's views must come from different nodes (paper 5.4: an object may be
// recognizable from some directions only), so a node offers each pair in one direction only: the
// one that sees it most centrally (the later of equals). The one rule of every planner.
CandidateViews candidate_views(const std::vector<std::size_t>& nodes,
                               const std::function<void(std::size_t, SeenPairs&)>& seen_from,
                               const PlannerOptions& options);

// The grid's visibility (2.1.2): the pairs seen from `origin` at each pan direction, those whose
// cell centre is inside the field of view and at a distance the object admits; pair ids are
// object * cell_centres.size() + k for cell k.
void seen_in_plane(const Eigen::Vector2d& origin, const std::vector<Eigen::Vector2d>& cell_centres,
                   const std::vector<ObjectConstraints>& objects, const PlannerOptions& options,
                   SeenPairs& per_direction);

// Candidate views of the grid planner: nodes (positions in node_positions) over cells, seen as
// seen_in_plane says.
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
