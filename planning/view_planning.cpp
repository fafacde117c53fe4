#include "planning/view_planning.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace lookout::planning {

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

namespace {

// Per room of `rooms`, whether `ids` (the problem's `what`) names it; `all` when `ids` is empty.
std::vector<bool> named_rooms(const RoomSegmentation& rooms, const std::vector<int>& ids, bool all,
                              const std::string& what) {
  const std::size_t n = rooms.rooms.size();
  std::vector<bool> out(n, all && ids.empty());
  for (int r : ids) {
    if (r < 0 || static_cast<std::size_t>(r) >= n) {
      throw std::invalid_argument(
          "planning problem: " + what + " " + std::to_string(r) + " is not in the graph (" +
          (n == 1 ? std::string("room 0 only") : "rooms 0 to " + std::to_string(n - 1)) + ")");
    }
    out[static_cast<std::size_t>(r)] = true;
  }
  return out;
}

constexpr int kLocationBits = 40;

std::uint64_t searched_key(std::size_t object, std::size_t location) {
  return (static_cast<std::uint64_t>(object) << kLocationBits) | location;
}

}  // namespace

std::vector<bool> rooms_to_search(const RoomSegmentation& rooms, const PlanningProblem& problem) {
  return named_rooms(rooms, problem.rooms, true, "room");
}

SearchedPairs::SearchedPairs(const std::vector<ObjectCellPair>& searched, std::size_t objects) {
  for (const ObjectCellPair& p : searched) {
    if (p.object < 0 || static_cast<std::size_t>(p.object) >= objects)
      throw std::invalid_argument("planning problem: a searched pair names object " +
                                  std::to_string(p.object) + " of " + std::to_string(objects));
    if (p.cell >> kLocationBits)
      throw std::invalid_argument("planning problem: a searched pair names location " +
                                  std::to_string(p.cell) + ", beyond 2^40");
    ++times_[searched_key(static_cast<std::size_t>(p.object), p.cell)];
  }
}

bool SearchedPairs::cover(const RoomSight& sight, std::size_t object, std::size_t c,
                          int views_per_pair) const {
  if (times_.empty()) return false;
  std::vector<std::size_t> at;
  sight.locations(object, c, at);
  return !at.empty() && std::all_of(at.begin(), at.end(), [&](std::size_t l) {
    const auto it = times_.find(searched_key(object, l));
    return it != times_.end() && it->second >= views_per_pair;
  });
}

PlanSetup set_up(const PlanningProblem& problem) {
  validate(problem.graph, problem.map);
  PlanSetup s{GraphIndex(problem.graph), {}, {}, 0, {}, {}, {}};
  s.rooms = split_rooms(s.graph);
  for (std::size_t n = 0; n < s.graph.size(); ++n) s.node_ids.push_back(s.graph.node(n).id);
  s.start = start_index(s.graph, problem);
  s.searched = rooms_to_search(s.rooms, problem);
  s.finished = named_rooms(s.rooms, problem.finished_rooms, false, "finished room");
  s.searched_pairs = SearchedPairs(problem.searched, problem.objects.size());
  return s;
}

PlanSetup begin_cover_plan(const PlanningProblem& problem, const PlannerOptions& options,
                           CoverPlan& out) {
  options.validate();
  PlanSetup setup = set_up(problem);
  out.rooms = setup.rooms;
  out.node_ids = setup.node_ids;
  out.constraints = compute_constraints(problem.objects, options);
  return setup;
}

std::vector<RoomStats> room_stats(const RoomSegmentation& rooms) {
  std::vector<RoomStats> stats(rooms.rooms.size());
  for (const Room& room : rooms.rooms) {
    stats[static_cast<std::size_t>(room.id)].room = room.id;
    stats[static_cast<std::size_t>(room.id)].nodes = static_cast<int>(room.nodes.size());
  }
  return stats;
}

std::vector<bool> first_pass(const SetCoverResult& cover, std::size_t pairs) {
  SetCoverInstance once{pairs, cover.contributed, 1};
  const SetCoverResult first = prune_redundant(once, lazy_greedy_cover(once));
  std::vector<bool> in_first(cover.chosen.size(), false);
  for (std::size_t k : first.chosen) in_first[k] = true;
  return in_first;
}

