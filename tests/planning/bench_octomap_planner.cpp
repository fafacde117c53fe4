// The OctoMap planner's cost on occluded_room.yaml at 5 cm voxels (issue 7): building the map by
// simulated depth sweeps, planning over it (with locations, cells and rays cast per second as
// counters), and the grid planner on the same world for the ratio. Figures: docs/BENCHMARKS.md.
#include <benchmark/benchmark.h>

#include <memory>

#include "drivers/sim/octomap_builder.hpp"
#include "planning/octomap_planner.hpp"
#include "planning/view_planner.hpp"
#include "tools/octomap/coverage.hpp"

namespace {

using namespace lookout;

const sim::World& occluded_room() {
  static const sim::World world = sim::load_world(LOOKOUT_WORLDS_DIR "/occluded_room.yaml");
  return world;
}

void BM_BuildOctoMap(benchmark::State& state) {
  sim::OctoMapBuildOptions o;
  o.resolution = 0.05;
  o.angular_step_deg = static_cast<double>(state.range(0)) / 10.0;
  sim::OctoMapBuildStats st;
  std::size_t leaves = 0;
  for (auto _ : state) {
    auto tree = sim::build_octomap(occluded_room(), o, &st);
    leaves = tree->getNumLeafNodes();
    benchmark::DoNotOptimize(tree);
  }
  state.counters["points"] = static_cast<double>(st.points);
  state.counters["leaf_voxels"] = static_cast<double>(leaves);
}
BENCHMARK(BM_BuildOctoMap)->Arg(5)->Arg(10)->Unit(benchmark::kMillisecond)->Iterations(2);

void BM_PlanOctoMap(benchmark::State& state) {
  sim::OctoMapBuildOptions o;
  const auto tree = sim::build_octomap(occluded_room(), o);
  const auto problem = tools::planning_problem(occluded_room());
  const auto options = sim::planner_options(occluded_room());
  planning::OctoMapPlan op;
  for (auto _ : state) {
    op = planning::plan_views_octomap(problem, *tree, options);
    benchmark::DoNotOptimize(op.plan);
  }
  state.counters["leaf_voxels"] = static_cast<double>(tree->getNumLeafNodes());
  state.counters["locations"] = static_cast<double>(op.locations.size());
  state.counters["cells"] = static_cast<double>(op.cells.size());
  state.counters["rays"] = static_cast<double>(op.rays_cast);
  state.counters["rays_per_s"] = static_cast<double>(op.rays_cast) / op.ray_seconds;
  state.counters["views"] = static_cast<double>(op.plan.active_view_count());
}
BENCHMARK(BM_PlanOctoMap)->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_PlanGrid(benchmark::State& state) {
  const auto problem = tools::planning_problem(occluded_room());
  const planning::GridViewPlanner grid(sim::planner_options(occluded_room()));
  std::size_t views = 0;
  for (auto _ : state) {
    const auto plan = grid.plan(problem);
    views = plan.active_view_count();
    benchmark::DoNotOptimize(views);
  }
  state.counters["views"] = static_cast<double>(views);
}
BENCHMARK(BM_PlanGrid)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
