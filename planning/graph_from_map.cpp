#include "planning/graph_from_map.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace lookout::planning {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Felzenszwalb and Huttenlocher's exact 1D squared distance transform of f (in place).
void distance_1d(std::vector<double>& f) {
  const int n = static_cast<int>(f.size());
  std::vector<double> d(n), z(n + 1);
  std::vector<int> v(n);
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[q] == kInf) continue;
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -kInf;
      z[1] = kInf;
      continue;
    }
    double s;
    while (true) {
      const int p = v[k];
      s = ((f[q] + q * static_cast<double>(q)) - (f[p] + p * static_cast<double>(p))) /
          (2.0 * (q - p));
      if (s <= z[k] && k > 0) {
        --k;
      } else {
        break;
      }
    }
    if (s <= z[k]) {  // k == 0 and the new parabola hides the only one
      v[0] = q;
      z[0] = -kInf;
      z[1] = kInf;
      continue;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInf;
  }
  if (k < 0) return;  // no source on this line: all stay infinite
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[j + 1] < q) ++j;
    const double dq = q - v[j];
    d[q] = dq * dq + f[v[j]];
  }
  f = std::move(d);
}

// The eight neighbours of a cell, as (di, dj).
constexpr int kNeighbours[8][2] = {{1, 0}, {-1, 0}, {0, 1},  {0, -1},
                                   {1, 1}, {-1, 1}, {1, -1}, {-1, -1}};

struct Builder {
  const OccupancyGrid& map;
  GraphFromMapOptions o;
  double edge_length = 0;
  std::vector<double> clear;
  std::vector<char> nav;   // clearance >= robot_radius
  std::vector<int> label;  // room of each navigable cell, -1 elsewhere
  int rooms = 0;

  struct Node {
    std::size_t cell = 0;
    int room = -1;              // -1 for doors
    int between[2] = {-1, -1};  // a door's two rooms
  };
  std::vector<Node> nodes;
  std::vector<int> node_at;  // node index of each cell, -1
  std::vector<std::pair<int, int>> edges;
  std::vector<std::vector<int>> adjacent;

  Builder(const OccupancyGrid& m, const GraphFromMapOptions& opt) : map(m), o(opt) {
    edge_length = o.max_edge_length > 0 ? o.max_edge_length : 1.5 * o.spacing;
  }

  // The 4 (sides) or 8 (and corners) neighbours of a cell. Navigable space is 4-connected: a
  // step between side neighbours is a segment through those two cells only.
  template <typename F>
  void for_neighbours(std::size_t c, F&& f, int count = 4) const {
    const int i = map.column(c), j = map.row(c);
    for (int k = 0; k < count; ++k) {
      const auto& d = kNeighbours[k];
      if (map.in_bounds(i + d[0], j + d[1])) f(map.index(i + d[0], j + d[1]));
    }
  }

  // Connected components (`connectivity` 4 or 8) of the cells where `in` holds; -1 elsewhere.
  // Numbered in raster order.
  template <typename In>
  int components(In&& in, std::vector<int>& out, int connectivity = 4) const {
    out.assign(map.size(), -1);
    int count = 0;
    std::vector<std::size_t> stack;
    for (std::size_t c = 0; c < map.size(); ++c) {
      if (!in(c) || out[c] >= 0) continue;
      out[c] = count;
      stack.push_back(c);
      while (!stack.empty()) {
        const std::size_t x = stack.back();
        stack.pop_back();
        for_neighbours(
            x,
            [&](std::size_t n) {
              if (in(n) && out[n] < 0) {
                out[n] = count;
                stack.push_back(n);
              }
            },
            connectivity);
      }
      ++count;
    }
    return count;
  }

