#include "planning/rooms.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace lookout::planning {

RoomSegmentation split_rooms(const GraphIndex& graph) {
  RoomSegmentation seg;
  seg.room_of_node.assign(graph.size(), -1);
  std::vector<std::size_t> stack;
  for (std::size_t s = 0; s < graph.size(); ++s) {
    if (graph.node(s).is_door || seg.room_of_node[s] != -1) continue;
    Room room{static_cast<int>(seg.rooms.size()), {}};
    seg.room_of_node[s] = room.id;
    stack.push_back(s);
    while (!stack.empty()) {
      const std::size_t u = stack.back();
      stack.pop_back();
      room.nodes.push_back(u);
      for (auto [v, w] : graph.neighbours(u)) {
        (void)w;
        if (graph.node(v).is_door || seg.room_of_node[v] != -1) continue;
        seg.room_of_node[v] = room.id;
        stack.push_back(v);
      }
    }
    std::sort(room.nodes.begin(), room.nodes.end());
    seg.rooms.push_back(std::move(room));
  }
  if (seg.rooms.empty())
    throw std::invalid_argument("navigation graph: every node is a door node, no room remains");
  return seg;
}

int room_of_point(const GraphIndex& graph, const RoomSegmentation& rooms,
                  const Eigen::Vector2d& p) {
  return rooms.room_of_node[graph.nearest_node(p, true)];
}

std::vector<int> assign_features(const LineMap& map, const GraphIndex& graph,
                                 const RoomSegmentation& rooms) {
  std::vector<int> out;
  out.reserve(map.segments.size());
  for (const auto& s : map.segments) {
    double best = std::numeric_limits<double>::infinity();
    int room = -1;
    for (std::size_t n = 0; n < graph.size(); ++n) {
      if (graph.node(n).is_door) continue;
      const double d = distance_to_segment(graph.node(n).position(), s);
      if (d < best) {
        best = d;
        room = rooms.room_of_node[n];
      }
    }
    out.push_back(room);
  }
  return out;
}

std::vector<int> assign_cells(const OccupancyGrid& grid, const GraphIndex& graph,
                              const RoomSegmentation& rooms) {
  // The graph's bucket grid keeps this near linear (brute force is O(cells * nodes)).
  std::vector<int> out(grid.size(), -1);
  for (std::size_t c = 0; c < grid.size(); ++c)
    out[c] = rooms.room_of_node[graph.nearest_node(grid.centre(c), true)];
  return out;
}

std::vector<RoomVisit> order_visits(const GraphIndex& graph,
                                    const std::vector<std::vector<std::size_t>>& nodes_to_visit,
                                    std::size_t start) {
  const std::size_t n_rooms = nodes_to_visit.size();
  std::vector<bool> room_done(n_rooms, false);
  std::vector<std::vector<std::size_t>> rooms_of(graph.size());  // the rooms listing each node
  for (std::size_t r = 0; r < n_rooms; ++r) {
    room_done[r] = nodes_to_visit[r].empty();
    for (std::size_t n : nodes_to_visit[r])
      if (rooms_of[n].empty() || rooms_of[n].back() != r) rooms_of[n].push_back(r);
  }
  // Each search goes only as far as the next node to choose: the nearest room, then the room's
  // nodes (searching the whole graph from every visited node was quadratic in rooms).
  NearestFirst search(graph);
  std::vector<RoomVisit> out;
  std::size_t current = start;
  for (;;) {
    search.start(current);
    // The room holding the nearest node to visit; among equally near ones the lowest-numbered.
    std::size_t best_room = n_rooms;
    double best = std::numeric_limits<double>::infinity();
    while (const auto s = search.next()) {
      if (s->second > best) break;
      for (std::size_t r : rooms_of[s->first]) {
        if (room_done[r]) continue;
        if (s->second < best || r < best_room) {
          best = s->second;
          best_room = r;
        }
      }
    }
    if (best_room == n_rooms) break;
    room_done[best_room] = true;
    RoomVisit visit{static_cast<int>(best_room), {}};
    std::vector<std::size_t> left = nodes_to_visit[best_room];
    while (!left.empty()) {
      for (std::size_t n : left)
        while (!search.settled(n) && search.next()) {
        }
      auto it = std::min_element(left.begin(), left.end(), [&](std::size_t a, std::size_t b) {
        const double da = search.distance(a), db = search.distance(b);
        return da < db || (da == db && a < b);
      });
      if (!std::isfinite(search.distance(*it))) break;
      current = *it;
      visit.nodes.push_back(current);
      left.erase(it);
      search.start(current);
    }
    // Nodes of a room that are unreachable from within it keep their given order.
    visit.nodes.insert(visit.nodes.end(), left.begin(), left.end());
    out.push_back(std::move(visit));
  }
  for (std::size_t r = 0; r < n_rooms; ++r)
    if (!room_done[r]) out.push_back(RoomVisit{static_cast<int>(r), nodes_to_visit[r]});
  return out;
}

std::vector<RoomVisit> order_rooms(const GraphIndex& graph, const RoomSegmentation& rooms,
                                   std::size_t start) {
  std::vector<std::vector<std::size_t>> all;
  for (const auto& r : rooms.rooms) all.push_back(r.nodes);
  return order_visits(graph, all, start);
}

}  // namespace lookout::planning
