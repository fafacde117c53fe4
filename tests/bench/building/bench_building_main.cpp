// bench_building: the real search path on a generated building (issue 25, part 3). One process
// holds the simulator (its world, laser map, OctoMap and base), the planner with the OctoMap
// planner, the search manager and InstantVision (a vision stand-in that answers each look at
// once), so the search's wall time is Lookout's own overhead, not the modeled robot's.
//
//   bench_building --rooms K [--seed N] [--objects M] [--dir DIR] [--octomap-resolution R]
//                  [--sweep-spacing S] [--octomap-step DEG] [--log-level LEVEL]
//                  [--plan-only 1] [--octomap FILE] [--threads N]
//
// Prints, per stage: world generation, world loading, the OctoMap (built here with depth sweeps
// every S metres, 4 by default, at R-metre voxels, 0.1 by default, and given to the planner as a
// file, as a robot's stack would), each component's start (the simulator loads the world again
// and builds its laser map, the planner reads the OctoMap), the first plan after the search
// began, the search's wall time, the time inside vision, and the peak RSS of the process. Exit
// status 0 when the search ended `done`, 1 otherwise, 2 on bad arguments. With --plan-only 1 the
// OctoMap planner plans the building straight from the file (the planner component's options,
// the world's walls and graph) and nothing is searched: the OctoMap and planning stages alone.
// --octomap FILE: plan on that file (one an earlier run wrote) instead of building the OctoMap.
// --threads N: the OctoMap build's and (with --plan-only) the planner's threads, 0 (the default)
// one per core, 1 all in one thread; the same map and plan for any N. Each stage prints its wall
// time and the process's CPU time (user + system, every thread) over it.
#include <malloc.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>

#include "components/runtime/context.hpp"
#include "components/runtime/executor.hpp"
#include "components/runtime/launch.hpp"
#include "components/runtime/logging.hpp"
#include "components/runtime/registry.hpp"
#include "drivers/sim/laser_map.hpp"
#include "drivers/sim/octomap_builder.hpp"
#include "drivers/sim/planning_map.hpp"
#include "drivers/sim/world.hpp"
#include "drivers/sim/world_generator.hpp"
#include "msg/lookout_msgs.hpp"
#include "planning/octomap_planner.hpp"
#include "tests/bench/building/instant_vision.hpp"
#include "tools/problem.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using namespace lookout;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// FNV-1a over what a plan says (each view's node, pan, tilt, objects, reaches and pairs, in
// order): two plans print the same digest only if they are the same, so a change made for speed
// can be checked to plan the same views.
std::uint64_t plan_digest(const planning::ViewPlan& plan) {
  std::uint64_t h = 1469598103934665603ULL;
  auto add = [&](const void* p, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      h ^= static_cast<const unsigned char*>(p)[i];
      h *= 1099511628211ULL;
    }
  };
  for (const auto& v : plan.views()) {
    add(&v.node_id, sizeof v.node_id);
    add(&v.pan, sizeof v.pan);
    add(&v.tilt, sizeof v.tilt);
    add(&v.tilt_view, sizeof v.tilt_view);
    for (int o : v.objects) add(&o, sizeof o);
    for (double r : v.reach) add(&r, sizeof r);
    for (const auto& p : v.pairs) {
      add(&p.object, sizeof p.object);
      add(&p.cell, sizeof p.cell);
    }
  }
  return h;
}

// User plus system CPU time of the whole process (every thread), seconds: on a shared machine
// the wall time says more of the load than of the code.
double cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  auto s = [](const timeval& t) { return static_cast<double>(t.tv_sec) + t.tv_usec * 1e-6; };
  return s(usage.ru_utime) + s(usage.ru_stime);
}

double peak_rss_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux reports KiB
}

