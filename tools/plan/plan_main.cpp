// lookout-plan: plans the views of a search in a world file and shows the plan (issue 3).
//   lookout-plan [--world FILE] [--map map.yaml] [--graph graph.yaml] [--objects-file FILE]
//                [--objects NAME,...] [--solver greedy|ilp] [--json OUT] [--png OUT]
//                [--cell-size M] [--directions N] [--views-per-pair N] [--start NODE]
//                [--rooms ID,...] [--planner grid|octomap] [--octomap FILE.bt|.ot] [--resolution M]
//                [--robots N]
// With --map and --objects-file it plans from what a robot has (a map_server map, an objects
// file); the world then gives only the navigation graph, the start node and the camera. With
// --graph (a navigation graph file, `lookout graph` writes one) or without a world, whose graph
// is then built from the map, no world is needed: the camera is the paper's.
// Prints one row per room like the paper's Table 1. Angles in the JSON are radians (map frame).
// With --robots N it also shares the plan's rooms out among N robots starting at the start node
// (planning/room_allocation) and prints the modeled makespan of each rule against one robot's.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "drivers/sim/planning_map.hpp"
#include "drivers/sim/world.hpp"
#include "planning/grid_planner.hpp"
#include "planning/room_allocation.hpp"
#include "tools/cli.hpp"
#include "tools/problem.hpp"
#ifdef LOOKOUT_HAVE_GLPK
#include "planning/ilp_cover.hpp"
#endif
#ifdef LOOKOUT_HAVE_OCTOMAP
#include "drivers/sim/octomap_builder.hpp"
#include "planning/octomap_planner.hpp"
#endif

namespace {

using namespace lookout;

struct Args {
  std::string world, map, graph, objects_file, json, png, solver = "greedy", planner = "grid",
                                                          octomap;
  double resolution = 0.05;
  std::vector<std::string> objects;
  std::vector<int> rooms;
  std::optional<int> start;
  int robots = 0;
  planning::PlannerOptions options;
};

const tools::Usage cli(
    "lookout-plan",
    "usage: lookout-plan [--world FILE] [--map map.yaml] [--graph graph.yaml]\n"
    "                    [--objects-file FILE] [--objects NAME,...] [--solver greedy|ilp]\n"
    "                    [--json OUT] [--png OUT] [--cell-size M] [--directions N]\n"
    "                    [--views-per-pair N] [--start NODE] [--rooms ID,...]\n"
    "                    [--planner grid|octomap] [--octomap FILE.bt|.ot] [--resolution M]\n"
    "                    [--robots N]\n"
    "  without --world: --map and --objects-file, and --graph or a graph built from the map\n");

[[noreturn]] void usage(const std::string& error) {
  cli.fail(error);
}

double number(const std::string& key, const std::string& text) {
  return cli.number(key, text);
}

int integer(const std::string& key, const std::string& text) {
  return static_cast<int>(cli.integer(key, text, 0, 1 << 30));
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string key = argv[i];
    if (key == "-h" || key == "--help") usage("help");
    const std::string value = cli.value(argc, argv, i);
    if (key == "--world") {
      a.world = value;
    } else if (key == "--map") {
      a.map = value;
    } else if (key == "--graph") {
      a.graph = value;
    } else if (key == "--objects-file") {
      a.objects_file = value;
    } else if (key == "--objects") {
      a.objects = tools::split_list(value);
    } else if (key == "--rooms") {
      for (const std::string& id : tools::split_list(value)) a.rooms.push_back(integer(key, id));
    } else if (key == "--solver") {
      if (value != "greedy" && value != "ilp") usage("--solver must be greedy or ilp");
      a.solver = value;
    } else if (key == "--planner") {
      if (value != "grid" && value != "octomap") usage("--planner must be grid or octomap");
      a.planner = value;
    } else if (key == "--octomap") {
      a.octomap = value;
    } else if (key == "--resolution") {
      a.resolution = number(key, value);
    } else if (key == "--json") {
      a.json = value;
    } else if (key == "--png") {
      a.png = value;
    } else if (key == "--cell-size") {
      a.options.cell_size = number(key, value);
    } else if (key == "--directions") {
      a.options.pan_directions = integer(key, value);
    } else if (key == "--views-per-pair") {
      a.options.views_per_pair = integer(key, value);
    } else if (key == "--start") {
      a.start = integer(key, value);
    } else if (key == "--robots") {
      a.robots = static_cast<int>(cli.integer(key, value, 1, 64));
    } else {
      usage("unknown option " + key);
    }
  }
  if (a.world.empty() && (a.map.empty() || a.objects_file.empty()))
    usage("--world is required, or --map and --objects-file");
  return a;
}

