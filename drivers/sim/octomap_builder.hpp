// A 3D OctoMap of a simulated world (issue 7), as a robot would build it: simulated depth sweeps
// (a full sphere of rays from the camera's height) at every navigation node, each sweep inserted
// as OctoMap's insertPointCloud inserts it (the same voxels updated, found without its hash sets).
// Also the exact ray caster over the world's geometry that the sweeps and the planners'
// true-coverage evaluation use.
#pragma once

#include <octomap/OcTree.h>

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

#include "drivers/sim/ray_grid.hpp"
#include "drivers/sim/world.hpp"

namespace lookout::sim {

// Ray casting against the world's true geometry: floor, ceiling, walls (zero-thickness vertical
// quads from the floor to their height), furniture boxes and, optionally, the objects' boxes.
class WorldRayCaster {
 public:
  // `spatial_index`: rays visit only the walls and boxes near their path (ray_grid.hpp); false
  // tests every one (the reference the index is checked against).
  explicit WorldRayCaster(const World& world, bool include_objects = false,
                          bool spatial_index = true);
  // Distance along origin + t * dir (dir unit) to the first surface, within max_range.
  std::optional<double> first_hit(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                                  double max_range) const;
  // Whether anything but the floor and ceiling lies strictly between a and b (ends excluded
  // by `margin` metres).
  bool segment_blocked(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                       double margin = 1e-6) const;

 private:
  struct Slab {  // an oriented box in its own frame
    Eigen::Vector3d centre;
    Eigen::Vector2d forward;
    Eigen::Vector3d half;  // depth/2 along forward, width/2 across, height/2 up
  };
  std::optional<double> hit_structures(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                                       double max_range) const;
  std::vector<Wall> walls_;
  std::vector<Slab> boxes_;
  std::optional<RayGrid> grid_;  // items: the walls, then the boxes
  double ceiling_ = 0.0;
};

struct OctoMapBuildOptions {
  double resolution = 0.05;             // voxel edge, metres
  double angular_step_deg = 0.5;        // between rays of a sweep, in azimuth and elevation
  double max_range = 15.0;              // rays beyond it are dropped
  bool include_objects = false;         // the map of the room before the objects were placed
  std::optional<double> sensor_height;  // default: the camera's mount height
  // A node this close to a node already swept, in its sight, is not swept again: a robot mapping
  // a building stops every few metres, not at every node of the graph. 0: every node.
  double sweep_spacing = 0.0;
  // false: each sweep goes in through OctoMap's own insertPointCloud (discretized, lazy), the
  // reference the builder's own update of the same voxels is checked against; the same map,
  // slower (OctoMap's hash sets of keys).
  bool flat_update = true;
  // Threads that cast the sweeps' rays and find their voxels while this one updates the tree
  // in sweep order (the same map for any count); 0: one per core. 1: all in this thread.
  unsigned threads = 0;
};

struct OctoMapBuildStats {
  std::size_t sweeps = 0;
  std::size_t points = 0;
  double seconds = 0.0;
};

// Throws std::invalid_argument on a non-positive resolution, step or range.
std::unique_ptr<octomap::OcTree> build_octomap(const World& world,
                                               const OctoMapBuildOptions& options = {},
                                               OctoMapBuildStats* stats = nullptr);

}  // namespace lookout::sim
