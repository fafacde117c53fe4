// planning/graph_from_map.hpp on the maps a robot would save in the shipped worlds and in
// generated ones (development seeds 0-5): the map is the simulator's laser map
// (drivers/sim/laser_map.hpp, what `lookout world map` writes), the graph is built from it alone,
// and its rooms (planning/rooms over the built graph) are compared with the world's own rooms
// (split_rooms over the world's graph).
//
// Room match: every free map cell (on a 0.1 m stride) is given to the room of the nearest
// non-door node it sees in a straight line through free cells, once by the world's graph and
// once by the built one. A world room's share is the largest fraction of its cells that fall in
// one found room. The rooms match when the counts are equal, each world room's largest share
// goes to a different found room, and every share is at least 90%.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>

#include "drivers/sim/laser_map.hpp"
#include "drivers/sim/planning_map.hpp"
#include "drivers/sim/world.hpp"
#include "drivers/sim/world_generator.hpp"
#include "planning/graph_from_map.hpp"
#include "planning/rooms.hpp"

namespace fs = std::filesystem;
namespace sim = lookout::sim;
namespace planning = lookout::planning;

namespace {

planning::OccupancyGrid grid_of(const sim::LaserMap& m) {
  planning::OccupancyGrid g(m.origin, m.resolution, m.width, m.height,
                            planning::CellState::kUnknown);
  for (std::size_t c = 0; c < g.size(); ++c) {
    const int8_t v = m.cells[c];
    g.set_state(c, v < 0     ? planning::CellState::kUnknown
                   : v >= 50 ? planning::CellState::kOccupied
                             : planning::CellState::kFree);
  }
  return g;
}

bool sees(const planning::OccupancyGrid& g, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  for (std::size_t c : g.traverse(a, b))
    if (g.state(c) != planning::CellState::kFree) return false;
  return true;
}

// Room of the nearest non-door node that p sees, -1 when it sees none.
int room_seen(const planning::OccupancyGrid& g, const planning::GraphIndex& index,
              const planning::RoomSegmentation& rooms, const Eigen::Vector2d& p) {
  std::vector<std::pair<double, std::size_t>> by_distance;
  for (std::size_t k = 0; k < index.size(); ++k)
    if (!index.node(k).is_door) by_distance.push_back({(index.node(k).position() - p).norm(), k});
  std::sort(by_distance.begin(), by_distance.end());
  for (const auto& [d, k] : by_distance)
    if (sees(g, p, index.node(k).position())) return rooms.room_of_node[k];
  return -1;
}

struct Match {
  std::size_t world_rooms = 0, found_rooms = 0;
  double min_share = 1.0;
  bool one_to_one = true;
};

Match match_rooms(const planning::OccupancyGrid& g, const planning::NavigationGraph& world_graph,
                  const planning::NavigationGraph& built) {
  const planning::GraphIndex wi(world_graph), bi(built);
  const auto wr = planning::split_rooms(wi), br = planning::split_rooms(bi);
  std::map<int, std::map<int, int>> overlap;
  const int stride = std::max(1, static_cast<int>(0.1 / g.resolution() + 0.5));
  for (int j = 0; j < g.height(); j += stride)
    for (int i = 0; i < g.width(); i += stride) {
      const std::size_t c = g.index(i, j);
      if (g.state(c) != planning::CellState::kFree) continue;
      const int w = room_seen(g, wi, wr, g.centre(c));
      if (w < 0) continue;
      ++overlap[w][room_seen(g, bi, br, g.centre(c))];
    }
  Match m;
  m.world_rooms = wr.rooms.size();
  m.found_rooms = br.rooms.size();
  std::map<int, int> taken;
  for (const auto& [w, found] : overlap) {
    int total = 0, best = -1, best_count = 0;
    for (const auto& [f, n] : found) {
      total += n;
      if (f >= 0 && n > best_count) best = f, best_count = n;
    }
    m.min_share = std::min(m.min_share, total ? static_cast<double>(best_count) / total : 0.0);
    if (best < 0 || taken.count(best)) m.one_to_one = false;
    taken[best] = w;
  }
  if (overlap.size() != m.world_rooms) m.one_to_one = false;
  return m;
}

// The built graph keeps the robot's clearance, is connected and is split like the world.
void check_world(const sim::World& world, const std::string& name) {
  SCOPED_TRACE(name);
  const planning::OccupancyGrid g = grid_of(sim::build_laser_map(world, 0.05));
  const planning::GraphFromMapOptions options;
  const planning::MapGraph built = planning::graph_from_map(g, options);
  ASSERT_NO_THROW(planning::validate(built.graph, planning::LineMap{}));
  EXPECT_EQ(built.regions, 1u);

  const std::vector<double> clear = planning::clearance(g);
  const planning::GraphIndex index(built.graph);
  for (const auto& n : built.graph.nodes) {
    const auto c = g.cell_at(n.position());
    ASSERT_TRUE(c);
    EXPECT_EQ(g.state(*c), planning::CellState::kFree) << "node " << n.id;
    EXPECT_GE(clear[*c], options.robot_radius) << "node " << n.id;
  }
  for (const auto& e : built.graph.edges) {
    const auto a = built.graph.nodes[index.index_of(e.from)].position();
    const auto b = built.graph.nodes[index.index_of(e.to)].position();
    for (std::size_t c : g.traverse(a, b)) {
      EXPECT_EQ(g.state(c), planning::CellState::kFree) << "edge " << e.from << "-" << e.to;
      EXPECT_GE(clear[c], options.robot_radius) << "edge " << e.from << "-" << e.to;
    }
  }
  const auto far = index.path_distances(0);
  EXPECT_TRUE(std::all_of(far.begin(), far.end(), [](double d) { return std::isfinite(d); }))
      << "the built graph is not connected";

  const Match m = match_rooms(g, sim::to_planning_input(world).graph, built.graph);
  std::printf("room match %s: world rooms %zu, found %zu, doors %zu, nodes %zu, min share %.3f%s\n",
              name.c_str(), m.world_rooms, m.found_rooms, built.doors, built.graph.nodes.size(),
              m.min_share, m.one_to_one ? "" : ", NOT one to one");
  EXPECT_EQ(m.found_rooms, m.world_rooms);
  EXPECT_TRUE(m.one_to_one);
  EXPECT_GE(m.min_share, 0.9);
}

}  // namespace

TEST(GraphFromMapWorlds, ShippedWorlds) {
  const fs::path worlds = fs::path(LOOKOUT_SOURCE_DIR_DEFAULT) / "launch_scripts" / "worlds";
  for (const char* name :
       {"three_rooms", "office_room", "occluded_room", "eval_office", "eval_wall"})
    check_world(sim::load_world(worlds / (std::string(name) + ".yaml")), name);
}

TEST(GraphFromMapWorlds, GeneratedWorldsDevelopmentSeeds) {
  for (std::uint32_t seed = 0; seed <= 5; ++seed) {
    const int rooms = 2 + static_cast<int>(seed % 4);
    const fs::path dir = fs::path(LOOKOUT_TEST_WORK_DIR) / ("graph" + std::to_string(seed));
    fs::create_directories(dir);
    sim::write_generated_world(
        sim::generate_world(seed, rooms, sim::default_generated_objects(rooms)),
        dir / "world.yaml");
    check_world(sim::load_world(dir / "world.yaml"),
                "seed " + std::to_string(seed) + " (" + std::to_string(rooms) + " rooms)");
  }
}