std::string initials(const std::vector<int>& objects, const std::vector<std::string>& names) {
  std::string s;
  for (int o : objects) s += static_cast<char>(std::toupper(names[o].empty() ? '?' : names[o][0]));
  return s;
}

std::string objects_label(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += static_cast<char>(std::toupper(n[0]));
  return s;
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// What the JSON and PNG writers need of a plan, whichever planner made it.
struct PlanReport {
  const planning::ViewPlan& plan;
  const planning::RoomSegmentation& rooms;
  const std::vector<int>& node_ids;     // GraphIndex position -> node id
  const planning::OccupancyGrid& grid;  // background of the PNG
  std::string planner;                  // grid | octomap
  // Where ObjectCellPair::cell lies (map frame, metres); z only for 3D locations.
  std::function<Eigen::Vector3d(std::size_t)> cell_position;
  bool has_height = false;
};

void write_json(const std::string& path, const PlanReport& r, const std::string& solver,
                double seconds) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  const auto& plan = r.plan;
  out << "{\n  \"planner\": " << json_string(r.planner)
      << ",\n  \"solver\": " << json_string(solver) << ",\n  \"objects\": [";
  for (std::size_t o = 0; o < plan.object_names().size(); ++o)
    out << (o ? ", " : "") << json_string(plan.object_names()[o]);
  out << "],\n  \"rooms\": [\n";
  for (std::size_t k = 0; k < plan.room_stats.size(); ++k) {
    const auto& st = plan.room_stats[k];
    out << "    {\"id\": " << st.room << ", \"nodes\": [";
    const auto& room = r.rooms.rooms[k];
    for (std::size_t n = 0; n < room.nodes.size(); ++n)
      out << (n ? ", " : "") << r.node_ids[room.nodes[n]];
    out << "], \"area_m2\": " << st.area << ", \"nodes_used\": " << st.nodes_used
        << ", \"searches\": " << st.searches << ", \"tilt_views\": " << st.tilt_views
        << ", \"candidate_views\": " << st.candidate_views << ", \"pairs\": " << st.pairs
        << ", \"uncovered_pairs\": " << st.uncovered_pairs
        << ", \"plan_seconds\": " << st.plan_seconds << "}"
        << (k + 1 < plan.room_stats.size() ? "," : "") << "\n";
  }
  out << "  ],\n  \"room_order\": [";
  for (std::size_t k = 0; k < plan.room_order.size(); ++k)
    out << (k ? ", " : "") << plan.room_order[k];
  out << "],\n  \"node_order\": [";
  const auto nodes = plan.node_order();
  for (std::size_t k = 0; k < nodes.size(); ++k) out << (k ? ", " : "") << nodes[k];
  out << "],\n  \"views\": [\n";
  const auto active = plan.active_views();
  for (std::size_t k = 0; k < active.size(); ++k) {
    const auto& v = plan.views()[active[k]];
    out << "    {\"node\": " << v.node_id << ", \"room\": " << v.room << ", \"pan\": " << v.pan
        << ", \"tilt\": " << v.tilt << ", \"tilt_view\": " << (v.tilt_view ? "true" : "false")
        << ", \"objects\": [";
    for (std::size_t o = 0; o < v.objects.size(); ++o)
      out << (o ? ", " : "") << json_string(plan.object_names()[v.objects[o]]);
    out << "], \"pairs\": " << v.pairs.size() << "}" << (k + 1 < active.size() ? "," : "") << "\n";
  }
  out << "  ],\n  \"uncovered\": [";
  for (std::size_t k = 0; k < plan.uncovered.size(); ++k) {
    const auto& p = plan.uncovered[k];
    const Eigen::Vector3d c = r.cell_position(p.cell);
    out << (k ? ", " : "") << "{\"object\": " << json_string(plan.object_names()[p.object])
        << ", \"x\": " << c.x() << ", \"y\": " << c.y();
    if (r.has_height) out << ", \"z\": " << c.z();
    out << "}";
  }
  out << "],\n  \"stats\": {\"views\": " << active.size() << ", \"nodes_used\": " << nodes.size()
      << ", \"uncovered_pairs\": " << plan.uncovered.size() << ", \"seconds\": " << seconds
      << "}\n}\n";
}

