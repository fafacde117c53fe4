// The navigation graph file (docs/world_format.md, "Navigation graph file"): a graph's `nodes`
// and `edges` with the keys of a world file's graph section, which is read by the same code
// (read_graph_section). `lookout graph --map` writes one; the planner component's `graph_file`
// and `lookout plan --graph` read it.
#pragma once

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <string>
#include <vector>

#include "common/yaml_reader.hpp"
#include "planning/map.hpp"

namespace lookout::planning {

// A graph as read, with the YAML node of each node and edge (to point later errors at them).
struct GraphSection {
  NavigationGraph graph;
  std::vector<YAML::Node> node_yaml;
  std::vector<YAML::Node> edge_yaml;
};

// `nodes` (required, at least one: {id: INT, position: [x, y], door: false}, ids unique) and
// `edges` ([[a, b], ...]: both nodes exist, no self loop, none listed twice) of `root`. Fails
// through `reader` with the file, line and key.
GraphSection read_graph_section(const common::YamlReader& reader, const YAML::Node& root);

// A graph file: the keys `nodes` and `edges` only. Throws common::YamlError naming the file,
// line and key.
NavigationGraph load_graph_file(const std::filesystem::path& path);

// The graph file's text; `comment` (may be empty) becomes its leading comment lines.
std::string graph_file_text(const NavigationGraph& graph, const std::string& comment);

// Writes graph_file_text; throws std::runtime_error when the file cannot be written.
void write_graph_file(const std::filesystem::path& path, const NavigationGraph& graph,
                      const std::string& comment);

}  // namespace lookout::planning
