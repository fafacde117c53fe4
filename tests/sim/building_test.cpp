// Generated buildings (issue 25): corridors with offices on them, deterministic per seed, at
// least 3,000 m2 for 100 offices, every office with a doorway and one connected graph; and the
// spatial indexes that keep the simulator linear in their size (drivers/sim/ray_grid.hpp): the
// ray caster and the laser give the same answers with the index as by testing every surface.
#include "drivers/sim/base.hpp"
#include "drivers/sim/laser.hpp"
#include "drivers/sim/octomap_builder.hpp"
#include "drivers/sim/ray_grid.hpp"
#include "drivers/sim/world.hpp"
#include "drivers/sim/world_generator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <optional>
#include <queue>
#include <random>
#include <set>
#include <string>

namespace fs = std::filesystem;
namespace sim = lookout::sim;

namespace {

fs::path work_dir() {
  const fs::path d = fs::path(LOOKOUT_TEST_WORK_DIR);
  fs::create_directories(d);
  return d;
}

sim::World building(std::uint32_t seed, int rooms, int objects,
                    sim::GeneratedWorld* out = nullptr) {
  sim::GeneratorOptions options;
  options.building = true;
  options.objects_file = "b" + std::to_string(seed) + "_" + std::to_string(rooms) + ".objects.yaml";
  const auto g = sim::generate_world(seed, rooms, objects, options);
  const fs::path file =
      work_dir() / ("b" + std::to_string(seed) + "_" + std::to_string(rooms) + ".yaml");
  sim::write_generated_world(g, file, options);
  if (out) *out = g;
  return sim::load_world(file);  // throws WorldError if the file is not a valid world
}

// The base's path search as it was: every edge scanned at every node (the reference).
std::optional<std::vector<int>> linear_shortest_path(const sim::NavGraph& g, int from, int to) {
  std::map<int, double> dist;
  std::map<int, int> prev;
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  dist[from] = 0;
  open.push({0, from});
  while (!open.empty()) {
    const auto [d, id] = open.top();
    open.pop();
    if (d > dist[id]) continue;
    if (id == to) break;
    for (const auto& e : g.edges) {
      if (e.a != id && e.b != id) continue;
      const int other = e.a == id ? e.b : e.a;
      const double nd = d + (g.find(other)->position - g.find(id)->position).norm();
      auto it = dist.find(other);
      if (it == dist.end() || nd < it->second) {
        dist[other] = nd;
        prev[other] = id;
        open.push({nd, other});
      }
    }
  }
  if (!dist.count(to)) return std::nullopt;
  std::vector<int> path{to};
  while (path.back() != from) path.push_back(prev[path.back()]);
  return std::vector<int>(path.rbegin(), path.rend());
}

double area(const sim::GeneratedRoom& r) {
  return (r.max.x() - r.min.x()) * (r.max.y() - r.min.y());
}

}  // namespace

TEST(Building, SameSeedSameBytesOtherSeedOtherBuilding) {
  sim::GeneratorOptions o;
  o.building = true;
  const auto a = sim::generate_world(7, 20, 4, o), b = sim::generate_world(7, 20, 4, o);
  EXPECT_EQ(a.world_yaml, b.world_yaml);
  EXPECT_EQ(a.objects_yaml, b.objects_yaml);
  EXPECT_NE(a.world_yaml, sim::generate_world(8, 20, 4, o).world_yaml);
  // Above the grid's limit the building layout is used without asking.
  EXPECT_FALSE(sim::generate_world(7, sim::kMaxGridRooms + 1, 2).corridors.empty());
  EXPECT_TRUE(sim::generate_world(7, sim::kMaxGridRooms, 2).corridors.empty());
}

TEST(Building, HundredOfficesOnCorridorsCoverThreeThousandSquareMetres) {
  sim::GeneratedWorld g;
  const sim::World w = building(3, 100, 8, &g);
  ASSERT_EQ(g.rooms.size(), 100u);
  ASSERT_FALSE(g.corridors.empty());
  double floor = 0;
  for (const auto& r : g.rooms) floor += area(r);
  for (const auto& c : g.corridors) floor += area(c);
  EXPECT_GE(floor, 3000.0);
  // Every office has a door node on its boundary, so every office opens on a corridor.
  for (const auto& r : g.rooms) {
    bool door = false;
    for (const auto& n : w.graph.nodes) {
      const auto& p = n.position;
      const bool on_edge =
          p.x() >= r.min.x() - 1e-6 && p.x() <= r.max.x() + 1e-6 && p.y() >= r.min.y() - 1e-6 &&
          p.y() <= r.max.y() + 1e-6 &&
          (std::abs(p.x() - r.min.x()) < 1e-6 || std::abs(p.x() - r.max.x()) < 1e-6 ||
           std::abs(p.y() - r.min.y()) < 1e-6 || std::abs(p.y() - r.max.y()) < 1e-6);
      door = door || (n.door && on_edge);
    }
    EXPECT_TRUE(door) << r.name;
  }
  // One connected graph.
  std::map<int, std::vector<int>> adjacent;
  for (const auto& e : w.graph.edges) {
    adjacent[e.a].push_back(e.b);
    adjacent[e.b].push_back(e.a);
  }
  std::set<int> seen{w.graph.nodes.front().id};
  std::vector<int> open{w.graph.nodes.front().id};
  while (!open.empty()) {
    const int n = open.back();
    open.pop_back();
    for (int m : adjacent[n])
      if (seen.insert(m).second) open.push_back(m);
  }
  EXPECT_EQ(seen.size(), w.graph.nodes.size());
  EXPECT_EQ(w.objects.size(), 8u);
}