[[noreturn]] void usage_error(const std::string& what) {
  std::cerr
      << "bench_building: " << what
      << "\nusage: bench_building --rooms K [--seed N] [--objects M] [--dir DIR] "
         "[--octomap-resolution R] [--sweep-spacing S] [--octomap-step DEG] [--log-level LEVEL] "
         "[--plan-only 1] [--octomap FILE] [--threads N]\n";
  std::exit(2);
}

struct Args {
  int rooms = 0;
  std::uint32_t seed = 1;
  int objects = 8;
  std::filesystem::path dir;
  double octomap_resolution = 0.1;
  double sweep_spacing = 4.0;
  double octomap_step = 0.5;  // degrees between rays of a sweep
  std::string log_level = "warn";
  bool plan_only = false;
  std::filesystem::path octomap;  // an OctoMap file to plan on instead of building one
  unsigned threads = 0;           // the OctoMap build's and planner's (0: one per core)
};

Args parse_args(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    if (i + 1 >= argc) usage_error(s + " needs a value");
    const std::string v = argv[++i];
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    const bool number = end != v.c_str() && *end == '\0' && x >= 0;
    if (s == "--rooms" && number) {
      a.rooms = static_cast<int>(x);
    } else if (s == "--seed" && number) {
      a.seed = static_cast<std::uint32_t>(x);
    } else if (s == "--objects" && number) {
      a.objects = static_cast<int>(x);
    } else if (s == "--octomap-resolution" && number && x >= 0.01) {
      a.octomap_resolution = x;
    } else if (s == "--octomap-step" && number && x > 0) {
      a.octomap_step = x;
    } else if (s == "--sweep-spacing" && number) {
      a.sweep_spacing = x;
    } else if (s == "--plan-only" && number) {
      a.plan_only = x != 0;
    } else if (s == "--threads" && number) {
      a.threads = static_cast<unsigned>(x);
    } else if (s == "--octomap") {
      a.octomap = v;
    } else if (s == "--dir") {
      a.dir = v;
    } else if (s == "--log-level") {
      a.log_level = v;
    } else {
      usage_error("bad option " + s + " " + v);
    }
  }
  if (a.rooms < sim::kMinGeneratedRooms || a.rooms > sim::kMaxGeneratedRooms)
    usage_error("--rooms is required, " + std::to_string(sim::kMinGeneratedRooms) + ".." +
                std::to_string(sim::kMaxGeneratedRooms));
  return a;
}

// Watches the plan: when the first one with views came, and how many came.
class PlanWatch : public runtime::Node {
 public:
  explicit PlanWatch(const runtime::NodeOptions& o) : Node(o) {
    sub_ = create_subscription<lookout_msgs::msg::ViewPlan>(
        "search/plan", "latched", [this](const lookout_msgs::msg::ViewPlan& p) {
          std::lock_guard lock(mutex_);
          ++plans_;
          if (!first_ && !p.views.empty()) {
            first_ = Clock::now();
            views_ = p.views.size();
          }
          if (!p.error.empty()) error_ = p.error;
        });
  }
  std::mutex mutex_;
  std::optional<Clock::time_point> first_;
  std::size_t views_ = 0, plans_ = 0;
  std::string error_;

 private:
  std::shared_ptr<runtime::Subscription<lookout_msgs::msg::ViewPlan>> sub_;
};

}  // namespace