  // Seeds rooms at the open areas and floods the navigable space from them by falling clearance.
  std::size_t split() {
    const double open = o.door_width / 2.0;
    std::vector<int> core, region;
    const int cores = components([&](std::size_t c) { return nav[c] && clear[c] >= open; }, core);
    const int regions = components([&](std::size_t c) { return nav[c] != 0; }, region);
    // Pockets the robot cannot do anything in (free specks the laser saw past furniture) are
    // left out: they would be rooms of their own, unreachable from the rest.
    std::vector<std::size_t> region_cells(regions, 0);
    for (std::size_t c = 0; c < map.size(); ++c)
      if (region[c] >= 0) ++region_cells[region[c]];
    const double cell_area = map.resolution() * map.resolution();
    std::vector<int> kept(regions, -1);
    int kept_count = 0;
    for (int r = 0; r < regions; ++r)
      if (region_cells[r] * cell_area >= o.min_region_area) kept[r] = kept_count++;
    for (std::size_t c = 0; c < map.size(); ++c) {
      if (region[c] < 0) continue;
      region[c] = kept[region[c]];
      if (region[c] < 0) {
        nav[c] = 0;
        core[c] = -1;
      }
    }
    std::vector<std::size_t> area(cores, 0);
    for (std::size_t c = 0; c < map.size(); ++c)
      if (core[c] >= 0) ++area[core[c]];
    std::vector<int> room_of_core(cores, -1);
    label.assign(map.size(), -1);
    using Item = std::pair<double, long long>;  // clearance, -cell: larger first, then raster
    std::priority_queue<Item> queue;
    for (std::size_t c = 0; c < map.size(); ++c) {
      if (core[c] < 0 || area[core[c]] * cell_area < o.min_room_area) continue;
      if (room_of_core[core[c]] < 0) room_of_core[core[c]] = rooms++;
      label[c] = room_of_core[core[c]];
      queue.push({clear[c], -static_cast<long long>(c)});
    }
    // A region without open area is one room, seeded at its widest cell.
    std::vector<char> seeded(kept_count, 0);
    for (std::size_t c = 0; c < map.size(); ++c)
      if (label[c] >= 0) seeded[region[c]] = 1;
    std::vector<long long> widest(kept_count, -1);
    for (std::size_t c = 0; c < map.size(); ++c) {
      if (region[c] < 0 || seeded[region[c]]) continue;
      long long& w = widest[region[c]];
      if (w < 0 || clear[c] > clear[w]) w = static_cast<long long>(c);
    }
    for (long long w : widest) {
      if (w < 0) continue;
      label[w] = rooms++;
      queue.push({clear[w], -w});
    }
    while (!queue.empty()) {
      const std::size_t c = static_cast<std::size_t>(-queue.top().second);
      queue.pop();
      for_neighbours(c, [&](std::size_t n) {
        if (nav[n] && label[n] < 0) {
          label[n] = label[c];
          queue.push({clear[n], -static_cast<long long>(n)});
        }
      });
    }
    return static_cast<std::size_t>(kept_count);
  }

  int add_node(std::size_t cell, int room) {
    nodes.push_back({cell, room, {-1, -1}});
    adjacent.emplace_back();
    node_at[cell] = static_cast<int>(nodes.size()) - 1;
    return static_cast<int>(nodes.size()) - 1;
  }

  void add_edge(int a, int b) {
    edges.push_back({std::min(a, b), std::max(a, b)});
    adjacent[a].push_back(b);
    adjacent[b].push_back(a);
  }

  bool has_edge(int a, int b) const {
    return std::find(adjacent[a].begin(), adjacent[a].end(), b) != adjacent[a].end();
  }

  // The segment between two cells keeps the robot's clearance and stays in rooms r0 or r1.
  // A segment through a cell corner touches all four cells there, whichever way the grid walk
  // breaks the tie: it is walked also shifted a hair to either side.
  bool clear_segment(std::size_t a, std::size_t b, int r0, int r1) const {
    const Eigen::Vector2d pa = map.centre(a), pb = map.centre(b);
    const Eigen::Vector2d d = pb - pa;
    const double length = d.norm();
    const Eigen::Vector2d side =
        length > 0 ? Eigen::Vector2d(-d.y(), d.x()) * (1e-4 * map.resolution() / length)
                   : Eigen::Vector2d(0, 0);
    for (const Eigen::Vector2d& shift : {Eigen::Vector2d(0, 0), side, Eigen::Vector2d(-side)}) {
      for (std::size_t c : map.traverse(pa + shift, pb + shift)) {
        if (!nav[c] || (label[c] != r0 && label[c] != r1)) return false;
      }
    }
    return true;
  }

