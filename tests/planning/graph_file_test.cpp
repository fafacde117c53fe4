// planning/graph_file.hpp: a graph written reads back the same; a bad graph file is refused
// naming the file, the line and the key, as world files are (their graph section is read by the
// same code: tests/drivers/world_test.cpp).
#include "planning/graph_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace planning = lookout::planning;
namespace fs = std::filesystem;

namespace {

fs::path write(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / ("graph_file_test_" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / name) << text;
  return dir / name;
}

std::string error_of(const std::string& text) {
  const fs::path p = write("bad.yaml", text);
  try {
    planning::load_graph_file(p);
  } catch (const lookout::common::YamlError& e) {
    return std::string(e.what()).substr(p.string().size());
  }
  return "";
}

}  // namespace

TEST(GraphFile, WrittenGraphReadsBackTheSame) {
  planning::NavigationGraph g;
  g.nodes = {{1, 0.375, -2.125, false}, {2, 1.0 / 3.0, 12345.678901, true}, {7, -4.5, 0.0, false}};
  g.edges = {{1, 2}, {2, 7}};
  const fs::path p = write("graph.yaml", planning::graph_file_text(g, "two lines\nof comment"));
  const planning::NavigationGraph r = planning::load_graph_file(p);
  ASSERT_EQ(r.nodes.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(r.nodes[k].id, g.nodes[k].id);
    EXPECT_NEAR(r.nodes[k].x, g.nodes[k].x, 1e-9);
    EXPECT_NEAR(r.nodes[k].y, g.nodes[k].y, 1e-6);
    EXPECT_EQ(r.nodes[k].is_door, g.nodes[k].is_door);
  }
  ASSERT_EQ(r.edges.size(), 2u);
  EXPECT_EQ(r.edges[1].from, 2);
  EXPECT_EQ(r.edges[1].to, 7);
  // A graph without edges is a graph of one node.
  planning::NavigationGraph one;
  one.nodes = {{3, 1.0, 2.0, false}};
  EXPECT_EQ(
      planning::load_graph_file(write("one.yaml", planning::graph_file_text(one, ""))).nodes.size(),
      1u);
}

TEST(GraphFile, BadFilesNameTheLineAndKey) {
  const std::string head = "nodes:\n  - {id: 1, position: [0, 0]}\n  - {id: 2, position: [1, 0]}\n";
  EXPECT_EQ(error_of(head + "  - {id: 2, position: [2, 0]}\n"),
            ":4: nodes[2].id: node id 2 is used twice");
  EXPECT_EQ(error_of(head + "edges: [[1, 3]]\n"), ":4: edges[0]: node 3 does not exist");
  EXPECT_EQ(error_of(head + "edges:\n  - [1, 1]\n"), ":5: edges[0]: edge joins node 1 to itself");
  EXPECT_EQ(error_of(head + "edges:\n  - [1, 2]\n  - [2, 1]\n"),
            ":6: edges[1]: edge 2-1 is listed twice");
  EXPECT_EQ(error_of("nodes: []\n"), ":1: nodes: needs at least one node");
  EXPECT_NE(error_of(head + "doors: []\n").find("doors"), std::string::npos);
  EXPECT_NE(error_of("nodes:\n  - {id: 1, position: [0]}\n").find(":2: nodes[0].position"),
            std::string::npos);
  EXPECT_NE(
      error_of("nodes:\n  - {id: 1, position: [0, 0], door: maybe}\n").find(":2: nodes[0].door"),
      std::string::npos);
  EXPECT_NE(error_of("edges: []\n").find("nodes: is required"), std::string::npos);
}
