#include "planning/view_planning.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>
#include <utility>

namespace lookout::planning {
namespace {

const NavigationGraph& validated(const PlanningProblem& problem) {
  validate(problem.graph, problem.map);
  return problem.graph;
}

}  // namespace

std::size_t start_index(const GraphIndex& graph, const PlanningProblem& problem) {
  if (problem.start_node) {
    if (!graph.contains(*problem.start_node)) {
      throw std::invalid_argument("planning problem: start node " +
                                  std::to_string(*problem.start_node) + " is not in the graph");
    }
    return graph.index_of(*problem.start_node);
  }
  for (std::size_t n = 0; n < graph.size(); ++n) {
    if (!graph.node(n).is_door) return n;
  }
  return 0;
}

std::vector<bool> rooms_to_search(const RoomSegmentation& rooms, const PlanningProblem& problem) {
  const std::size_t n = rooms.rooms.size();
  std::vector<bool> out(n, problem.rooms.empty());
  for (int r : problem.rooms) {
    if (r < 0 || static_cast<std::size_t>(r) >= n) {
      throw std::invalid_argument(
          "planning problem: room " + std::to_string(r) + " is not in the graph (" +
          (n == 1 ? std::string("room 0 only") : "rooms 0 to " + std::to_string(n - 1)) + ")");
    }
    out[static_cast<std::size_t>(r)] = true;
  }
  return out;
}

SearchRooms::SearchRooms(const PlanningProblem& problem)
    : graph(validated(problem)),
      rooms(split_rooms(graph)),
      start(start_index(graph, problem)),
      searched(rooms_to_search(rooms, problem)) {}

std::vector<int> SearchRooms::node_ids() const {
  std::vector<int> out;
  for (std::size_t n = 0; n < graph.size(); ++n) out.push_back(graph.node(n).id);
  return out;
}

ViewPlan plan_rooms(const SearchRooms& search, const std::vector<ObjectModel>& objects,
                    const RoomPlanner& plan_room) {
  const std::size_t n_rooms = search.rooms.rooms.size();
  std::vector<std::map<std::size_t, std::vector<View>>> views_by_node(n_rooms);
  std::vector<RoomStats> stats(n_rooms);
  std::vector<ObjectCellPair> uncovered;
  for (const Room& room : search.rooms.rooms) {
    const auto t0 = std::chrono::steady_clock::now();
    RoomStats& st = stats[room.id];
    st.room = room.id;
    st.nodes = static_cast<int>(room.nodes.size());
    if (!search.searched[static_cast<std::size_t>(room.id)]) continue;
    RoomPlan planned = plan_room(room, st);
    views_by_node[room.id] = std::move(planned.views);
    for (const ObjectCellPair& p : planned.uncovered) uncovered.push_back(p);
    st.plan_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  std::vector<std::vector<std::size_t>> to_visit(n_rooms);
  for (std::size_t r = 0; r < n_rooms; ++r) {
    stats[r].nodes_used = static_cast<int>(views_by_node[r].size());
    for (auto& [node, vs] : views_by_node[r]) {
      to_visit[r].push_back(node);
      stats[r].searches += static_cast<int>(vs.size());
      // Sweep the pan once per node: by pan, then tilt.
      std::stable_sort(vs.begin(), vs.end(), [](const View& a, const View& b) {
        return a.pan != b.pan ? a.pan < b.pan : a.tilt < b.tilt;
      });
    }
  }
  std::vector<View> ordered;
  std::vector<int> room_order;
  for (const RoomVisit& visit : order_visits(search.graph, to_visit, search.start)) {
    room_order.push_back(visit.room);
    for (std::size_t node : visit.nodes) {
      for (View& v : views_by_node[visit.room][node]) ordered.push_back(std::move(v));
    }
  }
  std::vector<std::string> names;
  for (const auto& o : objects) names.push_back(o.name);
  ViewPlan plan(std::move(names), std::move(ordered));
  plan.room_stats = std::move(stats);
  plan.room_order = std::move(room_order);
  plan.uncovered = std::move(uncovered);
  return plan;
}

}  // namespace lookout::planning
