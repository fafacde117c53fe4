#include "tools/eval/search_misses.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "drivers/sim/face_view.hpp"
#include "planning/octomap_planner.hpp"

namespace lookout::tools {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

std::string fixed(double v, int digits) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

// How far a distance is outside the interval (0 inside it).
double range_shortfall(const MissReason& r) {
  return std::max({0.0, r.min_distance_m - r.distance_m, r.distance_m - r.max_distance_m});
}

// Whether `a` is a better candidate than `b`: further along the checks, then (out of range)
// nearer the interval, (seen) with the whole face in the frame, then nearer the object.
bool better(const MissReason& a, const MissReason& b) {
  if (a.sight != b.sight) return static_cast<int>(a.sight) > static_cast<int>(b.sight);
  if (a.sight == Sight::kRange) return range_shortfall(a) < range_shortfall(b);
  if (a.whole_face_in_frame != b.whole_face_in_frame) return a.whole_face_in_frame;
  return a.distance_m < b.distance_m;
}

}  // namespace

const char* name_of(MissClass c) {
  switch (c) {
    case MissClass::kNotCoverable:
      return "not_coverable";
    case MissClass::kNotCovered:
      return "not_covered";
    case MissClass::kNotRecognized:
      return "not_recognized";
  }
  return "?";
}

MissReason classify_miss(const sim::World& world, const sim::WorldRayCaster& caster,
                         const sim::SimObject& object,
                         const planning::ObjectConstraints& constraints,
                         const planning::PlannerOptions& options,
                         const std::vector<SearchedView>& views) {
  auto candidate = [&](const sim::NavNode& node, const std::optional<CameraView>& pose) {
    const Eigen::Vector3d camera(node.position.x(), node.position.y(), options.camera_height);
    const sim::FaceView face = sim::front_face_view(object.box, camera);
    MissReason r;
    r.node = node.id;
    r.node_position = node.position;
    r.pose = pose;
    r.distance_m = face.distance;
    r.angle = face.angle();
    r.elevation = face.elevation;
    r.min_distance_m = constraints.min_distance();
    r.max_distance_m = constraints.max_distance();
    r.sight =
        sight(caster, camera, SightTarget{face.centre, face.normal}, constraints, options, pose);
    if (pose) {
      const Eigen::Vector3d c = planning::to_camera(camera, pose->pan, pose->tilt, face.centre);
      const double f = options.focal_length_pixels();
      if (c.x() > 0) {
        r.image_px = {options.image_width / 2.0 - f * c.y() / c.x(),
                      options.image_height / 2.0 - f * c.z() / c.x()};
      }
      const Eigen::Vector3d across(-face.normal.y(), face.normal.x(), 0.0), up(0, 0, 1);
      r.whole_face_in_frame = true;
      for (double a : {-0.5, 0.5}) {
        for (double b : {-0.5, 0.5}) {
          const Eigen::Vector3d corner =
              face.centre + a * object.box.width * across + b * object.box.height * up;
          r.whole_face_in_frame =
              r.whole_face_in_frame &&
              planning::in_camera_view(camera, pose->pan, pose->tilt, corner, options);
        }
      }
    }
    return r;
  };
  std::optional<MissReason> best_node;
  std::vector<int> seeing;
  std::array<int, 6> by_sight{};
  for (const auto& node : world.graph.nodes) {
    MissReason r = candidate(node, std::nullopt);
    ++by_sight[static_cast<std::size_t>(r.sight)];
    if (r.sight == Sight::kSeen) seeing.push_back(node.id);
    if (!best_node || better(r, *best_node)) best_node = r;
  }
  if (!best_node) throw std::invalid_argument(world.source + ": no navigation nodes");
  best_node->nodes_by_sight = by_sight;
  if (seeing.empty()) {
    best_node->kind = MissClass::kNotCoverable;
    return *best_node;
  }
  std::optional<MissReason> best_view;
  for (std::size_t k = 0; k < views.size(); ++k) {
    const sim::NavNode* node = world.graph.find(views[k].node);
    if (!node) {
      throw std::invalid_argument("searched view " + std::to_string(k) + ": no node " +
                                  std::to_string(views[k].node) + " in " + world.source);
    }
    MissReason r = candidate(*node, CameraView{views[k].pan, views[k].tilt});
    r.view = static_cast<int>(k);
    if (!best_view || better(r, *best_view)) best_view = r;
  }
  MissReason out = best_view ? *best_view : *best_node;
  if (!best_view) {  // nothing searched at all
    out.sight = Sight::kFrustum;
    out.view = -1;
  }
  out.kind = out.sight == Sight::kSeen ? MissClass::kNotRecognized : MissClass::kNotCovered;
  out.seeing_nodes = seeing;
  out.nodes_by_sight = by_sight;
  return out;
}

