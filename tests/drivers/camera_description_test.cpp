// One camera (common/camera.hpp): the simulator's, the planner's and vision's defaults are the
// paper's camera, and their pinhole relations agree with its derived quantities.
#include "common/camera.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <string>

#include "drivers/sim/camera.hpp"
#include "drivers/sim/options.hpp"
#include "drivers/sim/planning_map.hpp"
#include "drivers/sim/world.hpp"
#include "planning/options.hpp"
#include "vision/options.hpp"
#include "vision/zoom.hpp"

namespace lookout {
namespace {

sim::World shipped_world(const std::string& name) {
  return sim::load_world(std::string(LOOKOUT_SOURCE_DIR) + "/launch_scripts/worlds/" + name +
                         ".yaml");
}

TEST(CameraDescription, SimulatorDefaultsAreThePapersCamera) {
  EXPECT_EQ(sim::camera_description(sim::CameraOptions{}, sim::PtzOptions{}), kPaperCamera);
  // The renderer's pinhole model is the description's.
  const sim::CameraRenderer camera(shipped_world("office_room"), sim::CameraOptions{});
  for (const double z : {1.0, 3.0, 13.0}) {
    SCOPED_TRACE(z);
    EXPECT_EQ(camera.focal_length_px(z), kPaperCamera.focal_length_px(z));
    EXPECT_DOUBLE_EQ(camera.horizontal_fov(z), kPaperCamera.hfov_rad(z));
    EXPECT_DOUBLE_EQ(camera.vertical_fov(z), kPaperCamera.vfov_rad(z));
  }
}

TEST(CameraDescription, ShippedWorldsUseThePapersCamera) {
  for (const std::string name : {"office_room", "three_rooms"}) {
    SCOPED_TRACE(name);
    const sim::World w = shipped_world(name);
    EXPECT_EQ(sim::camera_description(w.camera, w.ptz), kPaperCamera);
  }
}

TEST(CameraDescription, PlannerDefaultsAreThePapersCamera) {
  const planning::PlannerOptions o;
  EXPECT_EQ(o.image_width, kPaperCamera.width_px);
  EXPECT_EQ(o.image_height, kPaperCamera.height_px);
  EXPECT_EQ(o.horizontal_fov, kPaperCamera.hfov_rad());
  EXPECT_EQ(o.horizontal_fov, 47.5 * std::numbers::pi / 180.0);
  EXPECT_EQ(o.zoom_min, kPaperCamera.zoom_min);
  EXPECT_EQ(o.zoom_max, kPaperCamera.zoom_max);
  EXPECT_EQ(o.camera_height, kPaperCamera.mount_height_m);
  EXPECT_EQ(o.vertical_fov(), kPaperCamera.vfov_rad());
  EXPECT_EQ(o.focal_length_pixels(), kPaperCamera.focal_length_px());
  for (const double z : {1.0, 3.0, 13.0})
    EXPECT_DOUBLE_EQ(o.vertical_fov_at(z), kPaperCamera.vfov_rad(z));
  // The planner's own default tilt range is the half turn; the head's comes with the camera.
  EXPECT_EQ(o.tilt_min, -std::numbers::pi / 2.0);
  EXPECT_EQ(o.tilt_max, std::numbers::pi / 2.0);
  const planning::PlannerOptions with = planning::with_camera(o, kPaperCamera);
  EXPECT_EQ(with.horizontal_fov, o.horizontal_fov);
  EXPECT_EQ(with.tilt_min, -30.0 * std::numbers::pi / 180.0);
  EXPECT_EQ(with.tilt_max, 90.0 * std::numbers::pi / 180.0);
  // A world's planner options are its camera's.
  const planning::PlannerOptions world = sim::planner_options(sim::World{});
  EXPECT_EQ(world.image_width, with.image_width);
  EXPECT_EQ(world.horizontal_fov, with.horizontal_fov);
  EXPECT_EQ(world.camera_height, with.camera_height);
  EXPECT_EQ(world.tilt_min, with.tilt_min);
  EXPECT_EQ(world.tilt_max, with.tilt_max);
}

TEST(CameraDescription, VisionDefaultsAreThePapersCamera) {
  const vision::VisionOptions o;
  EXPECT_EQ(o.image_width_px, kPaperCamera.width_px);
  EXPECT_EQ(o.image_height_px, kPaperCamera.height_px);
  EXPECT_EQ(o.hfov_at_1x_deg, kPaperCamera.hfov_deg);
  EXPECT_EQ(o.min_zoom, kPaperCamera.zoom_min);
  EXPECT_EQ(o.max_zoom, kPaperCamera.zoom_max);
  // camera() carries what vision knows of the camera; the rest stays the paper's.
  EXPECT_EQ(o.camera(), kPaperCamera);
  const vision::CameraModel model(o);
  for (const double z : {1.0, 3.0, 13.0}) {
    SCOPED_TRACE(z);
    EXPECT_EQ(model.focal_px(z), kPaperCamera.focal_length_px(z));
    EXPECT_EQ(model.hfov_rad(z), kPaperCamera.hfov_rad(z));
    EXPECT_EQ(model.vfov_rad(z), kPaperCamera.vfov_rad(z));
  }
  vision::VisionOptions other;
  CameraDescription c = kPaperCamera;
  c.hfov_deg = 60.0;
  c.zoom_max = 20.0;
  other.set_camera(c);
  EXPECT_EQ(other.hfov_at_1x_deg, 60.0);
  EXPECT_EQ(other.max_zoom, 20.0);
}

}  // namespace
}  // namespace lookout
