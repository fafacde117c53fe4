// Generated worlds as the planner sees them (drivers/sim/planning_map.hpp, planning/): the graph
// validates against the laser-height line map; every node stands in a free cell of the map's
// occupancy grid and every edge runs through free cells only (the robot can drive it); cutting out
// the door nodes splits the graph into exactly the generated rooms.
#include "drivers/sim/planning_map.hpp"
#include "drivers/sim/world.hpp"
#include "drivers/sim/world_generator.hpp"
#include "planning/occupancy_grid.hpp"
#include "planning/rooms.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace fs = std::filesystem;
namespace sim = lookout::sim;
namespace planning = lookout::planning;

TEST(WorldGeneratorPlanning, GraphInFreeSpaceAndSplitIntoTheGeneratedRooms) {
  for (std::uint32_t seed = 0; seed < 30; ++seed) {
    const int rooms = 1 + static_cast<int>(seed % 4);
    SCOPED_TRACE("seed " + std::to_string(seed) + ", " + std::to_string(rooms) + " rooms");
    const fs::path dir = fs::path(LOOKOUT_TEST_WORK_DIR) / ("planning" + std::to_string(seed));
    fs::create_directories(dir);
    const auto generated = sim::generate_world(seed, rooms, sim::default_generated_objects(rooms));
    sim::write_generated_world(generated, dir / "world.yaml");
    const auto world = sim::load_world(dir / "world.yaml");
    const auto input = sim::to_planning_input(world);
    ASSERT_NO_THROW(planning::validate(input.graph, input.map));

    const auto grid = planning::rasterize(input.map, 0.05);
    for (const auto& n : input.graph.nodes) {
      const auto cell = grid.cell_at(n.position());
      ASSERT_TRUE(cell);
      EXPECT_FALSE(grid.occupied(*cell)) << "node " << n.id;
    }
    const planning::GraphIndex index(input.graph);
    for (const auto& e : input.graph.edges) {
      const auto a = input.graph.nodes[index.index_of(e.from)].position();
      const auto b = input.graph.nodes[index.index_of(e.to)].position();
      for (const auto c : grid.traverse(a, b)) {
        EXPECT_FALSE(grid.occupied(c)) << "edge " << e.from << "-" << e.to;
      }
    }
    const auto split = planning::split_rooms(index);
    EXPECT_EQ(split.rooms.size(), generated.rooms.size());
  }
}