  // A door node in the middle of each passage: where two rooms' floods meet, at the cell of
  // largest clearance (ties: nearest the passage's centroid, then raster order).
  void place_doors() {
    std::vector<std::pair<int, int>> pair_of(map.size(), {-1, -1});
    for (std::size_t c = 0; c < map.size(); ++c) {
      if (label[c] < 0) continue;
      for_neighbours(c, [&](std::size_t n) {
        if (label[n] >= 0 && label[n] != label[c] && pair_of[c].first < 0)
          pair_of[c] = {std::min(label[c], label[n]), std::max(label[c], label[n])};
      });
    }
    std::vector<int> passage;
    // The band where two floods meet may run diagonally: its cells touch at corners.
    components([&](std::size_t c) { return pair_of[c].first >= 0; }, passage, 8);
    // Components join cells of different pairs at three-room junctions; split them by pair.
    std::map<std::pair<int, std::pair<int, int>>, std::vector<std::size_t>> cells;
    for (std::size_t c = 0; c < map.size(); ++c)
      if (passage[c] >= 0) cells[{passage[c], pair_of[c]}].push_back(c);
    for (const auto& [key, members] : cells) {
      Eigen::Vector2d centroid(0, 0);
      for (std::size_t c : members) centroid += map.centre(c);
      centroid /= static_cast<double>(members.size());
      std::size_t best = members.front();
      for (std::size_t c : members) {
        const double dc = clear[c] - clear[best];
        if (dc > 1e-9 || (dc > -1e-9 && (map.centre(c) - centroid).squaredNorm() <
                                            (map.centre(best) - centroid).squaredNorm() - 1e-12))
          best = c;
      }
      if (node_at[best] >= 0) continue;
      const int d = add_node(best, -1);
      nodes[d].between[0] = key.second.first;
      nodes[d].between[1] = key.second.second;
    }
  }

  // Nodes on a lattice of `spacing`, each moved to the nearest navigable cell within half a
  // spacing for each room found there; then any cell farther than 0.75 spacing from its room's
  // nodes gets one (narrow corners, corridors the lattice missed).
  void place_room_nodes() {
    const double s = o.spacing, res = map.resolution();
    const Eigen::Vector2d lo = map.origin();
    const Eigen::Vector2d hi = lo + res * Eigen::Vector2d(map.width(), map.height());
    const int reach = static_cast<int>(std::ceil(s / 2 / res));
    std::vector<double> covered(map.size(), kInf);
    auto cover = [&](std::size_t at) {
      const int ci = map.column(at), cj = map.row(at);
      const int r = static_cast<int>(std::ceil(s / res)) + 1;
      for (int j = std::max(0, cj - r); j <= std::min(map.height() - 1, cj + r); ++j)
        for (int i = std::max(0, ci - r); i <= std::min(map.width() - 1, ci + r); ++i) {
          const std::size_t c = map.index(i, j);
          if (label[c] != label[at]) continue;
          covered[c] = std::min(covered[c], (map.centre(c) - map.centre(at)).norm());
        }
    };
    for (double y = lo.y() + s / 2; y < hi.y(); y += s) {
      for (double x = lo.x() + s / 2; x < hi.x(); x += s) {
        const auto at = map.cell_at({x, y});
        if (!at) continue;
        // Nearest navigable cell of each room within reach.
        std::map<int, std::pair<double, std::size_t>> best;
        const int ci = map.column(*at), cj = map.row(*at);
        for (int j = std::max(0, cj - reach); j <= std::min(map.height() - 1, cj + reach); ++j)
          for (int i = std::max(0, ci - reach); i <= std::min(map.width() - 1, ci + reach); ++i) {
            const std::size_t c = map.index(i, j);
            if (label[c] < 0) continue;
            const double d = (map.centre(c) - Eigen::Vector2d(x, y)).norm();
            if (d > s / 2) continue;
            auto it = best.find(label[c]);
            if (it == best.end() || d < it->second.first) best[label[c]] = {d, c};
          }
        for (const auto& [room, pick] : best) {
          if (node_at[pick.second] >= 0 || covered[pick.second] < s / 2) continue;
          add_node(pick.second, room);
          cover(pick.second);
        }
      }
    }
    for (std::size_t c = 0; c < map.size(); ++c) {
      if (label[c] < 0 || covered[c] <= 0.75 * s) continue;
      add_node(c, label[c]);
      cover(c);
    }
  }

  void connect_near_nodes() {
    for (std::size_t a = 0; a < nodes.size(); ++a) {
      for (std::size_t b = a + 1; b < nodes.size(); ++b) {
        const Node &u = nodes[a], &v = nodes[b];
        if ((map.centre(u.cell) - map.centre(v.cell)).norm() > edge_length) continue;
        int r0, r1;
        if (u.room >= 0 && v.room >= 0) {
          if (u.room != v.room) continue;
          r0 = r1 = u.room;
        } else if (u.room < 0 && v.room < 0) {
          continue;  // two doors: rooms link through their own nodes
        } else {
          const Node& door = u.room < 0 ? u : v;
          const int room = u.room < 0 ? v.room : u.room;
          if (door.between[0] != room && door.between[1] != room) continue;
          r0 = door.between[0];
          r1 = door.between[1];
        }
        if (clear_segment(u.cell, v.cell, r0, r1))
          add_edge(static_cast<int>(a), static_cast<int>(b));
      }
    }
  }

