// The simulated pan/tilt/zoom camera: renders the world as the robot's camera sees it, by casting
// one ray per pixel against walls, floor, ceiling, furniture and objects (each a set of planar
// quads). Textures are mipmapped, so a large photo seen small is averaged rather than aliased;
// sensor noise, a little blur and a per-frame lighting gain make images imperfect, as real ones.
#pragma once

#include "drivers/sim/options.hpp"
#include "drivers/sim/pose.hpp"
#include "drivers/sim/world.hpp"

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <cstdint>
#include <optional>
#include <vector>

namespace lookout::sim {

class CameraRenderer {
 public:
  // Keeps the world's textures (shared); the world itself need not outlive the renderer.
  // Throws std::invalid_argument if `options` do not validate.
  CameraRenderer(const World& world, CameraOptions options);

  const CameraOptions& options() const { return options_; }

  // Renders one frame (8-bit BGR, options().width x height). `frame_seed` drives the noise and
  // lighting, so the same seed gives the same image. `object_labels`, when given, receives the
  // index into World::objects seen at each pixel (CV_16SC1, -1 for anything else): ground truth,
  // for tests and evaluation only. Throws std::invalid_argument if ptz.zoom < 1.
  cv::Mat render(const Pose2D& robot, const PtzPose& ptz, std::uint64_t frame_seed = 0,
                 cv::Mat* object_labels = nullptr) const;

  // Pinhole model of the current zoom: focal length in pixels, fields of view in radians.
  double focal_length_px(double zoom) const;
  double horizontal_fov(double zoom) const;
  double vertical_fov(double zoom) const;
  // Where a world point appears in the image (pixel coordinates, x right, y down; pixel centres
  // at .5), or nothing if it is behind the camera.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& world_point, const Pose2D& robot,
                                         const PtzPose& ptz) const;
  // The camera's optical centre in the map frame.
  Eigen::Vector3d optical_centre(const Pose2D& robot) const;

  // One textured planar quad: p0 is the top-left corner as seen from the front, e1 spans the
  // width (left to right), e2 the height (top to bottom).
  struct Quad {
    Eigen::Vector3d p0, e1, e2, normal;
    bool two_sided = false;
    const Texture* texture = nullptr;
    float u_repeat = 1, v_repeat = 1;  // tiling; 1 stretches the texture once
    float shade = 1;                   // fixed lighting of this face
    float texels_per_metre = 1;
    int object = -1;  // index into World::objects, -1 for the rest
  };

 private:
  CameraOptions options_;
  std::vector<Quad> quads_;
  std::vector<std::shared_ptr<const Texture>> textures_;  // keeps Quad::texture alive
};

}  // namespace lookout::sim