int main(int argc, char** argv) {
  const Args a = parse_args(argc, argv);
  const std::filesystem::path dir =
      a.dir.empty()
          ? std::filesystem::temp_directory_path() /
                ("bench_building_" + std::to_string(a.rooms) + "_" + std::to_string(a.seed))
          : a.dir;
  std::filesystem::create_directories(dir / "run");
  const auto world_file = dir / "building.yaml";

  auto t = Clock::now();
  sim::GeneratorOptions g;
  g.building = true;
  g.objects_file = "building.objects.yaml";
  const auto generated = sim::generate_world(a.seed, a.rooms, a.objects, g);
  const auto objects_file = sim::write_generated_world(generated, world_file, g);
  const double t_generate = since(t);
  std::printf("building: %d rooms, %zu corridor segments, seed %u, %d objects (%s)\n", a.rooms,
              generated.corridors.size(), a.seed, a.objects, world_file.c_str());
  std::printf("%-34s %8.2f s\n", "world generation", t_generate);
  t = Clock::now();
  const double load_cpu0 = cpu_seconds();
  const sim::World w = sim::load_world(world_file);
  std::printf("%-34s %8.2f s  CPU %.2f s  (%zu nodes, %zu walls, %zu furniture)\n", "world loading",
              since(t), cpu_seconds() - load_cpu0, w.graph.nodes.size(), w.walls.size(),
              w.furniture.size());
  // The OctoMap a robot would have mapped, as a file for the planner (a robot's stack gives one
  // so), swept every sweep_spacing metres rather than at every node.
  const auto octomap_file = a.octomap.empty() ? dir / "building.bt" : a.octomap;
  if (a.octomap.empty()) {
    sim::OctoMapBuildOptions b;
    b.resolution = a.octomap_resolution;
    b.sweep_spacing = a.sweep_spacing;
    b.angular_step_deg = a.octomap_step;
    b.threads = a.threads;
    sim::OctoMapBuildStats stats;
    t = Clock::now();
    const double cpu0 = cpu_seconds();
    const auto tree = sim::build_octomap(w, b, &stats);
    std::printf(
        "%-34s %8.2f s  CPU %.2f s  (%zu sweeps, %zu points, %zu leaves, %.2f m voxels, peak RSS "
        "%.1f MB)\n",
        "OctoMap", since(t), cpu_seconds() - cpu0, stats.sweeps, stats.points,
        tree->getNumLeafNodes(), a.octomap_resolution, peak_rss_mb());
    if (!tree->writeBinary(octomap_file.string())) {
      std::fprintf(stderr, "bench_building: cannot write %s\n", octomap_file.c_str());
      return 1;
    }
  }

  // The build's freed tree back to the system: a robot maps in a process of its own, and here
  // the components' threads allocate from other malloc arenas, which would not reuse it.
  malloc_trim(0);
  const std::string o = objects_file.string();
  if (a.plan_only) {
    // The planner component's options (below) on the world's camera, walls and graph.
    planning::PlannerOptions po = sim::planner_options(w);
    po.views_per_pair = 2;
    po.detection_vote_cells = 2;
    po.tilt_at_final_zoom = true;
    po.cover_free_cells = true;
    const auto problem =
        tools::planning_problem(w, {world_file.string(), "", o, {}, "", {}}, po.cell_size);
    t = Clock::now();
    const std::shared_ptr<const octomap::OcTree> tree = planning::load_octomap(octomap_file);
    std::printf("%-34s %8.2f s\n", "OctoMap file read", since(t));
    planning::OctoMapPlannerOptions oo;
    oo.threads = a.threads;
    t = Clock::now();
    const double cpu0 = cpu_seconds();
    const auto plan = planning::plan_views_octomap(problem, *tree, po, oo);
    std::printf(
        "%-34s %8.2f s  CPU %.2f s  (%zu views, %zu locations, %zu cells, %zu rays in %.2f "
        "s of threads)\n",
        "plan (plan_views_octomap)", since(t), cpu_seconds() - cpu0, plan.plan.views().size(),
        plan.locations.size(), plan.cells.size(), plan.rays_cast, plan.ray_seconds);
    std::printf("%-34s %016llx\n", "plan digest",
                static_cast<unsigned long long>(plan_digest(plan.plan)));
    std::printf("%-34s %8.1f MB\n", "peak RSS", peak_rss_mb());
    return 0;
  }
  // The planner's parameters are launch_scripts/search.params.yaml's.
  const std::string launch =
      "executor: {threads: 2}\n"
      "components:\n"
      "  - {name: sim, class: lookout::sim::Simulator, parameters: {world: '" +
      world_file.string() + "', camera_rate: 1.0, scan_rate: 0.0, state_rate: 5.0, " +
      "frame_on_motion: false, octomap_resolution: 0}}\n"
      "  - {name: planner, class: lookout::search::Planner, parameters: {objects_file: '" +
      o + "', octomap: '" + octomap_file.string() +
      "', planner: octomap, views_per_pair: 2, detection_vote_cells: 2, "
      "tilt_at_final_zoom: true, cover_free_cells: true}}\n"
      "  - {name: vision, class: lookout::bench::InstantVision}\n"
      "  - {name: search, class: lookout::search::SearchManager, parameters: {objects_file: '" +
      o + "', run_dir: '" + (dir / "run").string() + "', shutdown_when_done: true}}\n";
  int status = 1;
  try {
    auto& registry = runtime::ComponentRegistry::instance();
    auto d = runtime::parse_launch(launch, "bench_building",
                                   [&](const std::string& c) { return registry.contains(c); });
    const auto level = runtime::parse_log_level(a.log_level);
    for (auto& c : d.components) c.log_level = level;
    runtime::ContextOptions co;
    auto context = runtime::Context::create(co);
    t = Clock::now();
    std::vector<std::shared_ptr<runtime::Node>> nodes;
    std::shared_ptr<bench::InstantVision> vision;
    for (const auto& c : d.components) {
      const auto t_node = Clock::now();
      nodes.push_back(registry.create(c.class_name, d.node_options(c, context)));
      if (auto v = std::dynamic_pointer_cast<bench::InstantVision>(nodes.back())) vision = v;
      std::printf("%-34s %8.2f s\n", ("start " + c.name).c_str(), since(t_node));
    }
    runtime::NodeOptions wo;
    wo.context = context;
    wo.name = "plan_watch";
    wo.log_level = level;
    auto watch = std::make_shared<PlanWatch>(wo);
    nodes.push_back(watch);
    runtime::Executor executor(context, d.threads);
    for (const auto& n : nodes) executor.add_node(n);
    const auto spin_start = Clock::now();
    const double spin_cpu = cpu_seconds();
    executor.spin();
    const double wall = since(spin_start);
    const double search_cpu = cpu_seconds() - spin_cpu;
    for (const auto& n : nodes) executor.remove_node(n);
    {
      std::lock_guard lock(watch->mutex_);
      if (watch->first_) {
        std::printf("%-34s %8.2f s  (%zu views, %zu plans published)\n",
                    "first plan, after the search began",
                    std::chrono::duration<double>(*watch->first_ - spin_start).count(),
                    watch->views_, watch->plans_);
      } else {
        std::printf("no plan with views came%s%s\n", watch->error_.empty() ? "" : ": ",
                    watch->error_.c_str());
      }
    }
    const double in_vision = vision ? vision->seconds_in_vision() : 0.0;
    std::printf("%-34s %8.2f s  CPU %.2f s (the process, vision's stand-in included)\n",
                "search wall time", wall, search_cpu);
    std::printf("%-34s %8.2f s  (%llu looks answered)\n", "search wall time outside vision",
                wall - in_vision, static_cast<unsigned long long>(vision ? vision->answered() : 0));
    std::ifstream in(dir / "run" / "results.json");
    const auto j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_discarded()) {
      std::printf("results.json: missing or not JSON in %s\n", (dir / "run").c_str());
    } else {
      std::printf("results: state %s, %d views, robot time %.0f s, %zu unreachable nodes\n",
                  j.value("state", std::string("?")).c_str(), j.value("views_processed", 0),
                  j.value("robot_time_s", 0.0),
                  j.contains("unreachable_nodes") ? j["unreachable_nodes"].size() : 0u);
      if (j.value("state", std::string()) == "done") status = 0;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_building: %s\n", e.what());
    status = 1;
  }
  std::printf("%-34s %8.1f MB\n", "peak RSS", peak_rss_mb());
  std::printf("%-34s %8.2f s\n", "process CPU (user + system)", cpu_seconds());
  return status;
}
