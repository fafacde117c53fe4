// A plan repair after half a search (issue 25), on one world, for the grid and the OctoMap planner:
// the repaired plan's views and planning time when the repair plans the whole problem again
// without the unreachable node (before) and when it keeps what was searched (now: the pairs done
// views covered are left out, finished rooms get no views). The search got through the first half
// of the plan's views in execution order; the node of the next one cannot be reached. Medians of
// RUNS runs of each, one after the other. Figures: docs/BENCHMARKS.md.
//
//   bench_plan_repair WORLD.yaml [RUNS [OCTOMAP_RESOLUTION [SWEEP_SPACING]]]
//
// The OctoMap is built as bench_building builds a building's (0.1 m and 4 m there; by default
// 0.05 m and every node).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "drivers/sim/octomap_builder.hpp"
#include "planning/octomap_planner.hpp"
#include "planning/view_planner.hpp"
#include "tools/octomap/coverage.hpp"

namespace {

using namespace lookout;
using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : (v[v.size() / 2 - 1] + v[v.size() / 2]) / 2.0;
}

struct Repair {
  planning::PlanningProblem before;  // the whole problem without the cut nodes
  planning::PlanningProblem now;     // and what was searched
  std::size_t done = 0;
  int unreachable = -1;
};

// The repair the planner component makes after `plan`'s first half was searched.
Repair repair_after_half(const planning::PlanningProblem& problem, const planning::ViewPlan& plan) {
  const std::vector<std::size_t> active = plan.active_views();
  Repair r;
  r.done = active.size() / 2;
  std::vector<bool> done(plan.views().size(), false);
  for (std::size_t k = 0; k < r.done; ++k) done[active[k]] = true;
  // The robot at its last searched view's node; the next node it drives to is unreachable.
  const int robot = plan.views()[active[r.done - 1]].node_id;
  for (std::size_t k = r.done; k < active.size() && r.unreachable < 0; ++k)
    if (plan.views()[active[k]].node_id != robot) r.unreachable = plan.views()[active[k]].node_id;
  r.before = problem;
  r.before.start_node = robot;
  std::erase_if(r.before.graph.nodes, [&](const auto& n) { return n.id == r.unreachable; });
  std::erase_if(r.before.graph.edges,
                [&](const auto& e) { return e.from == r.unreachable || e.to == r.unreachable; });
  {
    const planning::GraphIndex g(r.before.graph);
    const std::vector<double> d = g.path_distances(g.index_of(robot));
    std::set<int> cut;
    for (std::size_t n = 0; n < g.size(); ++n)
      if (!std::isfinite(d[n])) cut.insert(g.node(n).id);
    std::erase_if(r.before.graph.nodes, [&](const auto& n) { return cut.count(n.id) > 0; });
    std::erase_if(r.before.graph.edges,
                  [&](const auto& e) { return cut.count(e.from) > 0 || cut.count(e.to) > 0; });
  }
  r.now = r.before;
  // Searched: a pair of a (node, pan) whose views holding it are all done, once per node.
  std::map<std::tuple<int, double, int, std::size_t>, bool> all_done;
  for (std::size_t v = 0; v < plan.views().size(); ++v) {
    if (plan.dropped(v)) continue;
    const auto& view = plan.views()[v];
    for (const auto& p : view.pairs) {
      const auto [at, fresh] =
          all_done.try_emplace({view.node_id, view.pan, p.object, p.cell}, done[v]);
      if (!fresh) at->second = at->second && done[v];
    }
  }
  std::set<std::tuple<int, std::size_t, int>> searched;
  for (const auto& [key, d] : all_done) {
    if (!d) continue;
    const auto& [node, pan, object, cell] = key;
    for (std::size_t l : plan.locations_of(cell)) searched.insert({object, l, node});
  }
  for (const auto& [object, l, node] : searched) r.now.searched.push_back({object, l});
  // Finished: rooms of the whole graph with a view done and none to do.
  const planning::GraphIndex full(problem.graph);
  const planning::RoomSegmentation rooms = planning::split_rooms(full);
  std::vector<int> state(rooms.rooms.size(), 0);  // bit 1: a view done, bit 2: one to do
  for (std::size_t v : active) {
    const int room = rooms.room_of_node[full.index_of(plan.views()[v].node_id)];
    if (room >= 0) state[static_cast<std::size_t>(room)] |= done[v] ? 1 : 2;
  }
  std::set<int> finished_nodes;
  for (const auto& room : rooms.rooms)
    if (state[static_cast<std::size_t>(room.id)] == 1)
      for (std::size_t n : room.nodes) finished_nodes.insert(full.node(n).id);
  const planning::GraphIndex g(r.now.graph);
  const planning::RoomSegmentation cut_rooms = planning::split_rooms(g);
  for (const auto& room : cut_rooms.rooms)
    if (std::all_of(room.nodes.begin(), room.nodes.end(),
                    [&](std::size_t n) { return finished_nodes.count(g.node(n).id) > 0; }))
      r.now.finished_rooms.push_back(room.id);
  return r;
}

void measure(const planning::ViewPlanner& planner, const planning::PlanningProblem& problem,
             int runs) {
  const planning::ViewPlan plan = planner.plan(problem);
  const Repair r = repair_after_half(problem, plan);
  std::printf(
      "%s: %zu views planned, %zu searched, node %d unreachable; %zu pairs searched, %zu "
      "of %zu rooms finished\n",
      planner.name().c_str(), plan.active_view_count(), r.done, r.unreachable,
      r.now.searched.size(), r.now.finished_rooms.size(),
      planning::split_rooms(planning::GraphIndex(r.now.graph)).rooms.size());
  std::vector<double> t_before, t_now;
  std::size_t v_before = 0, v_now = 0;
  for (int k = 0; k < runs; ++k) {
    auto t0 = Clock::now();
    v_before = planner.plan(r.before).active_view_count();
    t_before.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    t0 = Clock::now();
    v_now = planner.plan(r.now).active_view_count();
    t_now.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  const double mb = median(t_before), mn = median(t_now);
  std::printf(
      "  repair before: %zu views in %.1f ms; now: %zu views in %.1f ms (%.2fx the time, "
      "%zu views still to search before the repair)\n",
      v_before, mb, v_now, mn, mn / mb, plan.active_view_count() - r.done);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s WORLD.yaml [RUNS]\n", argv[0]);
    return 2;
  }
  const int runs = argc > 2 ? std::max(1, std::atoi(argv[2])) : 5;
  try {
    const sim::World world = sim::load_world(argv[1]);
    const planning::PlanningProblem problem = tools::planning_problem(world);
    const planning::PlannerOptions options = sim::planner_options(world);
    std::printf("%s: %zu rooms of the graph, %zu nodes\n", argv[1],
                planning::split_rooms(planning::GraphIndex(problem.graph)).rooms.size(),
                problem.graph.nodes.size());
    measure(planning::GridViewPlanner(options), problem, runs);
    sim::OctoMapBuildOptions b;
    if (argc > 3) b.resolution = std::atof(argv[3]);
    if (argc > 4) b.sweep_spacing = std::atof(argv[4]);
    const auto t0 = Clock::now();
    std::shared_ptr<const octomap::OcTree> tree = sim::build_octomap(world, b);
    std::printf("OctoMap of %.2f m voxels built in %.1f s\n", b.resolution,
                std::chrono::duration<double>(Clock::now() - t0).count());
    measure(planning::OctoMapViewPlanner(tree, options), problem, runs);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
