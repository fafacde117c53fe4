// The OctoMap 3D-aware view planner (issue 7; the paper's own 5.3 discussion): the grid planner's
// inputs, object constraints, greedy cover, plan format and execution order, but over 3D candidate
// locations and real visibility. A location is the top face of an occupied voxel with free (or
// unknown) space above it for the object, within the height bounds; locations are grouped into
// location cells. A cell is seen from a view when the ray from the camera (node, camera_height
// above the floor) to each of its locations is free in the OctoMap, inside the field of view at
// some reachable tilt and within the object's distance interval. Tilts are then chosen from the
// actual heights of the locations each chosen view covers. The loop, the cover and the order are
// the planning core's (view_planning.hpp); this planner gives it the 3D visibility.
#pragma once

#include <octomap/OcTree.h>

#include <Eigen/Core>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "planning/grid_planner.hpp"
#include "planning/object_constraints.hpp"
#include "planning/options.hpp"
#include "planning/rooms.hpp"
#include "planning/set_cover.hpp"
#include "planning/view_plan.hpp"
#include "planning/view_planner.hpp"
#include "planning/view_planning.hpp"

namespace lookout::planning {

struct OctoMapPlannerOptions {
  // Edge of a location cell in x and y (m), and the band of support heights one cell spans (m).
  double location_cell_size = 0.25;
  double height_band = 0.10;
  // Height above a support's top face the visibility ray aims at (m); by default half the
  // smallest sought object's height (where the object's centre would be).
  std::optional<double> target_height;
  // A cell counts as seen when at least this fraction of its locations is; 1 = all of them.
  double cell_visible_fraction = 1.0;
  // Cells that no single candidate view sees whole are split into their locations, so what can
  // be seen of them is still planned for.
  bool split_unseen_cells = true;
  // Unknown voxels block rays (pessimistic); by default they neither block nor support.
  bool unknown_blocks = false;
  // Threads that make rooms' sights (their rays and visibility tests) ahead of the room being
  // covered; the same plan for any count. 0: one per core; 1: each room in the caller's thread.
  unsigned threads = 0;

  // Throws std::invalid_argument naming the first bad key and its allowed range.
  void validate() const;
};

// A missing, unreadable or corrupt map file; what() names the file and the problem.
class OctoMapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Loads a binary (.bt) or full (.ot) OcTree file. The .bt payload is checked node by node
// against its header before OctoMap reads it, so a truncated or garbled file is an error, not
// a crash. Throws OctoMapError.
std::unique_ptr<octomap::OcTree> load_octomap(const std::filesystem::path& path);

// An OcTree from what octomap_msgs/Octomap carries (octomap_server's /octomap_binary): its `id`,
// `resolution` and binary `data` (OctoMap's writeBinaryData, without a file header). The data is
// checked node by node before OctoMap reads it. Throws OctoMapError naming `what` (a topic).
std::unique_ptr<octomap::OcTree> octree_from_binary_data(const std::string& id, double resolution,
                                                         const std::string& data,
                                                         const std::string& what);
// The inverse: the tree's writeBinaryData bytes.
std::string binary_data(const octomap::OcTree& tree);

// A candidate object location: the top face of the occupied voxel `support`.
struct SupportLocation {
  octomap::OcTreeKey support;
  Eigen::Vector3d top{0, 0, 0};  // centre of the voxel's top face
  double clearance = 0.0;        // not-occupied height above it (m), capped at the search height
};

// Occupied voxels whose top face lies within [object_height_min, object_height_max] and whose
// voxel above is not occupied; clearance searched up to `max_clearance`. With `bounds`, only
// locations inside it (x, y). Ordered by key (x, then y, then z).
std::vector<SupportLocation> support_locations(const octomap::OcTree& tree,
                                               const PlannerOptions& options, double max_clearance,
                                               const std::optional<BoundingBox>& bounds = {});

// Locations that share a location cell: same (x, y) square and the same height band.
struct LocationCell {
  int room = 0;
  std::vector<std::size_t> locations;  // indices into the location list, ascending
  Eigen::Vector3d centre{0, 0, 0};     // mean of the members' top faces
};

// Groups `locations` (all in room `room`) into cells.
std::vector<LocationCell> group_locations(const std::vector<SupportLocation>& locations,
                                          const std::vector<std::size_t>& members, int room,
                                          const OctoMapPlannerOptions& options);

// Whether the segment origin -> target is free: no occupied voxel on it (and, if
// unknown_blocks, no unknown one) other than `target_voxel`, which never blocks itself.
bool ray_visible(const octomap::OcTree& tree, const Eigen::Vector3d& origin,
                 const Eigen::Vector3d& target, const octomap::OcTreeKey& target_voxel,
                 bool unknown_blocks = false);

// Camera-frame coordinates of p for a camera at `camera`, panned and tilted: x forward along
// the optical axis, y to the left, z up.
Eigen::Vector3d to_camera(const Eigen::Vector3d& camera, double pan, double tilt,
                          const Eigen::Vector3d& p);

// Whether point p is inside the 1x camera's frustum at `camera` with the given pan and tilt
// (exact pinhole test, horizontal and vertical fields of view from `options`).
bool in_camera_view(const Eigen::Vector3d& camera, double pan, double tilt,
                    const Eigen::Vector3d& p, const PlannerOptions& options);

// Tilts for a view at `pan` that together put every point in the frustum: from the lowest point
// not yet covered, the tilt that puts it at the bottom edge of the image (or straight at it if
// that misses), within [tilt_min, tilt_max], until all are covered. `covered_by[k]` receives the
// index of the first returned tilt that sees points[k], or -1 if none can.
std::vector<double> select_tilts_for(const Eigen::Vector3d& camera, double pan,
                                     const std::vector<Eigen::Vector3d>& points,
                                     const PlannerOptions& options,
                                     std::vector<int>* covered_by = nullptr);

struct OctoMapPlan : CoverPlan {
  std::vector<SupportLocation> locations;
  // ObjectCellPair::cell in the plan indexes this.
  std::vector<LocationCell> cells;
  double target_height = 0.0;
  std::size_t rays_cast = 0;
  double ray_seconds = 0.0;
};

// Plans every room over `tree`. problem.grid is ignored; problem.map, when it has segments,
// bounds the locations. Throws std::invalid_argument like plan_views.
OctoMapPlan plan_views_octomap(const PlanningProblem& problem, const octomap::OcTree& tree,
                               const PlannerOptions& options = {},
                               const OctoMapPlannerOptions& octomap_options = {},
                               const SetCoverSolver& solver = lazy_greedy_cover);

class OctoMapViewPlanner final : public ViewPlanner {
 public:
  // Throws std::invalid_argument on a null tree.
  OctoMapViewPlanner(std::shared_ptr<const octomap::OcTree> tree, PlannerOptions options = {},
                     OctoMapPlannerOptions octomap_options = {},
                     SetCoverSolver solver = lazy_greedy_cover);
  std::string name() const override { return "octomap"; }
  ViewPlan plan(const PlanningProblem& problem) const override;

 private:
  std::shared_ptr<const octomap::OcTree> tree_;
  PlannerOptions options_;
  OctoMapPlannerOptions octomap_options_;
  SetCoverSolver solver_;
};

}  // namespace lookout::planning
