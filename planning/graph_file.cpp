#include "planning/graph_file.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace lookout::planning {

GraphSection read_graph_section(const common::YamlReader& r, const YAML::Node& root) {
  GraphSection out;
  const YAML::Node nodes = r.list(root, "nodes", "", true);
  if (nodes.size() == 0) r.fail(nodes, "nodes", "needs at least one node");
  std::set<int> node_ids;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const YAML::Node n = nodes[i];
    const std::string path = "nodes[" + std::to_string(i) + "]";
    r.allow_keys(n, path, {"id", "position", "door"});
    NavigationNode node;
    node.id = r.integer(r.require(n, "id", path), common::join_key(path, "id"));
    if (!node_ids.insert(node.id).second) {
      r.fail(n["id"], common::join_key(path, "id"),
             "node id " + std::to_string(node.id) + " is used twice");
    }
    const auto p =
        r.numbers(r.require(n, "position", path), common::join_key(path, "position"), 2, 2);
    node.x = p[0];
    node.y = p[1];
    if (n["door"]) node.is_door = r.boolean(n["door"], common::join_key(path, "door"));
    out.graph.nodes.push_back(node);
    out.node_yaml.push_back(n);
  }

  const YAML::Node edges = r.list(root, "edges", "", false);
  std::set<std::pair<int, int>> edge_set;
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const YAML::Node n = edges[i];
    const std::string key = "edges[" + std::to_string(i) + "]";
    if (!n.IsSequence() || n.size() != 2) r.fail(n, key, "must be a pair of node ids [a, b]");
    const NavigationEdge e{r.integer(n[0], key + "[0]"), r.integer(n[1], key + "[1]")};
    for (int id : {e.from, e.to}) {
      if (!node_ids.count(id)) r.fail(n, key, "node " + std::to_string(id) + " does not exist");
    }
    if (e.from == e.to) r.fail(n, key, "edge joins node " + std::to_string(e.from) + " to itself");
    if (!edge_set.insert({std::min(e.from, e.to), std::max(e.from, e.to)}).second) {
      r.fail(n, key,
             "edge " + std::to_string(e.from) + "-" + std::to_string(e.to) + " is listed twice");
    }
    out.graph.edges.push_back(e);
    out.edge_yaml.push_back(n);
  }
  return out;
}

NavigationGraph load_graph_file(const std::filesystem::path& path) {
  const common::YamlReader r(path.string());
  const YAML::Node root = common::YamlReader::load_file(path, r);
  r.allow_keys(root, "", {"nodes", "edges"});
  return read_graph_section(r, root).graph;
}

std::string graph_file_text(const NavigationGraph& graph, const std::string& comment) {
  std::ostringstream out;
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) out << "# " << line << "\n";
  // Enough digits that a position read back is the one written, to the micrometre.
  char buf[128];
  out << "nodes:\n";
  for (const auto& n : graph.nodes) {
    std::snprintf(buf, sizeof buf, "  - {id: %d, position: [%.10g, %.10g]%s}\n", n.id, n.x, n.y,
                  n.is_door ? ", door: true" : "");
    out << buf;
  }
  out << "edges:" << (graph.edges.empty() ? " []\n" : "\n");
  for (const auto& e : graph.edges) out << "  - [" << e.from << ", " << e.to << "]\n";
  return out.str();
}

void write_graph_file(const std::filesystem::path& path, const NavigationGraph& graph,
                      const std::string& comment) {
  std::ofstream out(path);
  out << graph_file_text(graph, comment);
  if (!out.good()) throw std::runtime_error("cannot write the graph file " + path.string());
}

}  // namespace lookout::planning
