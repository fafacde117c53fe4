// Launch files: which components to create, with their parameters, remappings, QoS overrides
// and log levels, and which process each runs in. Parsed and validated whole before anything
// starts; every error names the file, the line and the key.
//
//   domain_id: 0                # optional; else $LOOKOUT_DOMAIN_ID, $ROS_DOMAIN_ID, 0
//   executor: {threads: 2}      # 1 is single-threaded
//   log_level: info             # default for components
//   components:
//     - name: camera
//       class: lookout::demo::SyntheticCamera
//       namespace: /            # optional
//       process: sensors        # optional: components of other processes run elsewhere
//       respawn: true           # optional (split launches): restart the process when it ends
//       respawn_delay: 1.0      # seconds before the restart (ROS 2 launch's semantics)
//       log_level: debug        # optional
//       parameters: {rate: 30.0, world: "$(dirname)/worlds/office_room.yaml"}
//       remappings: {image: /camera/image_raw}
//       qos: {/camera/image_raw: sensor_data}   # or {reliability, durability, history, depth}
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "components/runtime/node.hpp"
#include "components/runtime/parameters.hpp"
#include "components/runtime/qos.hpp"

namespace lookout::runtime {

class LaunchError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ComponentSpec {
  std::string name;
  std::string class_name;
  std::string namespace_ = "/";
  std::string process;  // empty: the launching process
  std::map<std::string, ParameterOverride> parameters;
  std::map<std::string, std::string> remappings;
  std::map<std::string, QosProfile> qos_overrides;
  spdlog::level::level_enum log_level = spdlog::level::info;
  bool respawn = false;        // for its whole process: components of one process agree
  double respawn_delay = 0.0;  // seconds
  SourceLocation where;
};

struct LaunchDescription {
  std::string file;
  std::optional<int32_t> domain_id;
  unsigned threads = 2;
  std::vector<ComponentSpec> components;

  // The distinct process names, in order of first appearance ("" is the launching process).
  std::vector<std::string> processes() const;
  std::vector<const ComponentSpec*> components_of(const std::string& process) const;
  // Whether a process that ends is started again, and after how long (its components' setting).
  bool respawns(const std::string& process) const;
  double respawn_delay(const std::string& process) const;
  NodeOptions node_options(const ComponentSpec& spec, std::shared_ptr<Context> context) const;
  // A command-line override, "COMPONENT.KEY:=VALUE" (lookout_container --set camera.rate:=10),
  // for every component of that name (one per namespace, as several robots have). Throws
  // LaunchError naming the argument and the file when no component has that name, and
  // ParameterError when the argument is not key:=value.
  void set_parameter(const std::string& argument);
};

// Throws LaunchError. `known_class` (optional) checks class names up front.
LaunchDescription load_launch_file(const std::string& path,
                                   const std::function<bool(const std::string&)>& known_class = {});
LaunchDescription parse_launch(const std::string& text, const std::string& file,
                               const std::function<bool(const std::string&)>& known_class = {});

// Parses a QoS override: a profile name or {profile, reliability, durability, history, depth}.
QosProfile parse_qos(const YAML::Node& node, const std::string& where);

}  // namespace lookout::runtime
