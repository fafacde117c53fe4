// Regression of docs/EVALUATION.md "3D-aware planning": on the shipped occluded_room world the
// OctoMap planner's plan really sees at least 98% of the (object, location) pairs a node can see
// at all, and the grid planner's does not see them all (it ignores occlusion and heights); on
// office_room the OctoMap planner is no worse. Also checks the world-to-OctoMap builder.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "drivers/sim/octomap_builder.hpp"
#include "planning/octomap_planner.hpp"
#include "planning/view_planner.hpp"
#include "tools/octomap/coverage.hpp"

namespace lookout {
namespace {

std::filesystem::path world_file(const std::string& name) {
  const char* dir = std::getenv("LOOKOUT_SOURCE_DIR");
  return std::filesystem::path(dir ? dir : LOOKOUT_SOURCE_DIR_DEFAULT) / "launch_scripts" /
         "worlds" / (name + ".yaml");
}

struct Figures {
  tools::CoverageResult grid, grid_free, octo;
};

// The launch files' robot model (launch_scripts/sim_search.launch.yaml) on top of the world's.
planning::PlannerOptions robot_model(planning::PlannerOptions o) {
  o.detection_vote_cells = 2.0;
  o.tilt_at_final_zoom = true;
  o.views_per_pair = 2;
  return o;
}

Figures evaluate(const std::string& name, bool launch_model = false) {
  const sim::World world = sim::load_world(world_file(name));
  std::shared_ptr<octomap::OcTree> tree = sim::build_octomap(world);
  const auto problem = tools::planning_problem(world);
  const auto options =
      launch_model ? robot_model(sim::planner_options(world)) : sim::planner_options(world);
  auto free_cells = options;
  free_cells.cover_free_cells = true;
  Figures f;
  f.grid = tools::true_coverage(world, planning::GridViewPlanner(options).plan(problem),
                                problem.objects, options);
  f.grid_free = tools::true_coverage(world, planning::GridViewPlanner(free_cells).plan(problem),
                                     problem.objects, options);
  f.octo = tools::true_coverage(world, planning::OctoMapViewPlanner(tree, options).plan(problem),
                                problem.objects, options);
  return f;
}

TEST(OctoMapCoverageTest, OccludedRoomOctoMapSeesAlmostAllGridDoesNot) {
  const Figures f = evaluate("occluded_room");
  EXPECT_GT(f.octo.coverable, 10000u);
  EXPECT_GE(f.octo.coverage(), 0.98);
  EXPECT_LT(f.grid.coverage(), 1.0);
  EXPECT_LT(f.grid_free.coverage(), 1.0);
  EXPECT_GT(f.grid.missed_occluded, 0u);  // views planned through the shelf or cabinet
  EXPECT_GT(f.octo.coverage(), f.grid_free.coverage());
}

TEST(OctoMapCoverageTest, OccludedRoomUnderTheLaunchRobotModel) {
  // Fewer pairs are recognizable at all (two vote cells, the head's tilt at the final zoom); the
  // OctoMap planner still covers nearly all of them, the grid planner on occupied cells does not.
  const Figures f = evaluate("occluded_room", true);
  EXPECT_LT(f.octo.coverable, 50000u);  // 32,131 of 83,744 pairs; 78,379 under the paper's model
  EXPECT_GT(f.octo.coverable, 10000u);
  EXPECT_GE(f.octo.coverage(), 0.98);
  EXPECT_LT(f.grid.coverage(), f.octo.coverage());
}

TEST(OctoMapCoverageTest, OfficeRoomOctoMapNoWorseThanGrid) {
  const Figures f = evaluate("office_room");
  EXPECT_GE(f.octo.coverage(), 0.98);
  EXPECT_GE(f.octo.coverage(), f.grid_free.coverage());
}

TEST(OctoMapBuilderTest, SweepsMapTheFloorTheFurnitureAndFreeSpace) {
  const sim::World world = sim::load_world(world_file("occluded_room"));
  sim::OctoMapBuildOptions o;
  o.angular_step_deg = 1.0;
  sim::OctoMapBuildStats st;
  const auto tree = sim::build_octomap(world, o, &st);
  EXPECT_EQ(st.sweeps, world.graph.nodes.size());
  auto occupied = [&](double x, double y, double z) {
    const auto* n = tree->search(x, y, z);
    return n && tree->isNodeOccupied(n);
  };
  auto free = [&](double x, double y, double z) {
    const auto* n = tree->search(x, y, z);
    return n && !tree->isNodeOccupied(n);
  };
  EXPECT_TRUE(occupied(1.5, 1.0, -0.025));  // floor near node 1
  EXPECT_TRUE(free(1.5, 1.0, 0.5));         // open air
  // Hit points land just inside the surface they hit.
  EXPECT_TRUE(occupied(5.275, 1.2, 1.0));           // cabinet's west face (x = 5.25)
  EXPECT_TRUE(occupied(3.5, 2.675, 1.0));           // tall shelf's front face (y = 2.7)
  EXPECT_TRUE(occupied(7.025, 2.0, 1.0));           // east wall (x = 7)
  EXPECT_EQ(tree->search(3.5, 2.5, 1.0), nullptr);  // inside the shelf: never seen
  o.resolution = 0.0;
  EXPECT_THROW(sim::build_octomap(world, o), std::invalid_argument);
}

TEST(OctoMapBuilderTest, FlatUpdateBuildsOctoMapsOwnMap) {
  // The builder's own per-sweep update against OctoMap's insertPointCloud of the same sweeps:
  // the same tree, bit for bit (every voxel's log-odds and the pruned structure).
  const sim::World world = sim::load_world(world_file("occluded_room"));
  sim::OctoMapBuildOptions o;
  o.angular_step_deg = 1.0;
  o.resolution = 0.1;
  const auto flat = sim::build_octomap(world, o);
  o.flat_update = false;
  const auto reference = sim::build_octomap(world, o);
  EXPECT_GT(reference->getNumLeafNodes(), 1000u);
  EXPECT_EQ(flat->getNumLeafNodes(), reference->getNumLeafNodes());
  EXPECT_TRUE(planning::binary_data(*flat) == planning::binary_data(*reference));
  std::size_t differ = 0;
  for (auto it = reference->begin_leafs(), end = reference->end_leafs(); it != end; ++it) {
    const auto* n = flat->search(it.getKey(), static_cast<unsigned>(it.getDepth()));
    if (!n || n->getLogOdds() != it->getLogOdds()) ++differ;
  }
  EXPECT_EQ(differ, 0u);
}

TEST(OctoMapBuilderTest, SweepsFoundInThreadsBuildTheOneThreadsMap) {
  // Workers find sweeps' voxels while the caller updates the tree in sweep order: the same tree,
  // bit for bit, for any worker count (three workers on a 2-core machine still interleave).
  const sim::World world = sim::load_world(world_file("three_rooms"));
  sim::OctoMapBuildOptions o;
  o.angular_step_deg = 1.0;
  o.resolution = 0.1;
  o.threads = 1;
  sim::OctoMapBuildStats serial_stats, threaded_stats;
  const auto serial = sim::build_octomap(world, o, &serial_stats);
  o.threads = 3;
  const auto threaded = sim::build_octomap(world, o, &threaded_stats);
  EXPECT_GT(serial_stats.sweeps, 3u);
  EXPECT_EQ(threaded_stats.sweeps, serial_stats.sweeps);
  EXPECT_EQ(threaded_stats.points, serial_stats.points);
  EXPECT_GT(serial->getNumLeafNodes(), 1000u);
  EXPECT_TRUE(planning::binary_data(*threaded) == planning::binary_data(*serial));
  std::size_t differ = 0;
  for (auto it = serial->begin_leafs(), end = serial->end_leafs(); it != end; ++it) {
    const auto* n = threaded->search(it.getKey(), static_cast<unsigned>(it.getDepth()));
    if (!n || n->getLogOdds() != it->getLogOdds()) ++differ;
  }
  EXPECT_EQ(differ, 0u);
}

TEST(OctoMapPlannerThreadsTest, SightsMadeAheadInThreadsGiveTheOneThreadsPlan) {
  // Rooms' sights made in worker threads while the core covers the rooms before them: the same
  // views (node, pan, tilt, pairs, reach), cells and ray count as one thread making each room
  // when the core reaches it.
  const sim::World world = sim::load_world(world_file("three_rooms"));
  sim::OctoMapBuildOptions b;
  b.resolution = 0.1;
  b.angular_step_deg = 1.0;
  const std::shared_ptr<const octomap::OcTree> tree = sim::build_octomap(world, b);
  const auto problem = tools::planning_problem(world);
  const auto options = robot_model(sim::planner_options(world));
  planning::OctoMapPlannerOptions o;
  o.threads = 1;
  const auto one = planning::plan_views_octomap(problem, *tree, options, o);
  o.threads = 2;
  const auto two = planning::plan_views_octomap(problem, *tree, options, o);
  o.threads = 5;
  const auto five = planning::plan_views_octomap(problem, *tree, options, o);
  ASSERT_GT(one.plan.views().size(), 20u);
  EXPECT_GE(one.rooms.rooms.size(), 3u);
  for (const auto* other : {&two, &five}) {
    ASSERT_EQ(other->plan.views().size(), one.plan.views().size());
    for (std::size_t v = 0; v < one.plan.views().size(); ++v) {
      const auto& a = one.plan.views()[v];
      const auto& c = other->plan.views()[v];
      EXPECT_EQ(c.node_id, a.node_id) << "view " << v;
      EXPECT_EQ(c.pan, a.pan) << "view " << v;
      EXPECT_EQ(c.tilt, a.tilt) << "view " << v;
      EXPECT_EQ(c.objects, a.objects) << "view " << v;
      EXPECT_EQ(c.reach, a.reach) << "view " << v;
      ASSERT_EQ(c.pairs.size(), a.pairs.size()) << "view " << v;
      for (std::size_t q = 0; q < a.pairs.size(); ++q) {
        EXPECT_EQ(c.pairs[q].object, a.pairs[q].object);
        EXPECT_EQ(c.pairs[q].cell, a.pairs[q].cell);
      }
    }
    ASSERT_EQ(other->cells.size(), one.cells.size());
    for (std::size_t k = 0; k < one.cells.size(); ++k)
      EXPECT_EQ(other->cells[k].locations, one.cells[k].locations) << "cell " << k;
    EXPECT_EQ(other->rays_cast, one.rays_cast);
    EXPECT_EQ(other->plan.uncovered.size(), one.plan.uncovered.size());
  }
}

}  // namespace
}  // namespace lookout