TEST(RayGrid, NearestHitIsTheLinearScansOnABuilding) {
  const sim::World w = building(5, 12, 4);
  const sim::WorldRayCaster indexed(w, true), linear(w, true, false);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int hits = 0, blocked_same = 0;
  for (int i = 0; i < 4000; ++i) {
    const auto& node = w.graph.nodes[static_cast<std::size_t>(rng() % w.graph.nodes.size())];
    const Eigen::Vector3d o(node.position.x(), node.position.y(), 0.2 + 2.2 * u(rng));
    const double az = 2 * std::numbers::pi * u(rng), el = (u(rng) - 0.5) * std::numbers::pi;
    // Some rays exactly along the axes, as walls on a grid line meet them.
    const Eigen::Vector3d d = i % 10 == 0
                                  ? Eigen::Vector3d(i % 20 == 0 ? 1 : 0, i % 20 ? 1 : 0, 0)
                                  : Eigen::Vector3d(std::cos(el) * std::cos(az),
                                                    std::cos(el) * std::sin(az), std::sin(el));
    const auto a = indexed.first_hit(o, d, 15.0), b = linear.first_hit(o, d, 15.0);
    ASSERT_EQ(a.has_value(), b.has_value()) << i;
    if (a) {
      EXPECT_DOUBLE_EQ(*a, *b) << i;
      ++hits;
    }
    const Eigen::Vector3d to = o + 8.0 * u(rng) * d;
    blocked_same += indexed.segment_blocked(o, to) == linear.segment_blocked(o, to);
  }
  EXPECT_GT(hits, 3800);  // most rays end on a surface within 15 m (not along the spine)
  EXPECT_EQ(blocked_same, 4000);
}

TEST(RayGrid, LaserRangesAreTheNearestSurfaceAtItsHeight) {
  const sim::World w = building(6, 12, 4);
  sim::LaserOptions o = w.laser;
  o.noise_sigma = 0;
  const sim::LaserScanner laser(w, o);
  const sim::WorldRayCaster linear(w, true, false);
  int finite = 0;
  for (std::size_t n = 0; n < w.graph.nodes.size(); n += 7) {
    const auto& p = w.graph.nodes[n].position;
    const double theta = 0.3 * static_cast<double>(n);
    const auto ranges = laser.scan({p.x(), p.y(), theta});
    for (std::size_t i = 0; i < ranges.size(); i += 5) {
      const double angle =
          theta + laser.angle_min() + static_cast<double>(i) * laser.angle_increment();
      const auto t = linear.first_hit({p.x(), p.y(), o.mount_height},
                                      {std::cos(angle), std::sin(angle), 0.0}, o.range_max);
      if (!t) {
        EXPECT_TRUE(std::isinf(ranges[i])) << n << " " << i;
        continue;
      }
      EXPECT_NEAR(ranges[i], *t, 1e-4) << n << " " << i;
      ++finite;
    }
  }
  EXPECT_GT(finite, 100);
}

TEST(RayGrid, EmptyGridAndRaysFromOutside) {
  double best = 5.0;
  std::set<std::uint32_t> tested;
  sim::RayGrid({}).cast({0, 0}, {1, 0}, best, [&](std::uint32_t i) { tested.insert(i); });
  EXPECT_TRUE(tested.empty());
  // One item from x 10 to 11: a ray from far outside reaches it, one pointing away does not.
  const sim::RayGrid grid({{{10, 0}, {11, 1}}});
  best = 100.0;
  grid.cast({-20, 0.5}, {1, 0}, best, [&](std::uint32_t i) { tested.insert(i); });
  EXPECT_EQ(tested, std::set<std::uint32_t>{0});
  tested.clear();
  grid.cast({-20, 0.5}, {-1, 0}, best, [&](std::uint32_t i) { tested.insert(i); });
  EXPECT_TRUE(tested.empty());
  // Nor one that stops short of it.
  best = 25.0;
  grid.cast({-20, 0.5}, {1, 0}, best, [&](std::uint32_t i) { tested.insert(i); });
  EXPECT_TRUE(tested.empty());
}