  // Breadth-first search from `from` over the cells of room `room` (the start cell may be of
  // another room: a door's) to the nearest cell holding a node that `target` accepts; then
  // nodes along that path wherever the straight segment from the last one would lose
  // clearance or grow too long, joined in a chain. False when no such node is reachable.
  template <typename Target>
  bool connect_by_path(int from, int room, int r1, Target&& target) {
    const std::size_t start = nodes[from].cell;
    std::vector<long long> parent(map.size(), -2);
    std::deque<std::size_t> queue{start};
    parent[start] = -1;
    long long found = -1;
    while (!queue.empty() && found < 0) {
      const std::size_t c = queue.front();
      queue.pop_front();
      if (c != start && node_at[c] >= 0 && target(node_at[c])) {
        found = static_cast<long long>(c);
        break;
      }
      for_neighbours(c, [&](std::size_t n) {
        if (parent[n] == -2 && nav[n] && label[n] == room) {
          parent[n] = static_cast<long long>(c);
          queue.push_back(n);
        }
      });
    }
    if (found < 0) return false;
    std::vector<std::size_t> path;
    for (long long c = found; c >= 0; c = parent[c]) path.push_back(static_cast<std::size_t>(c));
    std::reverse(path.begin(), path.end());
    int anchor = from;
    std::size_t k = 1;
    while (k < path.size()) {
      // Furthest path cell still in straight, clear reach of the anchor.
      std::size_t last = k;
      while (last + 1 < path.size()) {
        const std::size_t next = path[last + 1];
        if ((map.centre(next) - map.centre(nodes[anchor].cell)).norm() > edge_length ||
            !clear_segment(nodes[anchor].cell, next, room, r1))
          break;
        ++last;
      }
      int node = node_at[path[last]];
      if (node < 0) node = add_node(path[last], room);
      if (!has_edge(anchor, node)) add_edge(anchor, node);
      anchor = node;
      k = last + 1;
    }
    return true;
  }

  // Each door reaches a node in both its rooms; each room's nodes are one connected graph.
  void make_connected() {
    const std::size_t door_count = nodes.size();
    for (std::size_t d = 0; d < door_count; ++d) {
      if (nodes[d].room >= 0) continue;
      for (int side : nodes[d].between) {
        bool linked = false;
        for (int n : adjacent[d]) linked = linked || nodes[n].room == side;
        if (linked) continue;
        const int other = nodes[d].between[0] == side ? nodes[d].between[1] : nodes[d].between[0];
        connect_by_path(static_cast<int>(d), side, other,
                        [&](int n) { return nodes[n].room == side; });
      }
    }
    for (int room = 0; room < rooms; ++room) {
      while (true) {
        // Components of the room's own nodes.
        std::vector<int> comp(nodes.size(), -1);
        int first = -1, count = 0;
        for (std::size_t s = 0; s < nodes.size(); ++s) {
          if (nodes[s].room != room || comp[s] >= 0) continue;
          if (first < 0) first = static_cast<int>(s);
          std::vector<int> stack{static_cast<int>(s)};
          comp[s] = count;
          while (!stack.empty()) {
            const int x = stack.back();
            stack.pop_back();
            for (int n : adjacent[x])
              if (nodes[n].room == room && comp[n] < 0) {
                comp[n] = count;
                stack.push_back(n);
              }
          }
          ++count;
        }
        if (count <= 1) break;
        const int c0 = comp[first];
        auto in_other = [&](int n) {
          return nodes[n].room == room && comp[n] >= 0 && comp[n] != c0;
        };
        // From any node of the first component; its floods reach the others (a room is one
        // 8-connected area).
        bool joined = false;
        for (std::size_t s = 0; s < comp.size() && !joined; ++s)
          if (comp[s] == c0) joined = connect_by_path(static_cast<int>(s), room, room, in_other);
        if (!joined) break;  // cannot happen: a flood is connected
      }
    }
  }
};

}  // namespace

void validate(const GraphFromMapOptions& o) {
  auto bad = [](const std::string& what) {
    throw std::invalid_argument("graph from map: " + what);
  };
  if (!(std::isfinite(o.spacing) && o.spacing > 0))
    bad("spacing " + std::to_string(o.spacing) + " m must be > 0");
  if (!(std::isfinite(o.robot_radius) && o.robot_radius >= 0))
    bad("robot_radius " + std::to_string(o.robot_radius) + " m must be >= 0");
  if (!(std::isfinite(o.door_width) && o.door_width > 2 * o.robot_radius))
    bad("door_width " + std::to_string(o.door_width) +
        " m must be more than the robot's width (2 x robot_radius = " +
        std::to_string(2 * o.robot_radius) + " m)");
  if (!(std::isfinite(o.min_room_area) && o.min_room_area >= 0))
    bad("min_room_area " + std::to_string(o.min_room_area) + " m^2 must be >= 0");
  if (!(std::isfinite(o.min_region_area) && o.min_region_area >= 0))
    bad("min_region_area " + std::to_string(o.min_region_area) + " m^2 must be >= 0");
  if (!(std::isfinite(o.max_edge_length) &&
        (o.max_edge_length == 0 || o.max_edge_length >= o.spacing)))
    bad("max_edge_length " + std::to_string(o.max_edge_length) +
        " m must be 0 (1.5 x spacing) or at least spacing");
}