std::string describe(const MissReason& r, const std::string& world_file) {
  const std::string at =
      "node " + std::to_string(r.node) + ", " + fixed(r.distance_m, 2) + " m away";
  std::string why;
  switch (r.sight) {
    case Sight::kRange:
      why = "range: " + at + ", outside " + fixed(r.min_distance_m, 2) + "-" +
            fixed(r.max_distance_m, 2) + " m";
      break;
    case Sight::kTilt:
      why = "tilt: " + at + ", face centre " + fixed(r.elevation * kDeg, 0) +
            " deg from the camera's horizontal, beyond the head";
      break;
    case Sight::kAngle:
      why = "viewing angle: " + at + ", face seen at " + fixed(r.angle * kDeg, 0) + " deg, over " +
            fixed(sim::kMaxFaceViewAngle * kDeg, 0);
      break;
    case Sight::kFrustum:
      why = "outside the frustum: " + at;
      break;
    case Sight::kOccluded:
      why = "occlusion: " + at + ", something in between";
      break;
    case Sight::kSeen:
      why = at + ", " + fixed(r.angle * kDeg, 0) + " deg off the face, its centre at pixel (" +
            fixed(r.image_px.x(), 0) + ", " + fixed(r.image_px.y(), 0) + ")" +
            (r.whole_face_in_frame ? "" : ", partly out of the frame");
      break;
  }
  std::string view;
  if (r.view >= 0 && r.pose) {
    view = "view " + std::to_string(r.view) + " (pan " + fixed(r.pose->pan * kDeg, 1) +
           " deg, tilt " + fixed(r.pose->tilt * kDeg, 1) + " deg)";
  }
  std::string seen_from;
  for (int n : r.seeing_nodes) seen_from += (seen_from.empty() ? "" : ", ") + std::to_string(n);
  std::string nodes;
  for (Sight s : {Sight::kRange, Sight::kTilt, Sight::kAngle, Sight::kOccluded}) {
    if (const int n = r.nodes_by_sight[static_cast<std::size_t>(s)]; n > 0)
      nodes += (nodes.empty() ? "" : ", ") + std::to_string(n) + " " + name_of(s);
  }
  switch (r.kind) {
    case MissClass::kNotCoverable:
      return "not coverable (" + why + "; the graph's nodes: " + nodes + ")";
    case MissClass::kNotCovered:
      return "not covered by the plan (" + (view.empty() ? "no view searched" : "best " + view) +
             ": " + why + "; node(s) " + seen_from + " see it)";
    case MissClass::kNotRecognized:
      return "covered but not recognized (" + view + ": " + why + "; lookout render --world " +
             world_file + " --pose " + fixed(r.node_position.x(), 3) + "," +
             fixed(r.node_position.y(), 3) + "," + fixed(r.pose->pan * kDeg, 1) +
             " --pan 0 --tilt " + fixed(r.pose->tilt * kDeg, 1) + " --clean --out view.png)";
  }
  return "?";
}

}  // namespace lookout::tools
