// lookout-octomap: builds the 3D OctoMap of a world file by simulated depth sweeps from its
// navigation nodes, or evaluates the grid and OctoMap planners' true coverage on it (issue 7).
//   lookout-octomap --world FILE --out FILE.bt [--resolution M] [--step DEG]
//   lookout-octomap --world FILE --evaluate [--octomap FILE.bt|.ot] [--map map.yaml]
//                   [--graph graph.yaml] [--objects-file FILE] [--resolution M] [--step DEG]
//                   [--detection-vote-cells N] [--tilt-at-final-zoom] [--views-per-pair N]
// With --octomap, --map and --objects-file the planners plan from what a robot has (an OctoMap, a
// map_server map, an objects file) and --graph a navigation graph file (`lookout graph`); the world
// gives the camera, the true coverage and, without --graph, the graph.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "drivers/sim/octomap_builder.hpp"
#include "drivers/sim/world.hpp"
#include "planning/octomap_planner.hpp"
#include "planning/view_planner.hpp"
#include "tools/cli.hpp"
#include "tools/octomap/coverage.hpp"
#include "tools/problem.hpp"

namespace {

using namespace lookout;

struct Args {
  std::string world, out, octomap, map, graph, objects_file;
  bool evaluate = false;
  sim::OctoMapBuildOptions build;
  // The robot model of the launch files (planner and evaluation alike); defaults: the paper's.
  double detection_vote_cells = 1.0;
  bool tilt_at_final_zoom = false;
  int views_per_pair = 1;
};

const tools::Usage cli(
    "lookout-octomap",
    "usage: lookout-octomap --world FILE --out FILE.bt [--resolution M] [--step DEG]\n"
    "       lookout-octomap --world FILE --evaluate [--octomap FILE.bt|.ot]\n"
    "                       [--map map.yaml] [--graph graph.yaml] [--objects-file FILE]\n"
    "                       [--resolution M] [--step DEG]\n"
    "                       [--detection-vote-cells N] [--tilt-at-final-zoom]\n"
    "                       [--views-per-pair N]\n");

[[noreturn]] void usage(const std::string& error) {
  cli.fail(error);
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string key = argv[i];
    if (key == "-h" || key == "--help") usage("help");
    if (key == "--evaluate") {
      a.evaluate = true;
      continue;
    }
    if (key == "--tilt-at-final-zoom") {
      a.tilt_at_final_zoom = true;
      continue;
    }
    const std::string value = cli.value(argc, argv, i);
    if (key == "--world") {
      a.world = value;
    } else if (key == "--out") {
      a.out = value;
    } else if (key == "--octomap") {
      a.octomap = value;
    } else if (key == "--map") {
      // An OctoMap here is the option's old meaning, kept: --octomap now names it.
      const std::string ext = std::filesystem::path(value).extension().string();
      (ext == ".bt" || ext == ".ot" ? a.octomap : a.map) = value;
    } else if (key == "--graph") {
      a.graph = value;
    } else if (key == "--objects-file") {
      a.objects_file = value;
    } else if (key == "--resolution") {
      a.build.resolution = cli.number(key, value);
      if (!(a.build.resolution > 0.0)) usage("--resolution must be > 0");
    } else if (key == "--step") {
      a.build.angular_step_deg = cli.number(key, value);
    } else if (key == "--detection-vote-cells") {
      a.detection_vote_cells = cli.number(key, value);
    } else if (key == "--views-per-pair") {
      a.views_per_pair = static_cast<int>(cli.integer(key, value, 0, 1 << 30));
    } else {
      usage("unknown option " + key);
    }
  }
  if (a.world.empty()) usage("--world is required");
  if (!a.evaluate && a.out.empty()) usage("--out is required (or --evaluate)");
  if (!a.evaluate &&
      !(a.octomap.empty() && a.map.empty() && a.graph.empty() && a.objects_file.empty()))
    usage(
        "--octomap, --map, --graph and --objects-file are for --evaluate (a map is built from a "
        "world)");
  return a;
}

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void print_coverage(const char* name, const tools::CoverageResult& c, double ms) {
  std::printf("%-16s %6zu %8zu %10zu %8zu %9.2f%% %9zu %8zu %9.1f\n", name, c.views, c.pairs,
              c.coverable, c.covered, 100.0 * c.coverage(), c.missed_occluded, c.missed_outside,
              ms);
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse(argc, argv);
  try {
    const sim::World world = sim::load_world(args.world);
    std::shared_ptr<octomap::OcTree> tree;
    sim::OctoMapBuildStats st;
    const auto t0 = std::chrono::steady_clock::now();
    if (!args.octomap.empty()) {
      tree = planning::load_octomap(args.octomap);
    } else {
      tree = sim::build_octomap(world, args.build, &st);
    }
    const double build_s = since(t0);
    if (!args.evaluate) {
      if (!tree->writeBinary(args.out)) throw std::runtime_error("cannot write " + args.out);
      std::printf("%s: %zu sweeps, %zu points, %zu leaf voxels at %.3f m, %.2f s -> %s\n",
                  world.name.c_str(), st.sweeps, st.points, tree->getNumLeafNodes(),
                  tree->getResolution(), build_s, args.out.c_str());
      return 0;
    }
    planning::PlannerOptions options = sim::planner_options(world);
    options.detection_vote_cells = args.detection_vote_cells;
    options.tilt_at_final_zoom = args.tilt_at_final_zoom;
    options.views_per_pair = args.views_per_pair;
    options.validate();
    const planning::PlanningProblem problem = tools::planning_problem(
        &world, {args.world, args.map, args.objects_file, {}, args.graph, {}}, options.cell_size);
    std::printf("%s: octomap %zu leaf voxels at %.3f m (%s, %.2f s)\n", world.name.c_str(),
                tree->getNumLeafNodes(), tree->getResolution(),
                args.octomap.empty() ? "built" : args.octomap.c_str(), build_s);
    std::printf("%-16s %6s %8s %10s %8s %10s %9s %8s %9s\n", "planner", "views", "pairs",
                "coverable", "covered", "coverage", "occluded", "outside", "plan_ms");
    planning::PlannerOptions free_cells = options;
    free_cells.cover_free_cells = true;
    const planning::GridViewPlanner grid(options), grid_free(free_cells);
    const planning::OctoMapViewPlanner octo(tree, options);
    for (const planning::ViewPlanner* p :
         std::initializer_list<const planning::ViewPlanner*>{&grid, &grid_free, &octo}) {
      const auto p0 = std::chrono::steady_clock::now();
      const planning::ViewPlan plan = p->plan(problem);
      const double ms = since(p0) * 1e3;
      const auto c =
          tools::true_coverage(world, plan, problem.objects, options, 0.05, &problem.graph);
      const std::string name = p == &grid_free ? "grid+free_cells" : p->name();
      print_coverage(name.c_str(), c, ms);
    }
  } catch (const std::exception& e) {
    std::cerr << "lookout-octomap: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
