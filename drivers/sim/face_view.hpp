// How a camera sees the front face of a box (an object): the face's centre, its distance, its
// elevation above the camera and the viewing angle off the face's normal. The world generator's
// guarantee that every placed object is coverable and `lookout eval search`'s reason for a miss
// (tools/octomap/coverage.hpp) both measure with it, against the same largest viewing angle.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "drivers/sim/world.hpp"

namespace lookout::sim {

// Beyond this angle between a face's normal and the direction to the camera (in the floor
// plane) the face counts as not seen: the generator places each object so that some node sees
// it within it.
inline constexpr double kMaxFaceViewAngle = 60.0 * std::numbers::pi / 180.0;

struct FaceView {
  Eigen::Vector3d centre{0, 0, 0};   // of the front face
  Eigen::Vector2d normal{1, 0};      // the face's outward normal (the box's forward)
  double horizontal_distance = 0.0;  // camera to centre, in the floor plane
  double distance = 0.0;             // camera to centre
  double elevation = 0.0;            // of the centre above the camera's horizontal plane (rad)
  double facing = 1.0;               // cosine of the viewing angle, in the floor plane
  double angle() const { return std::acos(std::clamp(facing, -1.0, 1.0)); }
  bool within_view_angle() const { return facing >= std::cos(kMaxFaceViewAngle); }
};

inline FaceView front_face_view(const Box& box, const Eigen::Vector3d& camera) {
  FaceView v;
  v.normal = box.forward();
  const Eigen::Vector2d face = box.position.head<2>() + v.normal * (box.depth / 2);
  v.centre = {face.x(), face.y(), box.position.z() + box.height / 2};
  const Eigen::Vector2d to_camera = camera.head<2>() - face;
  v.horizontal_distance = to_camera.norm();
  v.distance = (camera - v.centre).norm();
  v.elevation = std::atan2(v.centre.z() - camera.z(), v.horizontal_distance);
  v.facing = v.horizontal_distance > 0 ? v.normal.dot(to_camera / v.horizontal_distance) : 1.0;
  return v;
}

}  // namespace lookout::sim
