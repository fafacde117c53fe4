// Planning benchmarks (issue 3): paper-sized rooms, a generated 100-room building, lazy greedy
// against naive recount, removal linearity, and greedy's view-count gap to the ILP optimum.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <algorithm>
#include <random>

#include "planning/grid_planner.hpp"
#include "tests/planning/generated_maps.hpp"
#ifdef LOOKOUT_HAVE_GLPK
#include "planning/ilp_cover.hpp"
#endif

namespace lookout::planning {
namespace {

double peak_rss_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux reports KiB
}

// Paper-sized rooms (Table 1): 31.6 m2 with 8 nodes, 40.9 m2 with 9, 17.2 m2 with 4; 5 objects.
void BM_PlanPaperRoom(benchmark::State& state) {
  static const std::vector<PlanningProblem> rooms = {
      testing::generate_room(6.0, 5.27, 4, 2, 5, 1),
      testing::generate_room(7.0, 5.84, 3, 3, 5, 2),
      testing::generate_room(4.3, 4.0, 2, 2, 5, 3),
  };
  const PlanningProblem& p = rooms[static_cast<std::size_t>(state.range(0))];
  std::size_t views = 0;
  for (auto _ : state) {
    GridPlan gp = plan_views(p);
    views = gp.plan.active_view_count();
    benchmark::DoNotOptimize(gp);
  }
  state.counters["views"] = static_cast<double>(views);
  state.counters["nodes"] = static_cast<double>(p.graph.nodes.size());
}
BENCHMARK(BM_PlanPaperRoom)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

// 100 rooms of 10 x 10 m (10,000 m2), 12 nodes each plus 180 door nodes, 16 directions, 6 objects.
void BM_PlanBuilding(benchmark::State& state) {
  const PlanningProblem p = testing::generate_building(testing::BuildingSpec{}, 6);
  std::size_t views = 0, uncovered = 0;
  for (auto _ : state) {
    GridPlan gp = plan_views(p);
    views = gp.plan.active_view_count();
    uncovered = gp.plan.uncovered.size();
    benchmark::DoNotOptimize(gp);
  }
  state.counters["nodes"] = static_cast<double>(p.graph.nodes.size());
  state.counters["views"] = static_cast<double>(views);
  state.counters["uncovered"] = static_cast<double>(uncovered);
  state.counters["peak_rss_MB"] = peak_rss_mb();
}
BENCHMARK(BM_PlanBuilding)->Unit(benchmark::kMillisecond)->Iterations(3);

// One big set cover: a 5 x 5 room building without doors planned as a single room.
const SetCoverInstance& big_instance() {
  static const SetCoverInstance inst = [] {
    testing::BuildingSpec s;
    s.rooms_x = s.rooms_y = 5;
    s.doors = false;
    const PlanningProblem p = testing::generate_building(s, 6);
    const PlannerOptions o;
    const GraphIndex g(p.graph);
    const RoomSegmentation rooms = split_rooms(g);
    const OccupancyGrid grid = rasterize(p.map, o.cell_size);
    const auto room_of_cell = assign_cells(grid, g, rooms);
    const auto cells = target_cells(grid, room_of_cell, g, rooms.rooms[0], o);
    std::vector<Eigen::Vector2d> centres, positions;
    for (std::size_t c : cells) centres.push_back(grid.centre(c));
    for (std::size_t n = 0; n < g.size(); ++n) positions.push_back(g.node(n).position());
    const auto cands = candidate_views(positions, rooms.rooms[0].nodes, centres,
                                       compute_constraints(p.objects, o), o);
    return SetCoverInstance{p.objects.size() * cells.size(), cands.pairs, 1};
  }();
  return inst;
}

void BM_LazyGreedy(benchmark::State& state) {
  const SetCoverInstance& inst = big_instance();
  std::size_t chosen = 0;
  for (auto _ : state) {
    auto r = lazy_greedy_cover(inst);
    chosen = r.chosen.size();
    benchmark::DoNotOptimize(r);
  }
  state.counters["sets"] = static_cast<double>(inst.sets.size());
  state.counters["elements"] = static_cast<double>(inst.num_elements);
  state.counters["chosen"] = static_cast<double>(chosen);
}
BENCHMARK(BM_LazyGreedy)->Unit(benchmark::kMillisecond);

void BM_NaiveGreedy(benchmark::State& state) {
  const SetCoverInstance& inst = big_instance();
  std::size_t chosen = 0;
  for (auto _ : state) {
    auto r = naive_greedy_cover(inst);
    chosen = r.chosen.size();
    benchmark::DoNotOptimize(r);
  }
  state.counters["chosen"] = static_cast<double>(chosen);
}
BENCHMARK(BM_NaiveGreedy)->Unit(benchmark::kMillisecond)->Iterations(2);

// Removing an object held by a quarter of N views, 3 objects per view.
void BM_RemoveObject(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  std::mt19937 rng(3);
  std::vector<View> views(n);
  for (std::size_t k = 0; k < n; ++k) {
    views[k].node_id = static_cast<int>(k / 16);
    views[k].objects = {static_cast<int>(rng() % 4), 4 + static_cast<int>(rng() % 2), 6};
  }
  const ViewPlan plan({"a", "b", "c", "d", "e", "f", "g"}, views);
  ViewPlan copy;
  for (auto _ : state) {
    state.PauseTiming();
    copy = plan;  // the previous copy is freed here too, outside the timed region
    state.ResumeTiming();
    benchmark::DoNotOptimize(copy.remove_object(0));
  }
  state.SetComplexityN(static_cast<std::int64_t>(plan.views_with(0).size()));
}
BENCHMARK(BM_RemoveObject)
    ->RangeMultiplier(10)
    ->Range(1000, 1000000)
    ->Unit(benchmark::kMicrosecond)
    ->Complexity(benchmark::oN);

#ifdef LOOKOUT_HAVE_GLPK
// Greedy against the ILP optimum on 24 generated rooms of about 100 candidate views (6 or 7
// nodes, 16 directions). Counters: mean and worst relative view-count gap.
void BM_GreedyVsIlpGap(benchmark::State& state) {
  std::vector<SetCoverInstance> instances;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> size(4.0, 7.0);
  for (unsigned k = 0; k < 24; ++k) {
    const int a = 3 + static_cast<int>(k % 2), b = 2;
    const PlanningProblem p = testing::generate_room(size(rng), size(rng), a, b, 5, 100 + k, 3);
    const PlannerOptions o;
    const GraphIndex g(p.graph);
    const RoomSegmentation rooms = split_rooms(g);
    const OccupancyGrid grid = rasterize(p.map, o.cell_size);
    const auto room_of_cell = assign_cells(grid, g, rooms);
    const auto cells = target_cells(grid, room_of_cell, g, rooms.rooms[0], o);
    std::vector<Eigen::Vector2d> centres, positions;
    for (std::size_t c : cells) centres.push_back(grid.centre(c));
    for (std::size_t n = 0; n < g.size(); ++n) positions.push_back(g.node(n).position());
    const auto cands = candidate_views(positions, rooms.rooms[0].nodes, centres,
                                       compute_constraints(p.objects, o), o);
    instances.push_back({p.objects.size() * cells.size(), cands.pairs, 1});
  }
  double mean = 0, worst = 0, pruned_mean = 0, pruned_worst = 0, candidates = 0;
  double greedy_views = 0, pruned_views = 0, optimal_views = 0;
  const double n = static_cast<double>(instances.size());
  double improved_mean = 0, improved_worst = 0, improved_views = 0;
  for (auto _ : state) {
    mean = worst = pruned_mean = pruned_worst = candidates = improved_mean = improved_worst =
        improved_views = 0;
    greedy_views = pruned_views = optimal_views = 0;
    for (const auto& inst : instances) {
      const SetCoverResult greedy = lazy_greedy_cover(inst);
      const double g = static_cast<double>(greedy.chosen.size());
      const double gp = static_cast<double>(prune_redundant(inst, greedy).chosen.size());
      const double opt = static_cast<double>(ilp_cover(inst).chosen.size());
      const double gi = static_cast<double>(improve_by_swaps(inst, greedy).chosen.size());
      improved_mean += (gi - opt) / opt / n;
      improved_views += gi;
      improved_worst = std::max(improved_worst, (gi - opt) / opt);
      const double gap = opt > 0 ? (g - opt) / opt : 0.0;
      const double pgap = opt > 0 ? (gp - opt) / opt : 0.0;
      mean += gap / n;
      worst = std::max(worst, gap);
      pruned_mean += pgap / n;
      pruned_worst = std::max(pruned_worst, pgap);
      candidates += static_cast<double>(inst.sets.size()) / n;
      greedy_views += g;
      pruned_views += gp;
      optimal_views += opt;
    }
  }
  state.counters["pruned_views"] = pruned_views;
  state.counters["improved_views"] = improved_views;
  state.counters["improved_mean_gap_pct"] = 100.0 * improved_mean;
  state.counters["improved_worst_gap_pct"] = 100.0 * improved_worst;
  state.counters["pruned_mean_gap_pct"] = 100.0 * pruned_mean;
  state.counters["pruned_worst_gap_pct"] = 100.0 * pruned_worst;
  state.counters["rooms"] = static_cast<double>(instances.size());
  state.counters["mean_candidates"] = candidates;
  state.counters["greedy_views"] = greedy_views;
  state.counters["optimal_views"] = optimal_views;
  state.counters["mean_gap_pct"] = 100.0 * mean;
  state.counters["worst_gap_pct"] = 100.0 * worst;
}
BENCHMARK(BM_GreedyVsIlpGap)->Unit(benchmark::kMillisecond)->Iterations(1);
#endif

}  // namespace
}  // namespace lookout::planning

BENCHMARK_MAIN();