ViewPlan assemble_plan(const GraphIndex& graph, RoomNodeViews views_by_node, std::size_t start,
                       const std::vector<ObjectModel>& objects, std::vector<RoomStats> stats,
                       std::vector<ObjectCellPair> uncovered) {
  const std::size_t n_rooms = views_by_node.size();
  int last_pass = 1;
  for (std::size_t r = 0; r < n_rooms; ++r) {
    if (r < stats.size()) stats[r].nodes_used = static_cast<int>(views_by_node[r].size());
    for (auto& [node, vs] : views_by_node[r]) {
      if (r < stats.size()) stats[r].searches += static_cast<int>(vs.size());
      // Sweep the pan once per node and pass: by pan, then tilt.
      std::stable_sort(vs.begin(), vs.end(), [](const View& a, const View& b) {
        return a.pass != b.pass ? a.pass < b.pass
               : a.pan != b.pan ? a.pan < b.pan
                                : a.tilt < b.tilt;
      });
      for (const View& v : vs) last_pass = std::max(last_pass, v.pass);
    }
  }
  // Each pass visits its rooms and nodes in the one order, the next from where the last ended.
  std::vector<View> ordered;
  std::vector<int> room_order;
  std::size_t from = start;
  for (int pass = 1; pass <= last_pass; ++pass) {
    std::vector<std::vector<std::size_t>> to_visit(n_rooms);
    for (std::size_t r = 0; r < n_rooms; ++r) {
      for (const auto& [node, vs] : views_by_node[r]) {
        // A node without views stays in pass 1's order, as it always was.
        if ((pass == 1 && vs.empty()) ||
            std::any_of(vs.begin(), vs.end(), [&](const View& v) { return v.pass == pass; }))
          to_visit[r].push_back(node);
      }
    }
    for (const RoomVisit& visit : order_visits(graph, to_visit, from)) {
      if (std::find(room_order.begin(), room_order.end(), visit.room) == room_order.end())
        room_order.push_back(visit.room);
      for (std::size_t node : visit.nodes) {
        for (View& v : views_by_node[visit.room][node]) {
          if (v.pass == pass) ordered.push_back(std::move(v));
        }
        from = node;
      }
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

int offered_direction(const std::vector<int>& directions, int n_directions,
                      std::optional<double> bearing) {
  const std::size_t n = directions.size();
  // The run may wrap past direction 0: it starts where a direction does not follow the previous.
  std::size_t start = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const int prev = directions[(k + n - 1) % n];
    if (n == 1 || (directions[k] - prev + n_directions) % n_directions != 1) {
      start = k;
      break;
    }
  }
  const int upper = directions[(start + n / 2) % n];
  if (n % 2 == 1 || !bearing) return upper;
  const int lower = directions[(start + n / 2 - 1) % n];
  auto off = [&](int dir) {
    return std::abs(wrap_angle(*bearing - candidate_pan(dir, n_directions)));
  };
  return off(lower) < off(upper) ? lower : upper;
}

CandidateViews offer_views(const std::vector<std::size_t>& nodes, std::size_t objects,
                           const RoomSight& sight, const PlannerOptions& options,
                           std::vector<ObjectCellPair>* pairs, const PairFilter& left_out) {
  const int n_dir = options.pan_directions;
  const std::size_t n_cells = sight.cells();
  if (objects * n_cells > 0xffffffffULL)
    throw std::invalid_argument("candidate views: too many (object, cell) pairs for 32-bit ids");
  std::vector<bool> to_cover(objects * n_cells);  // object-major
  for (std::size_t o = 0; o < objects; ++o)
    for (std::size_t c = 0; c < n_cells; ++c)
      to_cover[o * n_cells + c] = sight.exists(o, c) && !(left_out && left_out(o, c));
  if (pairs) {
    pairs->clear();
    for (std::size_t o = 0; o < objects; ++o)
      for (std::size_t c = 0; c < n_cells; ++c)
        if (to_cover[o * n_cells + c]) pairs->push_back({static_cast<int>(o), c});
  }
  CandidateViews out;
  std::vector<std::vector<std::uint32_t>> per_dir(n_dir);
  std::vector<int> dirs;
  for (std::size_t node : nodes) {
    for (auto& ids : per_dir) ids.clear();
    std::uint32_t id = 0;  // counts existing pairs in the order `pairs` lists them
    for (std::size_t o = 0; o < objects; ++o) {
      for (std::size_t c = 0; c < n_cells; ++c) {
        if (!to_cover[o * n_cells + c]) continue;
        dirs.clear();
        std::optional<double> bearing;
        sight.seen_in(node, o, c, dirs, bearing);
        if (!dirs.empty() && options.views_per_pair > 1) {
          per_dir[offered_direction(dirs, n_dir, bearing)].push_back(id);
        } else {
          for (int dir : dirs) per_dir[dir].push_back(id);
        }
        ++id;
      }
    }
    for (int dir = 0; dir < n_dir; ++dir) {
      if (per_dir[dir].empty()) continue;
      out.views.push_back({node, dir, candidate_pan(dir, n_dir)});
      out.pairs.push_back(per_dir[dir]);
    }
  }
  return out;
}

ViewPlan plan_rooms(const PlanSetup& setup, const std::vector<ObjectModel>& objects,
                    const PlannerOptions& options, const SetCoverSolver& solver,
                    const SightOfRoom& sight_of) {
  RoomNodeViews views_by_node(setup.rooms.rooms.size());
  std::vector<RoomStats> stats = room_stats(setup.rooms);
  std::vector<ObjectCellPair> uncovered;
  std::vector<bool> held(objects.size(), false);  // by a view of a room not finished
  // Plans `room` for the pairs not searched yet, of the objects `wanted` lets through (all when
  // null).
  auto plan_room = [&](const Room& room, const std::vector<bool>* wanted) {
    const auto t0 = std::chrono::steady_clock::now();
    RoomStats& st = stats[static_cast<std::size_t>(room.id)];
    const std::unique_ptr<RoomSight> sight = sight_of(room);
    st.area = sight->area();
    std::vector<ObjectCellPair> pair_of;  // cover id -> (object, room cell)
    const PairFilter left_out = [&](std::size_t o, std::size_t c) {
      return (wanted && !(*wanted)[o]) ||
             setup.searched_pairs.cover(*sight, o, c, options.views_per_pair);
    };
    CandidateViews cands =
        offer_views(room.nodes, objects.size(), *sight, options, &pair_of, left_out);
    const SetCoverInstance inst{pair_of.size(), std::move(cands.pairs), options.views_per_pair};
    SetCoverResult cover = solver(inst);
    if (options.improve_by_swaps)
      cover = improve_by_swaps(inst, cover);
    else if (options.prune_redundant_views)
      cover = prune_redundant(inst, cover);
    st.candidate_views = static_cast<int>(cands.views.size());
    st.pairs = static_cast<int>(inst.num_elements);
    auto in_plan = [&](const ObjectCellPair& p) {
      return ObjectCellPair{p.object, sight->cell_id(p.cell)};
    };
    const std::vector<bool> in_first = options.second_pass && options.views_per_pair > 1
                                           ? first_pass(cover, inst.num_elements)
                                           : std::vector<bool>(cover.chosen.size(), true);
    for (std::size_t k = 0; k < cover.chosen.size(); ++k) {
      const CandidateViews::Candidate& cand = cands.views[cover.chosen[k]];
      std::vector<ObjectCellPair> pairs;
      for (std::uint32_t id : cover.contributed[k]) {
        pairs.push_back(pair_of[id]);
        held[static_cast<std::size_t>(pair_of[id].object)] = true;
      }
      auto& at_node = views_by_node[static_cast<std::size_t>(room.id)][cand.node];
      for (const Shot& shot : sight->shots(cand.node, cand.pan, pairs)) {
        View v;
        v.node_id = setup.node_ids[cand.node];
        v.room = room.id;
        v.pan = cand.pan;
        v.tilt = shot.tilt;
        v.tilt_view = shot.tilt_view;
        v.pass = in_first[k] ? 1 : 2;
        for (std::size_t q : shot.pairs) {
          v.pairs.push_back(in_plan(pairs[q]));
          v.objects.push_back(pairs[q].object);
          v.reach.push_back(
              sight->reach(cand.node, static_cast<std::size_t>(pairs[q].object), pairs[q].cell));
        }
        if (v.tilt_view) ++st.tilt_views;
        at_node.push_back(std::move(v));
      }
    }
    for (std::uint32_t id : cover.uncovered) uncovered.push_back(in_plan(pair_of[id]));
    st.uncovered_pairs = static_cast<int>(cover.uncovered.size());
    st.plan_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  for (const Room& room : setup.rooms.rooms) {
    const auto r = static_cast<std::size_t>(room.id);
    if (setup.searched[r] && !setup.finished[r]) plan_room(room, nullptr);
  }
  // A repair never sends the robot back into a finished room for an object that a room still to
  // search can hold.
  std::vector<bool> only_finished(objects.size());
  for (std::size_t o = 0; o < objects.size(); ++o) only_finished[o] = !held[o];
  if (std::find(only_finished.begin(), only_finished.end(), true) != only_finished.end()) {
    for (const Room& room : setup.rooms.rooms) {
      const auto r = static_cast<std::size_t>(room.id);
      if (setup.searched[r] && setup.finished[r]) plan_room(room, &only_finished);
    }
  }
  return assemble_plan(setup.graph, std::move(views_by_node), setup.start, objects,
                       std::move(stats), std::move(uncovered));
}

bool looks_meet(const LookWedge& a, const LookWedge& b, double margin, double max_range,
                double step) {
  const double a_range = std::min(a.range, max_range);
  const double b_range = std::min(b.range, max_range);
  const double apart = std::hypot(b.x - a.x, b.y - a.y);
  // No point of `a` within b's range: beyond that distance from b, along any ray of a.
  const double until = std::min(a_range, apart + b_range);
  if (apart > a_range + b_range) return false;
  const double a_half = a.half_fov + margin;
  const double b_half = b.half_fov + margin;
  const double max_gap = 5.0 * std::numbers::pi / 180.0;
  const int rays = std::max(1, static_cast<int>(std::ceil(2.0 * a_half / max_gap))) + 1;
  for (int k = 0; k < rays; ++k) {
    const double bearing = a.pan - a_half + 2.0 * a_half * k / (rays - 1);
    const double dx = std::cos(bearing);
    const double dy = std::sin(bearing);
    for (double t = 0.0; t <= until + 1e-9; t += step) {
      const double px = a.x + t * dx - b.x;
      const double py = a.y + t * dy - b.y;
      const double r = std::hypot(px, py);
      if (r > b_range) continue;
      if (r < 1e-9 ||
          std::fabs(std::remainder(std::atan2(py, px) - b.pan, 2.0 * std::numbers::pi)) <= b_half)
        return true;
    }
  }
  return false;
}

}  // namespace lookout::planning