std::vector<double> clearance(const OccupancyGrid& map) {
  // Squared distances in cells on a grid padded by one obstacle cell (the map's edge).
  const int w = map.width() + 2, h = map.height() + 2;
  std::vector<double> d(static_cast<std::size_t>(w) * h, 0.0);
  for (int j = 0; j < map.height(); ++j)
    for (int i = 0; i < map.width(); ++i)
      if (map.state(map.index(i, j)) == CellState::kFree)
        d[static_cast<std::size_t>(j + 1) * w + i + 1] = kInf;
  std::vector<double> line;
  for (int j = 0; j < h; ++j) {
    line.assign(d.begin() + static_cast<long>(j) * w, d.begin() + static_cast<long>(j + 1) * w);
    distance_1d(line);
    std::copy(line.begin(), line.end(), d.begin() + static_cast<long>(j) * w);
  }
  line.resize(h);
  for (int i = 0; i < w; ++i) {
    for (int j = 0; j < h; ++j) line[j] = d[static_cast<std::size_t>(j) * w + i];
    distance_1d(line);
    for (int j = 0; j < h; ++j) d[static_cast<std::size_t>(j) * w + i] = line[j];
  }
  std::vector<double> out(map.size(), 0.0);
  const double res = map.resolution();
  for (int j = 0; j < map.height(); ++j)
    for (int i = 0; i < map.width(); ++i) {
      const double sq = d[static_cast<std::size_t>(j + 1) * w + i + 1];
      if (sq > 0) out[map.index(i, j)] = std::max(0.0, std::sqrt(sq) * res - res / 2);
    }
  return out;
}

MapGraph graph_from_map(const OccupancyGrid& map, const GraphFromMapOptions& options) {
  validate(options);
  if (map.size() == 0) throw std::invalid_argument("graph from map: the map is empty");
  if (options.spacing < map.resolution())
    throw std::invalid_argument("graph from map: spacing " + std::to_string(options.spacing) +
                                " m is below the map's resolution " +
                                std::to_string(map.resolution()) + " m");
  if (map.cells_in_state(CellState::kFree).empty())
    throw std::invalid_argument("graph from map: the map has no free cells");
  Builder b(map, options);
  b.clear = clearance(map);
  b.nav.assign(map.size(), 0);
  bool any = false;
  for (std::size_t c = 0; c < map.size(); ++c) {
    b.nav[c] = map.state(c) == CellState::kFree && b.clear[c] >= options.robot_radius;
    any = any || b.nav[c];
  }
  if (!any)
    throw std::invalid_argument(
        "graph from map: no free cell is robot_radius " + std::to_string(options.robot_radius) +
        " m from occupied and unknown cells (the largest clearance is " +
        std::to_string(*std::max_element(b.clear.begin(), b.clear.end())) + " m)");
  b.node_at.assign(map.size(), -1);
  MapGraph out;
  out.regions = b.split();
  if (out.regions == 0)
    throw std::invalid_argument("graph from map: no navigable region covers min_region_area " +
                                std::to_string(options.min_region_area) + " m^2");
  b.place_doors();
  b.place_room_nodes();
  b.connect_near_nodes();
  b.make_connected();
  out.rooms = static_cast<std::size_t>(b.rooms);
  for (std::size_t k = 0; k < b.nodes.size(); ++k) {
    // Rounded to the micrometre, so that a graph file written with enough digits reads back
    // the very same positions.
    const Eigen::Vector2d p = (map.centre(b.nodes[k].cell) * 1e6).array().round() / 1e6;
    const bool door = b.nodes[k].room < 0;
    out.doors += door;
    out.graph.nodes.push_back({static_cast<int>(k) + 1, p.x(), p.y(), door});
  }
  std::sort(b.edges.begin(), b.edges.end());
  for (const auto& [u, v] : b.edges) out.graph.edges.push_back({u + 1, v + 1});
  return out;
}

}  // namespace lookout::planning