void write_png(const std::string& path, const PlanReport& r, const planning::LineMap& map,
               const planning::NavigationGraph& graph, const planning::PlannerOptions& options) {
  const double scale = 60.0;  // px per metre
  const auto& g = r.grid;
  const int w = static_cast<int>(g.width() * g.resolution() * scale);
  const int h = static_cast<int>(g.height() * g.resolution() * scale);
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  auto px = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector2d q = (p - g.origin()) * scale;
    return cv::Point(static_cast<int>(q.x()), h - 1 - static_cast<int>(q.y()));
  };
  const double res = g.resolution();
  for (std::size_t c = 0; c < g.size(); ++c) {
    const auto centre = g.centre(c);
    const cv::Point a = px(centre - Eigen::Vector2d(res / 2, res / 2));
    const cv::Point b = px(centre + Eigen::Vector2d(res / 2, res / 2));
    const cv::Scalar colour = g.occupied(c) ? cv::Scalar(190, 190, 190)
                              : g.state(c) == planning::CellState::kFree
                                  ? cv::Scalar(250, 250, 250)
                                  : cv::Scalar(230, 230, 230);
    cv::rectangle(img, a, b, colour, cv::FILLED);
    cv::rectangle(img, a, b, cv::Scalar(235, 235, 235), 1);
  }
  const auto& plan = r.plan;
  // 3D candidate locations (octomap planner): the cells some planned view covers, as dots.
  if (r.has_height) {
    std::set<std::size_t> cells;
    for (std::size_t v : plan.active_views())
      for (const auto& p : plan.views()[v].pairs) cells.insert(p.cell);
    for (std::size_t c : cells)
      cv::circle(img, px(r.cell_position(c).head<2>()), 2, cv::Scalar(120, 170, 120), cv::FILLED);
  }
  // Field-of-view wedges of the base views, reaching out to the farthest planned cell.
  cv::Mat overlay = img.clone();
  const std::vector<cv::Scalar> palette = {{60, 120, 230}, {60, 180, 60},  {200, 90, 60},
                                           {40, 170, 200}, {170, 60, 170}, {120, 120, 40}};
  for (std::size_t v : plan.active_views()) {
    const auto& view = plan.views()[v];
    if (view.tilt_view) continue;
    Eigen::Vector2d origin{0, 0};
    for (const auto& n : graph.nodes)
      if (n.id == view.node_id) origin = n.position();
    double reach = 0.5;
    for (const auto& p : view.pairs)
      reach = std::max(reach, (r.cell_position(p.cell).head<2>() - origin).norm());
    const double half = options.horizontal_fov / 2;
    std::vector<cv::Point> poly{px(origin)};
    for (int k = 0; k <= 12; ++k) {
      const double a = view.pan - half + 2 * half * k / 12;
      poly.push_back(px(origin + reach * Eigen::Vector2d(std::cos(a), std::sin(a))));
    }
    const cv::Scalar colour =
        palette[static_cast<std::size_t>(view.objects.front()) % palette.size()];
    cv::fillConvexPoly(overlay, poly, colour);
    const Eigen::Vector2d label =
        origin + 0.7 * reach * Eigen::Vector2d(std::cos(view.pan), std::sin(view.pan));
    cv::putText(img, initials(view.objects, plan.object_names()), px(label),
                cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  cv::addWeighted(overlay, 0.25, img, 0.75, 0, img);
  for (const auto& s : map.segments)
    cv::line(img, px(s.a), px(s.b), cv::Scalar(0, 0, 0), 2, cv::LINE_AA);
  for (const auto& e : graph.edges) {
    Eigen::Vector2d a{0, 0}, b{0, 0};
    for (const auto& n : graph.nodes) {
      if (n.id == e.from) a = n.position();
      if (n.id == e.to) b = n.position();
    }
    cv::line(img, px(a), px(b), cv::Scalar(150, 150, 150), 1, cv::LINE_AA);
  }
  std::set<int> used;
  for (int id : plan.node_order()) used.insert(id);
  for (const auto& n : graph.nodes) {
    const cv::Point p = px(n.position());
    const cv::Scalar colour = n.is_door          ? cv::Scalar(0, 140, 255)
                              : used.count(n.id) ? cv::Scalar(0, 0, 200)
                                                 : cv::Scalar(120, 120, 120);
    cv::circle(img, p, 6, colour, cv::FILLED, cv::LINE_AA);
    cv::putText(img, std::to_string(n.id), p + cv::Point(7, -7), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  // One mark per uncovered cell, whatever the number of objects left uncovered there.
  std::set<std::size_t> uncovered_cells;
  for (const auto& p : plan.uncovered) uncovered_cells.insert(p.cell);
  for (std::size_t c : uncovered_cells)
    cv::drawMarker(img, px(r.cell_position(c).head<2>()), cv::Scalar(0, 0, 255),
                   cv::MARKER_TILTED_CROSS, r.has_height ? 4 : 6);
  if (!cv::imwrite(path, img)) throw std::runtime_error("cannot write " + path);
}

void write_outputs(const Args& args, const PlanReport& report, const planning::LineMap& map,
                   const planning::NavigationGraph& graph, const planning::PlannerOptions& options,
                   double seconds) {
  if (!args.json.empty()) write_json(args.json, report, args.solver, seconds);
  if (!args.png.empty()) write_png(args.png, report, map, graph, options);
}

// The plan's rooms shared out among `robots` robots that all start where the plan starts: the
// modeled makespan of each rule, against one robot visiting every room.
void print_allocation(const planning::ViewPlan& plan, const planning::PlanningProblem& problem,
                      int robots) {
  const planning::GraphIndex graph(problem.graph);
  const std::vector<planning::RoomJob> jobs = planning::room_jobs(plan, graph);
  const std::size_t start = planning::start_index(graph, problem);
  double work = 0.0;
  for (const auto& j : jobs) work += j.search_seconds;
  std::printf("rooms to share: %zu, modeled search time %.0f s in all (zoom frames not counted)\n",
              jobs.size(), work);
  const auto fleet = [&](int n) {
    std::vector<planning::RobotStart> out;
    for (int r = 0; r < n; ++r) out.push_back({"robot" + std::to_string(r + 1), start, 0.0});
    return out;
  };
  planning::AllocationOptions one;
  const double alone = planning::allocate_rooms(graph, jobs, fleet(1), one).makespan;
  std::printf("1 robot: makespan %.0f s\n", alone);
  for (const auto rule :
       {planning::AllocationRule::Greedy, planning::AllocationRule::SequentialAuction}) {
    planning::AllocationOptions options;
    options.rule = rule;
    const planning::RoomAllocation a =
        planning::allocate_rooms(graph, jobs, fleet(robots), options);
    std::printf("%d robots, %s: makespan %.0f s, %.2f of one robot's\n", robots,
                planning::to_string(rule), a.makespan, a.makespan / alone);
    for (std::size_t r = 0; r < a.routes.size(); ++r) {
      std::printf("  robot%zu: %.0f s, rooms", r + 1, a.routes[r].finish_seconds);
      for (int room : a.routes[r].rooms) std::printf(" %d", room);
      std::printf("\n");
    }
    if (!a.unreachable.empty()) std::printf("  unreachable rooms: %zu\n", a.unreachable.size());
  }
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse(argc, argv);
  try {
    std::optional<sim::World> world;
    if (!args.world.empty()) world = sim::load_world(args.world);
    const planning::PlannerOptions options =
        world ? sim::planner_options(*world, args.options) : args.options;
    const std::string name =
        world ? world->name : std::filesystem::path(args.map).parent_path().filename().string();
    tools::ProblemSources sources{args.world,   args.map,   args.objects_file,
                                  args.objects, args.graph, {}};
    planning::PlanningProblem problem =
        tools::planning_problem(world ? &*world : nullptr, sources, options.cell_size);
    if (args.start) problem.start_node = *args.start;
    problem.rooms = args.rooms;
    planning::SetCoverSolver solver = planning::lazy_greedy_cover;
    if (args.solver == "ilp") {
#ifdef LOOKOUT_HAVE_GLPK
      solver = [](const planning::SetCoverInstance& i) { return planning::ilp_cover(i); };
#else
      throw std::invalid_argument("--solver ilp: built without GLPK (apt-get install libglpk-dev)");
#endif
    }
    if (args.planner == "octomap") {
#ifdef LOOKOUT_HAVE_OCTOMAP
      std::unique_ptr<octomap::OcTree> tree;
      if (!args.octomap.empty()) {
        tree = planning::load_octomap(args.octomap);
      } else {
        if (!world)
          throw std::invalid_argument("--planner octomap: --octomap or --world is needed");
        sim::OctoMapBuildOptions build;
        build.resolution = args.resolution;
        tree = sim::build_octomap(*world, build);
      }
      const auto t0 = std::chrono::steady_clock::now();
      const auto op = planning::plan_views_octomap(problem, *tree, options, {}, solver);
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf(
          "%s (%s, octomap): %zu views at %zu nodes, %zu uncovered pairs, %.1f ms; "
          "%zu locations in %zu cells, %zu rays\n",
          name.c_str(), args.solver.c_str(), op.plan.active_view_count(),
          op.plan.node_order().size(), op.plan.uncovered.size(), seconds * 1e3, op.locations.size(),
          op.cells.size(), op.rays_cast);
      for (const auto& st : op.plan.room_stats)
        std::printf("room %d: %d nodes, %d used, %d searches (%d tilt), %d pairs, %d uncovered\n",
                    st.room, st.nodes, st.nodes_used, st.searches, st.tilt_views, st.pairs,
                    st.uncovered_pairs);
      const planning::OccupancyGrid background =
          problem.grid ? *problem.grid : planning::rasterize(problem.map, options.cell_size);
      const PlanReport report{op.plan,     op.rooms,
                              op.node_ids, background,
                              "octomap",   [&op](std::size_t c) { return op.cells.at(c).centre; },
                              true};
      write_outputs(args, report, problem.map, problem.graph, options, seconds);
      if (args.robots > 0) print_allocation(op.plan, problem, args.robots);
      return 0;
#else
      throw std::invalid_argument("--planner octomap: built without OctoMap");
#endif
    }
    const auto t0 = std::chrono::steady_clock::now();
    const planning::GridPlan gp = planning::plan_views(problem, options, solver);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto& plan = gp.plan;
    std::printf("%s (%s): %zu views at %zu nodes, %zu uncovered pairs, %.1f ms\n", name.c_str(),
                args.solver.c_str(), plan.active_view_count(), plan.node_order().size(),
                plan.uncovered.size(), seconds * 1e3);
    std::printf("%-5s %-8s %9s %6s %11s %9s %6s %10s %8s\n", "room", "objects", "area_m2", "nodes",
                "nodes_used", "searches", "tilt", "uncovered", "time_ms");
    for (const auto& st : plan.room_stats) {
      std::printf("%-5d %-8s %9.1f %6d %11d %9d %6d %10d %8.2f\n", st.room,
                  objects_label(plan.object_names()).c_str(), st.area, st.nodes, st.nodes_used,
                  st.searches, st.tilt_views, st.uncovered_pairs, st.plan_seconds * 1e3);
    }
    const PlanReport report{gp.plan,
                            gp.rooms,
                            gp.node_ids,
                            gp.grid,
                            "grid",
                            [&gp](std::size_t c) {
                              const Eigen::Vector2d p = gp.grid.centre(c);
                              return Eigen::Vector3d(p.x(), p.y(), 0.0);
                            },
                            false};
    write_outputs(args, report, problem.map, problem.graph, options, seconds);
    if (args.robots > 0) print_allocation(gp.plan, problem, args.robots);
  } catch (const std::exception& e) {
    std::cerr << "lookout-plan: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
