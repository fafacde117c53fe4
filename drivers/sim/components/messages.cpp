#include "drivers/sim/components/messages.hpp"

#include "planning/octomap_planner.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <stdexcept>

namespace lookout::sim {

namespace {

bool inside(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p) {
  bool in = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      in = !in;
    }
  }
  return in;
}

class Raster {
 public:
  Raster(Eigen::Vector2d origin, double resolution, int width, int height)
      : origin_(origin),
        res_(resolution),
        w_(width),
        h_(height),
        cells_(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), -1) {}

  bool cell_of(const Eigen::Vector2d& p, int& cx, int& cy) const {
    cx = static_cast<int>(std::floor((p.x() - origin_.x()) / res_));
    cy = static_cast<int>(std::floor((p.y() - origin_.y()) / res_));
    return cx >= 0 && cy >= 0 && cx < w_ && cy < h_;
  }
  Eigen::Vector2d centre(int cx, int cy) const {
    return origin_ + Eigen::Vector2d((cx + 0.5) * res_, (cy + 0.5) * res_);
  }
  int8_t& at(int cx, int cy) {
    return cells_[static_cast<std::size_t>(cy) * static_cast<std::size_t>(w_) +
                  static_cast<std::size_t>(cx)];
  }
  // Every cell the segment passes through (dense sampling: no 4-connected gap).
  void segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const double len = (b - a).norm();
    const int steps = std::max(1, static_cast<int>(std::ceil(len / (res_ * 0.1))));
    for (int i = 0; i <= steps; ++i) {
      int cx, cy;
      if (cell_of(a + (b - a) * (static_cast<double>(i) / steps), cx, cy)) at(cx, cy) = 100;
    }
  }
  void polygon(const std::vector<Eigen::Vector2d>& fp) {
    for (std::size_t i = 0; i < fp.size(); ++i) segment(fp[i], fp[(i + 1) % fp.size()]);
    for (int cy = 0; cy < h_; ++cy) {
      for (int cx = 0; cx < w_; ++cx) {
        if (inside(fp, centre(cx, cy))) at(cx, cy) = 100;
      }
    }
  }
  // Unknown cells 4-connected to a seed become free.
  void flood_free(const Eigen::Vector2d& seed) {
    int sx, sy;
    if (!cell_of(seed, sx, sy) || at(sx, sy) != -1) return;
    std::deque<std::pair<int, int>> open{{sx, sy}};
    at(sx, sy) = 0;
    while (!open.empty()) {
      const auto [x, y] = open.front();
      open.pop_front();
      const int nx[4] = {x + 1, x - 1, x, x};
      const int ny[4] = {y, y, y + 1, y - 1};
      for (int k = 0; k < 4; ++k) {
        if (nx[k] < 0 || ny[k] < 0 || nx[k] >= w_ || ny[k] >= h_ || at(nx[k], ny[k]) != -1) {
          continue;
        }
        at(nx[k], ny[k]) = 0;
        open.emplace_back(nx[k], ny[k]);
      }
    }
  }
  std::vector<int8_t> take() { return std::move(cells_); }

 private:
  Eigen::Vector2d origin_;
  double res_;
  int w_, h_;
  std::vector<int8_t> cells_;
};

}  // namespace

nav_msgs::msg::OccupancyGrid occupancy_grid(const World& world, double resolution,
                                            const std::string& frame_id) {
  if (!(resolution > 0) || !std::isfinite(resolution)) {
    throw std::invalid_argument("occupancy_grid: resolution must be positive");
  }
  // The message carries a float: rasterize with exactly that, so readers find the same cells.
  resolution = static_cast<double>(static_cast<float>(resolution));
  const double h = world.laser.mount_height;
  std::vector<std::vector<Eigen::Vector2d>> boxes;
  auto add_box = [&](const Box& b) {
    if (b.position.z() <= h && b.position.z() + b.height >= h) boxes.push_back(b.footprint());
  };
  for (const auto& f : world.furniture) add_box(f.box);
  for (const auto& o : world.objects) add_box(o.box);

  Eigen::Vector2d lo(std::numeric_limits<double>::infinity(),
                     std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  auto extend = [&](const Eigen::Vector2d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const auto& w : world.walls) {
    extend(w.a);
    extend(w.b);
  }
  for (const auto& fp : boxes) {
    for (const auto& p : fp) extend(p);
  }
  for (const auto& n : world.graph.nodes) extend(n.position);
  // A margin of unknown cells around what the laser could see, as a mapping run leaves.
  const double margin = 2 * resolution;
  lo -= Eigen::Vector2d(margin, margin);
  hi += Eigen::Vector2d(margin, margin);
  const int width = std::max(1, static_cast<int>(std::ceil((hi.x() - lo.x()) / resolution)));
  const int height = std::max(1, static_cast<int>(std::ceil((hi.y() - lo.y()) / resolution)));

  Raster raster(lo, resolution, width, height);
  for (const auto& w : world.walls) {
    if (w.height >= h) raster.segment(w.a, w.b);
  }
  for (const auto& fp : boxes) raster.polygon(fp);
  for (const auto& n : world.graph.nodes) raster.flood_free(n.position);

  nav_msgs::msg::OccupancyGrid grid;
  grid.header.frame_id = frame_id;
  grid.info.resolution = static_cast<float>(resolution);
  grid.info.width = static_cast<uint32_t>(width);
  grid.info.height = static_cast<uint32_t>(height);
  grid.info.origin.position.x = lo.x();
  grid.info.origin.position.y = lo.y();
  grid.info.origin.orientation.w = 1.0;
  grid.data = raster.take();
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
