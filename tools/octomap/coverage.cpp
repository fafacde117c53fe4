#include "tools/octomap/coverage.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>

#include "drivers/sim/face_view.hpp"
#include "drivers/sim/geometry.hpp"
#include "drivers/sim/octomap_builder.hpp"
#include "drivers/sim/planning_map.hpp"
#include "planning/octomap_planner.hpp"
#include "tools/problem.hpp"

namespace lookout::tools {

planning::PlanningProblem planning_problem(const sim::World& world) {
  return planning_problem(world, ProblemSources{}, 0.0);
}

std::vector<TrueLocation> true_locations(const sim::World& world,
                                         const planning::PlannerOptions& options, double spacing) {
  std::vector<TrueLocation> out;
  auto inside_furniture = [&](const Eigen::Vector2d& p, double z) {
    for (const auto& f : world.furniture)
      if (z >= f.box.position.z() && z < f.box.position.z() + f.box.height &&
          sim::point_in_polygon(p, f.box.footprint()))
        return true;
    return false;
  };
  if (options.object_height_min <= 0.0 && !world.walls.empty()) {
    Eigen::Vector2d lo = world.walls[0].a, hi = world.walls[0].a;
    for (const auto& w : world.walls)
      for (const auto& p : {w.a, w.b}) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
    for (double x = lo.x() + spacing / 2; x < hi.x(); x += spacing)
      for (double y = lo.y() + spacing / 2; y < hi.y(); y += spacing)
        if (!inside_furniture({x, y}, 1e-6)) out.push_back({{x, y, 0.0}, -1});
  }
  for (std::size_t i = 0; i < world.furniture.size(); ++i) {
    const sim::Box& b = world.furniture[i].box;
    const double top = b.position.z() + b.height;
    if (top < options.object_height_min || top > options.object_height_max + 1e-9) continue;
    const Eigen::Vector2d f = b.forward(), l(-f.y(), f.x());
    for (double u = -b.depth / 2 + spacing / 2; u < b.depth / 2; u += spacing)
      for (double v = -b.width / 2 + spacing / 2; v < b.width / 2; v += spacing) {
        const Eigen::Vector2d p = b.position.head<2>() + u * f + v * l;
        if (!inside_furniture(p, top + 1e-6))
          out.push_back({{p.x(), p.y(), top}, static_cast<int>(i)});
      }
  }
  return out;
}

const char* name_of(Sight sight) {
  switch (sight) {
    case Sight::kRange:
      return "range";
    case Sight::kTilt:
      return "tilt";
    case Sight::kAngle:
      return "angle";
    case Sight::kFrustum:
      return "frustum";
    case Sight::kOccluded:
      return "occlusion";
    case Sight::kSeen:
      return "seen";
  }
  return "?";
}

Sight sight(const sim::WorldRayCaster& caster, const Eigen::Vector3d& camera,
            const SightTarget& target, const planning::ObjectConstraints& constraints,
            const planning::PlannerOptions& options, const std::optional<CameraView>& view) {
  const Eigen::Vector3d d = target.point - camera;
  if (!constraints.admits(d.norm())) return Sight::kRange;
  const double elevation = std::atan2(d.z(), d.head<2>().norm());
  if (!view) {
    const double tilt = std::clamp(elevation, options.tilt_min, options.tilt_max);
    if (!planning::in_camera_view(camera, std::atan2(d.y(), d.x()), tilt, target.point, options))
      return Sight::kTilt;
  }
  // A head that cannot hold the centre in its final zoom's frame does not recognize it.
  if (options.tilt_at_final_zoom && !constraints.tilt_reachable(elevation, d.norm(), options))
    return Sight::kTilt;
  if (target.normal) {
    const Eigen::Vector2d to_camera = -d.head<2>();
    const double n = to_camera.norm();
    if (n > 0 && target.normal->dot(to_camera / n) < std::cos(sim::kMaxFaceViewAngle))
      return Sight::kAngle;
  }
  if (view && !planning::in_camera_view(camera, view->pan, view->tilt, target.point, options))
    return Sight::kFrustum;
  if (caster.segment_blocked(camera, target.point)) return Sight::kOccluded;
  return Sight::kSeen;
}

CoverageResult true_coverage(const sim::World& world, const planning::ViewPlan& plan,
                             const std::vector<planning::ObjectModel>& objects,
                             const planning::PlannerOptions& options, double spacing,
                             const planning::NavigationGraph* graph) {
  const sim::WorldRayCaster caster(world);
  const auto constraints = planning::compute_constraints(objects, options);
  const auto locations = true_locations(world, options, spacing);
  std::unordered_map<int, Eigen::Vector3d> camera;
  // The cameras stand at the nodes of the graph the plan was made on: the world's, or another.
  if (graph) {
    for (const auto& n : graph->nodes) camera[n.id] = {n.x, n.y, options.camera_height};
  } else {
    for (const auto& n : world.graph.nodes)
      camera[n.id] = {n.position.x(), n.position.y(), options.camera_height};
  }
  // Index of each plan object among `objects`, by name.
  std::vector<int> plan_object(objects.size(), -1);
  for (std::size_t o = 0; o < objects.size(); ++o)
    for (std::size_t k = 0; k < plan.object_names().size(); ++k)
      if (plan.object_names()[k] == objects[o].name) plan_object[o] = static_cast<int>(k);
  CoverageResult r;
  const auto active = plan.active_views();
  r.views = active.size();
  for (std::size_t o = 0; o < objects.size(); ++o) {
    const double h = objects[o].height;
    std::vector<std::size_t> views_for;
    for (std::size_t v : active) {
      const auto& objs = plan.views()[v].objects;
      if (plan_object[o] >= 0 && std::binary_search(objs.begin(), objs.end(), plan_object[o]))
        views_for.push_back(v);
    }
    for (const TrueLocation& loc : locations) {
      // The object's box must fit: nothing of the furniture in its height above the surface.
      bool fits = true;
      for (const auto& f : world.furniture) {
        const double z0 = f.box.position.z(), z1 = z0 + f.box.height;
        if (z1 > loc.surface.z() + 1e-6 && z0 < loc.surface.z() + h &&
            sim::point_in_polygon(loc.surface.head<2>(), f.box.footprint()))
          fits = false;
      }
      if (!fits || loc.surface.z() + h > world.ceiling_height) continue;
      ++r.pairs;
      const Eigen::Vector3d centre = loc.surface + Eigen::Vector3d(0, 0, h / 2);
      const SightTarget target{centre, std::nullopt};
      const bool coverable = std::any_of(camera.begin(), camera.end(), [&](const auto& c) {
        return sight(caster, c.second, target, constraints[o], options) == Sight::kSeen;
      });
      if (!coverable) continue;
      ++r.coverable;
      bool covered = false, framed = false;
      for (std::size_t v : views_for) {
        const auto& view = plan.views()[v];
        const Sight s = sight(caster, camera.at(view.node_id), target, constraints[o], options,
                              CameraView{view.pan, view.tilt});
        framed = framed || s == Sight::kOccluded || s == Sight::kSeen;
        if (s == Sight::kSeen) {
          covered = true;
          break;
        }
      }
      if (covered) {
        ++r.covered;
      } else if (framed) {
        ++r.missed_occluded;
      } else {
        ++r.missed_outside;
      }
    }
  }
  return r;
}

}  // namespace lookout::tools
