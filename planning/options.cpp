#include "planning/options.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <string>

namespace lookout::planning {
namespace {

template <typename T>
void require(bool ok, const char* key, T value, const std::string& range) {
  if (ok) return;
  std::ostringstream msg;
  msg << "planner options: " << key << " = " << value << " is out of range, allowed " << range;
  throw std::invalid_argument(msg.str());
}

}  // namespace

void PlannerOptions::validate() const {
  const double pi = std::numbers::pi;
  require(std::isfinite(cell_size) && cell_size > 0.0, "cell_size", cell_size, "(0, inf) m");
  require(pan_directions >= 1 && pan_directions <= 3600, "pan_directions", pan_directions,
          "[1, 3600]");
  require(views_per_pair >= 1 && views_per_pair <= 1000, "views_per_pair", views_per_pair,
          "[1, 1000]");
  require(std::isfinite(tilt_distance) && tilt_distance >= 0.0, "tilt_distance", tilt_distance,
          "[0, inf) m");
  require(std::isfinite(object_height_min), "object_height_min", object_height_min,
          "a finite height in m");
  require(std::isfinite(object_height_max) && object_height_max > object_height_min,
          "object_height_max", object_height_max, "(object_height_min, inf) m");
  require(std::isfinite(camera_height), "camera_height", camera_height, "a finite height in m");
  require(tilt_min >= -pi / 2.0 && tilt_min <= 0.0, "tilt_min", tilt_min, "[-pi/2, 0] rad");
  require(tilt_max >= 0.0 && tilt_max <= pi / 2.0, "tilt_max", tilt_max, "[0, pi/2] rad");
  require(image_width > 0, "image_width", image_width, "[1, inf) px");
  require(image_height > 0, "image_height", image_height, "[1, inf) px");
  require(std::isfinite(zoom_min) && zoom_min > 0.0, "zoom_min", zoom_min, "(0, inf)");
  require(std::isfinite(zoom_max) && zoom_max >= zoom_min, "zoom_max", zoom_max, "[zoom_min, inf)");
  require(horizontal_fov > 0.0 && horizontal_fov < pi, "horizontal_fov", horizontal_fov,
          "(0, pi) rad");
  require(
      vote_cell_pixels >= 1 && vote_cell_pixels <= image_width && vote_cell_pixels <= image_height,
      "vote_cell_pixels", vote_cell_pixels, "[1, min(image_width, image_height)] px");
  require(std::isfinite(detection_vote_cells) && detection_vote_cells >= 1.0 &&
              detection_vote_cells <= 16.0,
          "detection_vote_cells", detection_vote_cells, "[1, 16]");
}

PlannerOptions with_camera(PlannerOptions base, const CameraDescription& camera) {
  base.image_width = camera.width_px;
  base.image_height = camera.height_px;
  // At the widest zoom; the 1x value itself when that is 1x.
  base.horizontal_fov =
      camera.zoom_min == 1.0 ? camera.hfov_rad() : camera.hfov_rad(camera.zoom_min);
  base.camera_height = camera.mount_height_m;
  base.zoom_min = camera.zoom_min;
  base.zoom_max = camera.zoom_max;
  base.tilt_min = CameraDescription::rad(std::max(camera.tilt_min_deg, -90.0));
  base.tilt_max = CameraDescription::rad(std::min(camera.tilt_max_deg, 90.0));
  return base;
}

}  // namespace lookout::planning
