#include "drivers/sim/planning_map.hpp"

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
  return planning::with_camera(base, camera_description(world.camera, world.ptz));
}

}  // namespace lookout::sim
