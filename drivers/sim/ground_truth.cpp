#include "drivers/sim/ground_truth.hpp"

#include <yaml-cpp/yaml.h>

namespace lookout::sim {

std::vector<ObjectTruth> ground_truth(const World& world) {
  std::vector<ObjectTruth> out;
  for (const auto& o : world.objects) {
    ObjectTruth t;
    t.name = o.name;
    t.centre = o.box.position + Eigen::Vector3d(0, 0, o.box.height / 2);
    const Eigen::Vector2d f = o.box.forward();
    t.front_centre = t.centre + Eigen::Vector3d(f.x(), f.y(), 0) * (o.box.depth / 2);
    t.yaw = o.box.yaw;
    t.width = o.box.width;
    t.height = o.box.height;
    t.depth = o.box.depth;
    t.unique = o.unique;
    out.push_back(t);
  }
  return out;
}

std::string ground_truth_yaml(const World& world) {
  YAML::Emitter e;
  e << YAML::BeginMap << YAML::Key << "world" << YAML::Value << world.source << YAML::Key
    << "objects" << YAML::Value << YAML::BeginSeq;
  for (const auto& t : ground_truth(world)) {
    e << YAML::BeginMap << YAML::Key << "name" << YAML::Value << t.name;
    e << YAML::Key << "centre" << YAML::Value << YAML::Flow << YAML::BeginSeq << t.centre.x()
      << t.centre.y() << t.centre.z() << YAML::EndSeq;
    e << YAML::Key << "front_centre" << YAML::Value << YAML::Flow << YAML::BeginSeq
      << t.front_centre.x() << t.front_centre.y() << t.front_centre.z() << YAML::EndSeq;
    e << YAML::Key << "yaw" << YAML::Value << t.yaw;
    e << YAML::Key << "width" << YAML::Value << t.width << YAML::Key << "height" << YAML::Value
      << t.height << YAML::Key << "depth" << YAML::Value << t.depth;
    e << YAML::Key << "unique" << YAML::Value << t.unique << YAML::EndMap;
  }
  e << YAML::EndSeq << YAML::EndMap;
  return e.c_str();
}

}  // namespace lookout::sim
