// Input model of the planner (paper section 2): a metric 2D map of line features and a navigation
// graph of robot-reachable nodes, door nodes marked. Plain structs so that any world loader (the
// simulator's world file, a SLAM map) can fill them. Units: metres, map frame (REP 103).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <queue>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "planning/nearest_point_index.hpp"

namespace lookout::planning {

// One line feature: a wall, a furniture outline. Endpoints in metres, map frame.
struct LineSegment {
  Eigen::Vector2d a{0.0, 0.0};
  Eigen::Vector2d b{0.0, 0.0};
};

// Axis-aligned rectangle in the map frame.
struct BoundingBox {
  Eigen::Vector2d min{0.0, 0.0};
  Eigen::Vector2d max{0.0, 0.0};
  bool contains(const Eigen::Vector2d& p, double tolerance = 0.0) const;
};

// The metric line map. Segments may overlap or be degenerate (a point), as SLAM maps are.
struct LineMap {
  std::vector<LineSegment> segments;
  // Bounding box of all segment endpoints; throws std::invalid_argument if the map is empty.
  BoundingBox bounds() const;
};

// A navigation graph node: a place the robot can reach. `id` is any unique integer (it is how
// edges and plans refer to the node); door nodes separate rooms.
struct NavigationNode {
  int id = 0;
  double x = 0.0;
  double y = 0.0;
  bool is_door = false;
  Eigen::Vector2d position() const { return {x, y}; }
};

// An undirected, traversable connection between two node ids. Its length is the Euclidean
// distance between the nodes.
struct NavigationEdge {
  int from = 0;
  int to = 0;
};

struct NavigationGraph {
  std::vector<NavigationNode> nodes;
  std::vector<NavigationEdge> edges;
};

// Throws std::invalid_argument naming what is wrong: an empty graph, a duplicate node id, an edge
// to a missing node, a self loop, a non-finite coordinate, or (when `map` has segments) a node
// outside the map's bounding box.
void validate(const NavigationGraph& graph, const LineMap& map);

// Distance from point p to segment s.
double distance_to_segment(const Eigen::Vector2d& p, const LineSegment& s);

// Index structure over a validated graph: node id <-> position in `nodes`, adjacency lists and
// shortest path distances on the graph (Dijkstra, edge length = Euclidean distance).
class GraphIndex {
 public:
  explicit GraphIndex(const NavigationGraph& graph);

  std::size_t size() const { return nodes_.size(); }
  const NavigationNode& node(std::size_t index) const { return nodes_[index]; }
  // Position in the graph's node list of node `id`; throws std::out_of_range if absent.
  std::size_t index_of(int id) const;
  bool contains(int id) const { return by_id_.count(id) != 0; }
  const std::vector<std::pair<std::size_t, double>>& neighbours(std::size_t index) const {
    return adjacency_[index];
  }
  // Path distances from node `source` (index) to every node; +infinity when unreachable.
  std::vector<double> path_distances(std::size_t source) const;
  // The shortest path from `from` to `to` (indices, both ends included); empty when unreachable.
  std::vector<std::size_t> shortest_path(std::size_t from, std::size_t to) const;
  // Index of the node nearest to p (Euclidean; the lowest index among equally near ones),
  // optionally ignoring door nodes, by a bucket grid (nearest_point_index.hpp). Throws
  // std::invalid_argument if there is no candidate.
  std::size_t nearest_node(const Eigen::Vector2d& p, bool skip_doors) const;

 private:
  std::vector<NavigationNode> nodes_;
  std::unordered_map<int, std::size_t> by_id_;
  std::vector<std::vector<std::pair<std::size_t, double>>> adjacency_;
  // nearest_node's spatial indexes: every node, and the non-door nodes (room_nodes_ maps the
  // latter's positions back to node indices).
  NearestPointIndex all_nodes_, room_node_index_;
  std::vector<std::size_t> room_nodes_;
};

// Dijkstra from one node that goes only as far as its caller asks: nodes come settled, nearest
// first, each with its path distance and its predecessor on its path. Settled distances are
// those of a search of the whole graph (the same order of settling, so the same sums), and a new
// search resets only the nodes the last one reached: ordering a plan's visits searched the whole
// building from every visited node, quadratic in rooms.
class NearestFirst {
 public:
  explicit NearestFirst(const GraphIndex& graph);
  // Starts a new search from `source` (GraphIndex position).
  void start(std::size_t source);
  // The next node settled and its path distance; nullopt once every reachable node is.
  std::optional<std::pair<std::size_t, double>> next();
  bool settled(std::size_t n) const { return settled_[n] != 0; }
  // Path distance of node n once settled; +infinity before.
  double distance(std::size_t n) const;
  // Predecessor of settled node n on its path (the source for the source).
  std::size_t previous(std::size_t n) const { return previous_[n]; }

 private:
  const GraphIndex& graph_;
  std::vector<double> dist_;  // tentative until settled
  std::vector<std::size_t> previous_;
  std::vector<unsigned char> settled_;
  std::vector<std::size_t> reached_;  // nodes whose entries the next start resets
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue_;
};

}  // namespace lookout::planning
