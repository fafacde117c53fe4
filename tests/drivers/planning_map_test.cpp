// The shipped worlds convert to planner input that the planner's own validation accepts.
#include "drivers/sim/planning_map.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

using namespace lookout::sim;

TEST(PlanningMapTest, ShippedWorldsConvertAndValidate) {
  const char* dir = std::getenv("LOOKOUT_SOURCE_DIR");
  const std::filesystem::path worlds =
      std::filesystem::path(dir ? dir : ".") / "launch_scripts" / "worlds";
  for (const char* name :
       {"office_room", "three_rooms", "occluded_room", "eval_wall", "eval_office"}) {
    SCOPED_TRACE(name);
    const World w = load_world(worlds / (std::string(name) + ".yaml"));
    const PlanningInput in = to_planning_input(w);
    EXPECT_GE(in.map.segments.size(), w.walls.size());
    EXPECT_EQ(in.graph.nodes.size(), w.graph.nodes.size());
    EXPECT_EQ(in.graph.edges.size(), w.graph.edges.size());
    EXPECT_NO_THROW(lookout::planning::validate(in.graph, in.map));
  }
  const World three = load_world(worlds / "three_rooms.yaml");
  int doors = 0;
  for (const auto& n : to_planning_input(three).graph.nodes) doors += n.is_door ? 1 : 0;
  EXPECT_EQ(doors, 2);
}
