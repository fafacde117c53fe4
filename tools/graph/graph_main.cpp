// lookout-graph: a navigation graph from a saved map (issue 24; planning/graph_from_map.hpp).
//
//   lookout graph --map map.yaml --out graph.yaml [--spacing M] [--robot-radius M]
//                 [--door-width M] [--min-room-area M2] [--image graph.png]
//
// Reads a ROS map_server map (with the planner component's reader), builds the graph a robot
// would drop while exploring it, door nodes at the narrow passages between rooms, and writes it
// as a navigation graph file (docs/world_format.md, "Navigation graph file"); --image draws it
// over the map, each room in its own colour, doors red.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>

#include "components/search/conversions.hpp"
#include "planning/graph_file.hpp"
#include "planning/graph_from_map.hpp"
#include "planning/rooms.hpp"
#include "tools/cli.hpp"

namespace {

using namespace lookout;

const tools::Usage cli("lookout-graph",
                       "usage: lookout graph --map map.yaml --out graph.yaml [--spacing M]\n"
                       "                     [--robot-radius M] [--door-width M]\n"
                       "                     [--min-room-area M2] [--image graph.png]\n"
                       "  --spacing M        distance between nodes (default 1.0)\n"
                       "  --robot-radius M   clearance of nodes and edges (default 0.3)\n"
                       "  --door-width M     passages narrower than this between rooms get a door "
                       "node (default 1.2)\n"
                       "  --min-room-area M2 open area a room needs (default 1.0)\n");

// The map with the graph: free white, occupied black, unknown grey, nodes by room, doors red.
void write_image(const std::string& path, const planning::OccupancyGrid& g,
                 const planning::NavigationGraph& graph) {
  const int scale = std::max(1, static_cast<int>(0.05 / g.resolution() * 2 + 0.5));
  cv::Mat img(g.height() * scale, g.width() * scale, CV_8UC3);
  for (std::size_t c = 0; c < g.size(); ++c) {
    const cv::Scalar colour = g.occupied(c) ? cv::Scalar(0, 0, 0)
                              : g.state(c) == planning::CellState::kFree
                                  ? cv::Scalar(255, 255, 255)
                                  : cv::Scalar(205, 205, 205);
    const int x = g.column(c) * scale, y = (g.height() - 1 - g.row(c)) * scale;
    cv::rectangle(img, {x, y}, {x + scale - 1, y + scale - 1}, colour, cv::FILLED);
  }
  auto px = [&](const planning::NavigationNode& n) {
    const Eigen::Vector2d q = (n.position() - g.origin()) / g.resolution() * scale;
    return cv::Point(static_cast<int>(q.x()), g.height() * scale - 1 - static_cast<int>(q.y()));
  };
  const planning::GraphIndex index(graph);
  const auto rooms = planning::split_rooms(index);
  for (const auto& e : graph.edges)
    cv::line(img, px(graph.nodes[index.index_of(e.from)]), px(graph.nodes[index.index_of(e.to)]),
             cv::Scalar(170, 170, 170), 1, cv::LINE_AA);
  const cv::Scalar palette[] = {{200, 110, 40}, {60, 160, 60},  {40, 140, 220},
                                {170, 60, 170}, {40, 170, 170}, {120, 120, 40}};
  for (std::size_t k = 0; k < index.size(); ++k) {
    const int room = rooms.room_of_node[k];
    const cv::Scalar colour = room < 0 ? cv::Scalar(30, 30, 220) : palette[room % 6];
    cv::circle(img, px(index.node(k)), room < 0 ? 4 : 3, colour, cv::FILLED, cv::LINE_AA);
  }
  if (!cv::imwrite(path, img)) throw std::runtime_error("cannot write the image " + path);
}

}  // namespace

int main(int argc, char** argv) {
  std::string map, out, image;
  planning::GraphFromMapOptions options;
  for (int i = 1; i < argc; ++i) {
    const std::string key = argv[i];
    if (key == "-h" || key == "--help") {
      std::cout << "lookout graph: a navigation graph from a saved map\n";
      cli.fail("help");
    }
    const std::string value = cli.value(argc, argv, i);
    if (key == "--map") {
      map = value;
    } else if (key == "--out") {
      out = value;
    } else if (key == "--image") {
      image = value;
    } else if (key == "--spacing") {
      options.spacing = cli.number(key, value);
    } else if (key == "--robot-radius") {
      options.robot_radius = cli.number(key, value);
    } else if (key == "--door-width") {
      options.door_width = cli.number(key, value);
    } else if (key == "--min-room-area") {
      options.min_room_area = cli.number(key, value);
    } else {
      cli.fail("unknown option " + key);
    }
  }
  if (map.empty()) cli.fail("--map is required");
  if (out.empty()) cli.fail("--out is required");
  try {
    planning::validate(options);
  } catch (const std::invalid_argument& e) {
    cli.fail(e.what());
  }
  try {
    const planning::OccupancyGrid grid = search::to_native_grid(search::load_map_file(map));
    const planning::MapGraph built = planning::graph_from_map(grid, options);
    const planning::GraphIndex index(built.graph);
    const auto rooms = planning::split_rooms(index);
    char comment[512];
    std::snprintf(comment, sizeof comment,
                  "Navigation graph built by lookout graph from %s\n"
                  "spacing %.2f m, robot radius %.2f m, door width %.2f m, min room area %.2f m^2\n"
                  "%zu nodes (%zu doors), %zu edges, %zu rooms",
                  std::filesystem::path(map).filename().c_str(), options.spacing,
                  options.robot_radius, options.door_width, options.min_room_area,
                  built.graph.nodes.size(), built.doors, built.graph.edges.size(),
                  rooms.rooms.size());
    planning::write_graph_file(out, built.graph, comment);
    if (!image.empty()) write_image(image, grid, built.graph);
    std::printf("%s: %zu nodes (%zu doors), %zu edges, %zu rooms, %zu regions -> %s\n", map.c_str(),
                built.graph.nodes.size(), built.doors, built.graph.edges.size(), rooms.rooms.size(),
                built.regions, out.c_str());
  } catch (const std::exception& e) {
    std::cerr << "lookout-graph: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
