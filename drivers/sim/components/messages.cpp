#include "drivers/sim/components/messages.hpp"

#include "drivers/sim/laser_map.hpp"
#include "planning/octomap_planner.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <stdexcept>

namespace lookout::sim {

nav_msgs::msg::OccupancyGrid occupancy_grid(const World& world, double resolution,
                                            const std::string& frame_id) {
  if (!(resolution > 0) || !std::isfinite(resolution)) {
    throw std::invalid_argument("occupancy_grid: resolution must be positive");
  }
  // The message carries a float: build with exactly that, so readers find the same cells.
  resolution = static_cast<double>(static_cast<float>(resolution));
  LaserMap map = build_laser_map(world, resolution);
  nav_msgs::msg::OccupancyGrid grid;
  grid.header.frame_id = frame_id;
  grid.info.resolution = static_cast<float>(resolution);
  grid.info.width = static_cast<uint32_t>(map.width);
  grid.info.height = static_cast<uint32_t>(map.height);
  grid.info.origin.position.x = map.origin.x();
  grid.info.origin.position.y = map.origin.y();
  grid.info.origin.orientation.w = 1.0;
  grid.data = std::move(map.cells);
  return grid;
}

std::vector<int32_t> room_ids(const NavGraph& graph) {
  std::map<int, std::size_t> index;
  for (std::size_t i = 0; i < graph.nodes.size(); ++i) index[graph.nodes[i].id] = i;
  std::vector<std::vector<std::size_t>> adjacent(graph.nodes.size());
  for (const auto& e : graph.edges) {
    const std::size_t a = index.at(e.a), b = index.at(e.b);
    if (graph.nodes[a].door || graph.nodes[b].door) continue;
    adjacent[a].push_back(b);
    adjacent[b].push_back(a);
  }
  std::vector<int32_t> room(graph.nodes.size(), -2);
  int32_t next = 0;
  for (std::size_t i = 0; i < graph.nodes.size(); ++i) {
    if (graph.nodes[i].door) {
      room[i] = -1;
      continue;
    }
    if (room[i] != -2) continue;
    std::deque<std::size_t> open{i};
    room[i] = next;
    while (!open.empty()) {
      const std::size_t n = open.front();
      open.pop_front();
      for (std::size_t m : adjacent[n]) {
        if (room[m] == -2) {
          room[m] = next;
          open.push_back(m);
        }
      }
    }
    ++next;
  }
  return room;
}

lookout_msgs::msg::NavGraph nav_graph(const World& world, const std::string& frame_id) {
  lookout_msgs::msg::NavGraph g;
  g.header.frame_id = frame_id;
  const auto rooms = room_ids(world.graph);
  for (std::size_t i = 0; i < world.graph.nodes.size(); ++i) {
    const auto& n = world.graph.nodes[i];
    lookout_msgs::msg::NavNode m;
    m.id = n.id;
    m.x = n.position.x();
    m.y = n.position.y();
    m.is_door = n.door;
    m.room_id = rooms[i];
    g.nodes.push_back(m);
  }
  for (const auto& e : world.graph.edges) {
    lookout_msgs::msg::NavEdge m;
    m.source = e.a;
    m.target = e.b;
    g.edges.push_back(m);
  }
  return g;
}

sensor_msgs::msg::CameraInfo camera_info(const CameraRenderer& camera, double zoom) {
  sensor_msgs::msg::CameraInfo info;
  const auto& o = camera.options();
  info.width = static_cast<uint32_t>(o.width);
  info.height = static_cast<uint32_t>(o.height);
  info.distortion_model = "plumb_bob";
  info.d.assign(5, 0.0);
  const double f = camera.focal_length_px(zoom);
  // The renderer puts pixel i's centre at i + 0.5; ROS puts it at i.
  const double cx = (o.width - 1) / 2.0;
  const double cy = (o.height - 1) / 2.0;
  info.k = {f, 0, cx, 0, f, cy, 0, 0, 1};
  info.r = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  info.p = {f, 0, cx, 0, 0, f, cy, 0, 0, 0, 1, 0};
  return info;
}

octomap_msgs::msg::Octomap octomap_message(const octomap::OcTree& tree,
                                           const std::string& frame_id) {
  octomap_msgs::msg::Octomap m;
  m.header.frame_id = frame_id;
  m.binary = true;
  m.id = tree.getTreeType();
  m.resolution = tree.getResolution();
  const std::string data = planning::binary_data(tree);
  m.data.assign(data.begin(), data.end());
  return m;
}

}  // namespace lookout::sim
