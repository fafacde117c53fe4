#include "planning/map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>
#include <unordered_set>

namespace lookout::planning {

bool BoundingBox::contains(const Eigen::Vector2d& p, double tolerance) const {
  return p.x() >= min.x() - tolerance && p.x() <= max.x() + tolerance &&
         p.y() >= min.y() - tolerance && p.y() <= max.y() + tolerance;
}

BoundingBox LineMap::bounds() const {
  if (segments.empty()) throw std::invalid_argument("line map: no segments, bounds undefined");
  BoundingBox box{segments[0].a, segments[0].a};
  for (const auto& s : segments) {
    for (const auto& p : {s.a, s.b}) {
      box.min = box.min.cwiseMin(p);
      box.max = box.max.cwiseMax(p);
    }
  }
  return box;
}

void validate(const NavigationGraph& graph, const LineMap& map) {
  if (graph.nodes.empty()) throw std::invalid_argument("navigation graph: no nodes");
  for (std::size_t i = 0; i < map.segments.size(); ++i) {
    const auto& s = map.segments[i];
    if (!s.a.allFinite() || !s.b.allFinite())
      throw std::invalid_argument("line map: segment " + std::to_string(i) +
                                  " has a non-finite coordinate");
  }
  std::unordered_set<int> ids;
  const bool check_bounds = !map.segments.empty();
  const BoundingBox box = check_bounds ? map.bounds() : BoundingBox{};
  for (const auto& n : graph.nodes) {
    if (!std::isfinite(n.x) || !std::isfinite(n.y))
      throw std::invalid_argument("navigation graph: node " + std::to_string(n.id) +
                                  " has a non-finite coordinate");
    if (!ids.insert(n.id).second)
      throw std::invalid_argument("navigation graph: duplicate node id " + std::to_string(n.id));
    if (check_bounds && !box.contains(n.position(), 1e-9))
      throw std::invalid_argument(
          "navigation graph: node " + std::to_string(n.id) + " at (" + std::to_string(n.x) + ", " +
          std::to_string(n.y) + ") is outside the map bounds [" + std::to_string(box.min.x()) +
          ", " + std::to_string(box.max.x()) + "] x [" + std::to_string(box.min.y()) + ", " +
          std::to_string(box.max.y()) + "]");
  }
  for (std::size_t i = 0; i < graph.edges.size(); ++i) {
    const auto& e = graph.edges[i];
    for (int end : {e.from, e.to}) {
      if (!ids.count(end))
        throw std::invalid_argument("navigation graph: edge " + std::to_string(i) + " (" +
                                    std::to_string(e.from) + " -> " + std::to_string(e.to) +
                                    ") refers to missing node " + std::to_string(end));
    }
    if (e.from == e.to)
      throw std::invalid_argument("navigation graph: edge " + std::to_string(i) +
                                  " is a self loop on node " + std::to_string(e.from));
  }
}

double distance_to_segment(const Eigen::Vector2d& p, const LineSegment& s) {
  const Eigen::Vector2d d = s.b - s.a;
  const double len2 = d.squaredNorm();
  if (len2 <= 0.0) return (p - s.a).norm();
  const double t = std::clamp((p - s.a).dot(d) / len2, 0.0, 1.0);
  return (p - (s.a + t * d)).norm();
}

GraphIndex::GraphIndex(const NavigationGraph& graph)
    : nodes_(graph.nodes), adjacency_(graph.nodes.size()) {
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    if (!by_id_.emplace(nodes_[i].id, i).second)
      throw std::invalid_argument("navigation graph: duplicate node id " +
                                  std::to_string(nodes_[i].id));
  }
  for (const auto& e : graph.edges) {
    const std::size_t a = index_of(e.from);
    const std::size_t b = index_of(e.to);
    const double len = (nodes_[a].position() - nodes_[b].position()).norm();
    adjacency_[a].emplace_back(b, len);
    adjacency_[b].emplace_back(a, len);
  }
  std::vector<Eigen::Vector2d> all, rooms;
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    all.push_back(nodes_[i].position());
    if (nodes_[i].is_door) continue;
    rooms.push_back(nodes_[i].position());
    room_nodes_.push_back(i);
  }
  all_nodes_ = NearestPointIndex(std::move(all));
  room_node_index_ = NearestPointIndex(std::move(rooms));
}

std::size_t GraphIndex::index_of(int id) const {
  auto it = by_id_.find(id);
  if (it == by_id_.end())
    throw std::out_of_range("navigation graph: no node with id " + std::to_string(id));
  return it->second;
}

std::vector<double> GraphIndex::path_distances(std::size_t source) const {
  NearestFirst search(*this);
  search.start(source);
  std::vector<double> dist(nodes_.size(), std::numeric_limits<double>::infinity());
  while (const auto s = search.next()) dist[s->first] = s->second;
  return dist;
}

std::vector<std::size_t> GraphIndex::shortest_path(std::size_t from, std::size_t to) const {
  // A settled node's path is final: the search stops at `to`.
  NearestFirst search(*this);
  search.start(from);
  while (!search.settled(to) && search.next()) {
  }
  if (!search.settled(to)) return {};
  std::vector<std::size_t> path{to};
  while (path.back() != from) path.push_back(search.previous(path.back()));
  std::reverse(path.begin(), path.end());
  return path;
}

NearestFirst::NearestFirst(const GraphIndex& graph)
    : graph_(graph),
      dist_(graph.size(), std::numeric_limits<double>::infinity()),
      previous_(graph.size(), 0),
      settled_(graph.size(), 0) {}

void NearestFirst::start(std::size_t source) {
  for (std::size_t n : reached_) {
    dist_[n] = std::numeric_limits<double>::infinity();
    settled_[n] = 0;
  }
  reached_.clear();
  queue_ = {};
  dist_[source] = 0.0;
  previous_[source] = source;
  reached_.push_back(source);
  queue_.emplace(0.0, source);
}

std::optional<std::pair<std::size_t, double>> NearestFirst::next() {
  while (!queue_.empty()) {
    const auto [d, u] = queue_.top();
    queue_.pop();
    if (d > dist_[u] || settled_[u]) continue;
    settled_[u] = 1;
    for (const auto& [v, w] : graph_.neighbours(u)) {
      if (d + w < dist_[v]) {
        if (!std::isfinite(dist_[v])) reached_.push_back(v);
        dist_[v] = d + w;
        previous_[v] = u;
        queue_.emplace(dist_[v], v);
      }
    }
    return std::pair{u, d};
  }
  return std::nullopt;
}

double NearestFirst::distance(std::size_t n) const {
  return settled_[n] ? dist_[n] : std::numeric_limits<double>::infinity();
}

std::size_t GraphIndex::nearest_node(const Eigen::Vector2d& p, bool skip_doors) const {
  const NearestPointIndex& index = skip_doors ? room_node_index_ : all_nodes_;
  const std::size_t i = index.nearest(p);
  if (i == index.size())
    throw std::invalid_argument("navigation graph: no non-door node to assign a point to");
  // The room nodes keep the graph's order, so the lowest index among ties stays the lowest.
  return skip_doors ? room_nodes_[i] : i;
}

}  // namespace lookout::planning
