// Ground truth of a simulated world, for evaluation tools and tests only: no vision or search
// code may read it (they must find the objects). Poses in the map frame, metres and radians.
#pragma once

#include "drivers/sim/world.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace lookout::sim {

struct ObjectTruth {
  std::string name;
  Eigen::Vector3d centre{0, 0, 0};        // centre of the object's box
  Eigen::Vector3d front_centre{0, 0, 0};  // centre of the textured front face
  double yaw = 0.0;                       // direction the front face looks along
  double width = 0.0, height = 0.0, depth = 0.0;
  bool unique = true;
};

std::vector<ObjectTruth> ground_truth(const World& world);
// The same as YAML text (a list under `objects:`), to write beside evaluation results.
std::string ground_truth_yaml(const World& world);

}  // namespace lookout::sim
