// Generated maps for benchmarks and scale tests: rectangular rooms on a lattice, joined by doors
// (a gap in the shared wall with a door node in it), a lattice of nodes and some furniture per
// room.
#pragma once

#include <algorithm>
#include <random>

#include "planning/grid_planner.hpp"

namespace lookout::planning::testing {

// The paper's objects (book, cup, robot, mouse pad, rice) plus a poster: sizes in metres.
inline std::vector<ObjectModel> paper_objects(std::size_t count) {
  std::vector<ObjectModel> all = {
      {"book", 0.20, 0.25, true, {}, {}, {}, {}},  {"cup", 0.08, 0.10, true, {}, {}, {}, {}},
      {"robot", 0.35, 0.45, true, {}, {}, {}, {}}, {"mousepad", 0.23, 0.19, true, {}, {}, {}, {}},
      {"rice", 0.12, 0.20, true, {}, {}, {}, {}},  {"poster", 0.60, 0.80, true, {}, {}, {}, {}}};
  all.resize(std::min(count, all.size()));
  return all;
}

struct BuildingSpec {
  int rooms_x = 10;
  int rooms_y = 10;
  double room_w = 10.0;
  double room_h = 10.0;
  int nodes_x = 4;  // node lattice per room
  int nodes_y = 3;
  int furniture = 3;  // boxes per room
  bool doors = true;  // door nodes (else one big room)
  unsigned seed = 1;
};

inline PlanningProblem generate_building(const BuildingSpec& s, std::size_t objects) {
  PlanningProblem p;
  p.objects = paper_objects(objects);
  std::mt19937 rng(s.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double door = 1.0;
  auto wall = [&](Eigen::Vector2d a, Eigen::Vector2d b) { p.map.segments.push_back({a, b}); };
  // Vertical walls x = i * w, split by a door gap in the middle of each room's side.
  for (int i = 0; i <= s.rooms_x; ++i) {
    for (int j = 0; j < s.rooms_y; ++j) {
      const double x = i * s.room_w, y0 = j * s.room_h, mid = y0 + s.room_h / 2;
      const bool gap = i > 0 && i < s.rooms_x;
      if (!gap) {
        wall({x, y0}, {x, y0 + s.room_h});
      } else {
        wall({x, y0}, {x, mid - door / 2});
        wall({x, mid + door / 2}, {x, y0 + s.room_h});
      }
    }
  }
  for (int j = 0; j <= s.rooms_y; ++j) {
    for (int i = 0; i < s.rooms_x; ++i) {
      const double y = j * s.room_h, x0 = i * s.room_w, mid = x0 + s.room_w / 2;
      const bool gap = j > 0 && j < s.rooms_y;
      if (!gap) {
        wall({x0, y}, {x0 + s.room_w, y});
      } else {
        wall({x0, y}, {mid - door / 2, y});
        wall({mid + door / 2, y}, {x0 + s.room_w, y});
      }
    }
  }
  int next_id = 0;
  auto room_node = [&](int i, int j, int a, int b) {
    return (j * s.rooms_x + i) * s.nodes_x * s.nodes_y + b * s.nodes_x + a;
  };
  for (int j = 0; j < s.rooms_y; ++j) {
    for (int i = 0; i < s.rooms_x; ++i) {
      const double x0 = i * s.room_w, y0 = j * s.room_h;
      for (int b = 0; b < s.nodes_y; ++b)
        for (int a = 0; a < s.nodes_x; ++a)
          p.graph.nodes.push_back({room_node(i, j, a, b), x0 + s.room_w * (a + 0.5) / s.nodes_x,
                                   y0 + s.room_h * (b + 0.5) / s.nodes_y, false});
      for (int b = 0; b < s.nodes_y; ++b)
        for (int a = 0; a < s.nodes_x; ++a) {
          if (a + 1 < s.nodes_x)
            p.graph.edges.push_back({room_node(i, j, a, b), room_node(i, j, a + 1, b)});
          if (b + 1 < s.nodes_y)
            p.graph.edges.push_back({room_node(i, j, a, b), room_node(i, j, a, b + 1)});
        }
      for (int f = 0; f < s.furniture; ++f) {
        const double cx = x0 + 1.0 + u(rng) * (s.room_w - 2.0),
                     cy = y0 + 1.0 + u(rng) * (s.room_h - 2.0);
        const double hw = 0.3 + 0.4 * u(rng), hh = 0.3 + 0.4 * u(rng);
        const Eigen::Vector2d c0(cx - hw, cy - hh), c1(cx + hw, cy - hh), c2(cx + hw, cy + hh),
            c3(cx - hw, cy + hh);
        wall(c0, c1);
        wall(c1, c2);
        wall(c2, c3);
        wall(c3, c0);
      }
    }
  }
  next_id = s.rooms_x * s.rooms_y * s.nodes_x * s.nodes_y;
  // Doors: a node in each gap, joined to the nearest node on either side.
  for (int j = 0; j < s.rooms_y; ++j) {
    for (int i = 0; i < s.rooms_x; ++i) {
      if (i + 1 < s.rooms_x) {
        const int id = next_id++;
        p.graph.nodes.push_back({id, (i + 1) * s.room_w, j * s.room_h + s.room_h / 2, s.doors});
        p.graph.edges.push_back({room_node(i, j, s.nodes_x - 1, s.nodes_y / 2), id});
        p.graph.edges.push_back({id, room_node(i + 1, j, 0, s.nodes_y / 2)});
      }
      if (j + 1 < s.rooms_y) {
        const int id = next_id++;
        p.graph.nodes.push_back({id, i * s.room_w + s.room_w / 2, (j + 1) * s.room_h, s.doors});
        p.graph.edges.push_back({room_node(i, j, s.nodes_x / 2, s.nodes_y - 1), id});
        p.graph.edges.push_back({id, room_node(i, j + 1, s.nodes_x / 2, 0)});
      }
    }
  }
  p.start_node = 0;
  return p;
}

// One room of the paper's size range: w x h metres, nodes on an a x b lattice.
inline PlanningProblem generate_room(double w, double h, int a, int b, std::size_t objects,
                                     unsigned seed, int furniture = 2) {
  BuildingSpec s;
  s.rooms_x = s.rooms_y = 1;
  s.room_w = w;
  s.room_h = h;
  s.nodes_x = a;
  s.nodes_y = b;
  s.furniture = furniture;
  s.seed = seed;
  return generate_building(s, objects);
}

}  // namespace lookout::planning::testing