TEST(RayGrid, NearHoldsEveryItemItsBoxMeetsOnceAscending) {
  // What load_world's geometry checks rely on: every item whose bounds meet the query box is
  // among near()'s, each once and in order, also for boxes partly or wholly outside the grid.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> at(0.0, 40.0), size(0.0, 3.0), query(-5.0, 45.0);
  std::vector<sim::RayGrid::Bounds> items;
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector2d lo(at(rng), at(rng));
    items.push_back({lo, lo + Eigen::Vector2d(size(rng), size(rng) * (i % 3 == 0 ? 0.0 : 1.0))});
  }
  const sim::RayGrid grid(items);
  std::vector<std::uint32_t> near;
  std::size_t met = 0;
  for (int q = 0; q < 500; ++q) {
    const Eigen::Vector2d lo(query(rng), query(rng));
    const sim::RayGrid::Bounds box{lo, lo + Eigen::Vector2d(size(rng), size(rng))};
    grid.near(box, near);
    EXPECT_TRUE(std::is_sorted(near.begin(), near.end()));
    EXPECT_EQ(std::adjacent_find(near.begin(), near.end()), near.end());
    for (std::uint32_t i = 0; i < items.size(); ++i) {
      const auto& b = items[i];
      if (b.max.x() < box.min.x() || b.min.x() > box.max.x() || b.max.y() < box.min.y() ||
          b.min.y() > box.max.y())
        continue;
      ++met;
      EXPECT_TRUE(std::binary_search(near.begin(), near.end(), i)) << "item " << i;
    }
  }
  EXPECT_GT(met, 100u);
  sim::RayGrid({}).near({{0, 0}, {1, 1}}, near);
  EXPECT_TRUE(near.empty());
}

TEST(RayGrid, FarCoordinatesOfAMalformedWorldStayInTheGrid) {
  // A fuzzed world put a node at 7.8e97 m: its cell overflowed int (undefined behaviour, caught
  // by UBSan in the world fuzz target). Far queries clamp to the edge cells, and far items make
  // larger cells, not 10^97 of them; the hits are as without the far item.
  const sim::RayGrid grid({{{10, 0}, {11, 1}}});
  std::vector<std::uint32_t> near;
  grid.near({{7.8e97, 7.8e97}, {7.9e97, 7.9e97}}, near);
  EXPECT_EQ(near, std::vector<std::uint32_t>{0});
  grid.near({{-7.8e97, -1}, {-7.7e97, 1}}, near);
  EXPECT_EQ(near, std::vector<std::uint32_t>{0});
  const sim::RayGrid far({{{10, 0}, {11, 1}}, {{-1e97, 5}, {-1e97, 6}}});
  double best = 100.0;
  std::set<std::uint32_t> tested;
  far.cast({-20, 0.5}, {1, 0}, best, [&](std::uint32_t i) {
    tested.insert(i);
    if (i == 0) best = std::min(best, 30.0);
  });
  EXPECT_TRUE(tested.count(0));
  far.near({{10, 0}, {11, 1}}, near);
  EXPECT_TRUE(std::binary_search(near.begin(), near.end(), 0u));
}

TEST(OctoMapBuild, SweepSpacingSweepsFewerNodesAndEveryRoomStillSeen) {
  const sim::World w = building(4, 6, 2);
  sim::OctoMapBuildOptions every, spaced;
  every.resolution = spaced.resolution = 0.2;
  every.angular_step_deg = spaced.angular_step_deg = 3.0;
  spaced.sweep_spacing = 4.0;
  sim::OctoMapBuildStats a, b;
  const auto full = sim::build_octomap(w, every, &a);
  const auto few = sim::build_octomap(w, spaced, &b);
  EXPECT_EQ(a.sweeps, w.graph.nodes.size());
  EXPECT_LT(b.sweeps, a.sweeps / 2);
  // Every node's own spot is known free in the spaced map: no room left unmapped.
  for (const auto& n : w.graph.nodes) {
    const auto* leaf = few->search(n.position.x(), n.position.y(), w.camera.mount_height);
    ASSERT_NE(leaf, nullptr) << n.id;
    EXPECT_FALSE(few->isNodeOccupied(leaf)) << n.id;
  }
  EXPECT_THROW(
      {
        spaced.sweep_spacing = -1;
        sim::build_octomap(w, spaced);
      },
      std::invalid_argument);
}

TEST(BasePathSearch, SamePathsAsScanningEveryEdge) {
  sim::World w = building(9, 12, 2);
  // An island the base cannot reach: no path to it, as before.
  w.graph.nodes.push_back({100000, {500, 500}, false});
  const sim::SimBase base(w, w.base);
  std::mt19937 rng(3);
  for (int i = 0; i < 300; ++i) {
    const int from = w.graph.nodes[rng() % w.graph.nodes.size()].id;
    const int to = w.graph.nodes[rng() % w.graph.nodes.size()].id;
    EXPECT_EQ(base.shortest_path(from, to), linear_shortest_path(w.graph, from, to))
        << from << " -> " << to;
  }
  EXPECT_FALSE(base.shortest_path(w.graph.nodes.front().id, 100000));
  EXPECT_FALSE(base.shortest_path(w.graph.nodes.front().id, -5));
}
