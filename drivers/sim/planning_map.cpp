#include "drivers/sim/planning_map.hpp"

#include <algorithm>
#include <numbers>

namespace lookout::sim {

PlanningInput to_planning_input(const World& world) {
  PlanningInput out;
  for (const auto& w : world.walls) out.map.segments.push_back({w.a, w.b});
  const double h = world.laser.mount_height;
  auto add_box = [&](const Box& b) {
    if (b.position.z() > h || b.position.z() + b.height < h) return;
    const auto fp = b.footprint();
    for (std::size_t i = 0; i < fp.size(); ++i) {
      out.map.segments.push_back({fp[i], fp[(i + 1) % fp.size()]});
    }
  };
  for (const auto& f : world.furniture) add_box(f.box);
  for (const auto& o : world.objects) add_box(o.box);
  for (const auto& n : world.graph.nodes) {
    out.graph.nodes.push_back({n.id, n.position.x(), n.position.y(), n.door});
  }
  for (const auto& e : world.graph.edges) out.graph.edges.push_back({e.a, e.b});
  return out;
}

planning::PlannerOptions planner_options(const World& world, planning::PlannerOptions base) {
  constexpr double deg = std::numbers::pi / 180.0;
  base.image_width = world.camera.width;
  base.image_height = world.camera.height;
  base.horizontal_fov = world.camera.hfov_deg * deg;
  base.camera_height = world.camera.mount_height;
  base.zoom_min = world.ptz.zoom_min;
  base.zoom_max = world.ptz.zoom_max;
  base.tilt_min = std::max(world.ptz.tilt_min_deg, -90.0) * deg;
  base.tilt_max = std::min(world.ptz.tilt_max_deg, 90.0) * deg;
  return base;
}

}  // namespace lookout::sim
