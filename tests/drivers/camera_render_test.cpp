// The rendered PTZ camera: apparent sizes follow the pinhole model at every zoom, pan and tilt
// move the image the expected way, textures appear where the projection says, furniture
// occludes, and noise is reproducible per frame seed.
#include "drivers/sim/camera.hpp"
#include "drivers/sim/world.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <numbers>
#include <string>

using namespace lookout::sim;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
const std::string kTextures = "/usr/share/doc/opencv-doc/examples/data";

// A 20 x 20 m room, the robot at node 1 (0, 0) facing +x, and one object whose front face is
// `distance` ahead, centred at the camera's height, facing the camera. `extra` adds YAML.
std::string world_with_target(double width, double height, double distance,
                              const std::string& extra = "") {
  const double depth = 0.05;
  return "texture_dir: " + kTextures +
         "\n"
         "walls:\n"
         "  - {id: s, from: [-10, -10], to: [10, -10]}\n"
         "  - {id: e, from: [10, -10], to: [10, 10], texture: building.jpg}\n"
         "  - {id: n, from: [10, 10], to: [-10, 10]}\n"
         "  - {id: w, from: [-10, 10], to: [-10, -10]}\n"
         "nodes:\n"
         "  - {id: 1, position: [0, 0]}\n"
         "  - {id: 2, position: [6, 0]}\n"
         "objects:\n"
         "  - {name: target, texture: box.png, yaw_deg: 180, width: " +
         std::to_string(width) + ", height: " + std::to_string(height) +
         ", depth: " + std::to_string(depth) + ", position: [" +
         std::to_string(distance + depth / 2) + ", 0, " + std::to_string(1.0 - height / 2) +
         "]}\n" + extra + "start: {node: 1}\n";
}

CameraOptions clean(CameraOptions o) {
  o.noise_sigma = 0;
  o.blur_sigma = 0;
  o.lighting_variation = 0;
  return o;
}

// Bounding box of the pixels labelled with `object`.
cv::Rect label_box(const cv::Mat& labels, int object) {
  cv::Mat mask = labels == object;
  return cv::boundingRect(mask);
}

}  // namespace

TEST(CameraRenderTest, PlaneOfKnownWidthCoversTheExpectedPixelsAt1xAnd10x) {
  for (double zoom : {1.0, 10.0}) {
    const double width = zoom == 1.0 ? 0.5 : 0.06, height = width * 0.7, distance = 3.0;
    const World w = parse_world(world_with_target(width, height, distance), "/tmp/target.yaml");
    const CameraRenderer cam(w, clean(w.camera));
    cv::Mat labels;
    const cv::Mat img = cam.render({0, 0, 0}, {0, 0, zoom}, 0, &labels);
    ASSERT_EQ(img.cols, 320);
    ASSERT_EQ(img.rows, 240);
    const double expected = cam.focal_length_px(zoom) * width / distance;
    const cv::Rect box = label_box(labels, 0);
    SCOPED_TRACE("zoom " + std::to_string(zoom));
    EXPECT_NEAR(box.width, expected, 2.0);
    EXPECT_NEAR(box.height, expected * 0.7, 2.0);
    // Straight ahead: centred in the image.
    EXPECT_NEAR(box.x + box.width / 2.0, 160.0, 1.0);
    EXPECT_NEAR(box.y + box.height / 2.0, 120.0, 1.0);
  }
}

TEST(CameraRenderTest, HorizontalFieldOfViewIs47_5DegreesAt1xAndZoom2xHalvesIt) {
  const World w = parse_world(world_with_target(0.3, 0.2, 3.0), "/tmp/target.yaml");
  const CameraRenderer cam(w, clean(w.camera));
  EXPECT_NEAR(cam.horizontal_fov(1.0) / kDeg, 47.5, 1e-9);
  // Vertical by the 4:3 aspect.
  EXPECT_NEAR(std::tan(cam.vertical_fov(1.0) / 2) / std::tan(cam.horizontal_fov(1.0) / 2), 0.75,
              1e-12);
  // Magnification 2 halves the field of view's extent at any distance (its tangent)...
  EXPECT_NEAR(std::tan(cam.horizontal_fov(2.0) / 2), std::tan(cam.horizontal_fov(1.0) / 2) / 2,
              1e-12);
  // ...so in a rendered frame the object appears twice as wide.
  cv::Mat l1, l2;
  cam.render({0, 0, 0}, {0, 0, 1.0}, 0, &l1);
  cam.render({0, 0, 0}, {0, 0, 2.0}, 0, &l2);
  EXPECT_NEAR(label_box(l2, 0).width, 2.0 * label_box(l1, 0).width, 2.0);
  EXPECT_LT(cam.horizontal_fov(13.0), cam.horizontal_fov(12.0));
}

TEST(CameraRenderTest, PanAndTiltMoveTheImageTheExpectedWay) {
  const World w = parse_world(world_with_target(0.3, 0.2, 3.0), "/tmp/target.yaml");
  const CameraRenderer cam(w, clean(w.camera));
  const double f = cam.focal_length_px(1.0);
  cv::Mat labels;
  // Panning left (positive) by 10 degrees moves a straight-ahead object right by f tan 10.
  cam.render({0, 0, 0}, {10 * kDeg, 0, 1.0}, 0, &labels);
  cv::Rect box = label_box(labels, 0);
  EXPECT_NEAR(box.x + box.width / 2.0, 160.0 + f * std::tan(10 * kDeg), 1.5);
  EXPECT_NEAR(box.y + box.height / 2.0, 120.0, 1.5);
  // Tilting up moves it down.
  cam.render({0, 0, 0}, {0, 8 * kDeg, 1.0}, 0, &labels);
  box = label_box(labels, 0);
  EXPECT_GT(box.y + box.height / 2.0, 120.0 + 0.9 * f * std::tan(8 * kDeg));
  EXPECT_NEAR(box.x + box.width / 2.0, 160.0, 1.5);
  // The robot's heading composes with pan: turning the robot left by 10 degrees and panning right
  // by 10 degrees cancel.
  cam.render({0, 0, 10 * kDeg}, {-10 * kDeg, 0, 1.0}, 0, &labels);
  box = label_box(labels, 0);
  EXPECT_NEAR(box.x + box.width / 2.0, 160.0, 1.0);
  cam.render({0, 0, 10 * kDeg}, {0, 0, 1.0}, 0, &labels);
  box = label_box(labels, 0);
  EXPECT_NEAR(box.x + box.width / 2.0, 160.0 + f * std::tan(10 * kDeg), 1.5);
}

TEST(CameraRenderTest, ObjectTextureAppearsWhereTheProjectionSays) {
  const World w = parse_world(world_with_target(0.6, 0.41, 2.0), "/tmp/target.yaml");
  const CameraRenderer cam(w, clean(w.camera));
  const Pose2D robot{0, 0.1, 0};
  const PtzPose ptz{3 * kDeg, -2 * kDeg, 1.2};
  cv::Mat labels;
  const cv::Mat img = cam.render(robot, ptz, 0, &labels);
  // The front face's corners, projected, bound the labelled pixels (pixel centres at .5).
  const auto& o = w.objects[0];
  const double x = o.box.position.x() - o.box.depth / 2;
  const double z0 = o.box.position.z(), z1 = z0 + o.box.height;
  double cmin = 1e9, cmax = -1e9, rmin = 1e9, rmax = -1e9;
  for (double y : {-o.box.width / 2, o.box.width / 2}) {
    for (double z : {z0, z1}) {
      const auto p = cam.project({x, y, z}, robot, ptz);
      ASSERT_TRUE(p);
      cmin = std::min(cmin, p->x());
      cmax = std::max(cmax, p->x());
      rmin = std::min(rmin, p->y());
      rmax = std::max(rmax, p->y());
    }
  }
  const cv::Rect box = label_box(labels, 0);
  EXPECT_NEAR(box.x, std::round(cmin), 1.0);
  EXPECT_NEAR(box.y, std::round(rmin), 1.0);
  EXPECT_NEAR(box.x + box.width, std::round(cmax), 1.0);
  EXPECT_NEAR(box.y + box.height, std::round(rmax), 1.0);

  // Seen square on, the photograph fills the projected rectangle: it correlates with box.png
  // scaled to that size.
  const Pose2D ahead{0, 0, 0};
  const PtzPose straight{0, 0, 1.2};
  const cv::Mat square_on = cam.render(ahead, straight, 0);
  const auto tl = cam.project({x, o.box.width / 2, z1}, ahead, straight);
  const auto br = cam.project({x, -o.box.width / 2, z0}, ahead, straight);
  ASSERT_TRUE(tl && br);
  const cv::Rect inner(static_cast<int>(std::round(tl->x())), static_cast<int>(std::round(tl->y())),
                       static_cast<int>(std::round(br->x() - tl->x())),
                       static_cast<int>(std::round(br->y() - tl->y())));
  cv::Mat expected;
  cv::resize(o.texture.texture->image(), expected, inner.size(), 0, 0, cv::INTER_AREA);
  cv::Mat rendered_grey, expected_grey, score;
  cv::cvtColor(square_on, rendered_grey, cv::COLOR_BGR2GRAY);
  cv::cvtColor(expected, expected_grey, cv::COLOR_BGR2GRAY);
  // The photo's interior (a 4 px margin off), searched within +-4 px of where it should be:
  // the best match is at the projected place and is strong.
  const int m = 4;
  const cv::Mat templ = expected_grey(cv::Rect(m, m, inner.width - 2 * m, inner.height - 2 * m));
  cv::matchTemplate(rendered_grey(inner), templ, score, cv::TM_CCOEFF_NORMED);
  double best = 0;
  cv::Point at;
  cv::minMaxLoc(score, nullptr, &best, nullptr, &at);
  EXPECT_GT(best, 0.9);
  EXPECT_LE(std::abs(at.x - m), 1);
  EXPECT_LE(std::abs(at.y - m), 1);
}

TEST(CameraRenderTest, FurnitureOccludesAnObjectBehindIt) {
  // A tall cabinet between node 1 and the object; node 2 sees it from the other side.
  const std::string cabinet =
      "furniture:\n  - {id: cabinet, position: [1.5, 0, 0], width: 1.0, depth: 0.4, height: "
      "1.8}\n";
  std::string text = world_with_target(0.3, 0.2, 3.0, cabinet);
  // Turn the object to face +x (node 2).
  text.replace(text.find("yaw_deg: 180"), 12, "yaw_deg: 0");
  const World w = parse_world(text, "/tmp/occluded.yaml");
  const CameraRenderer cam(w, clean(w.camera));
  cv::Mat labels;
  cam.render({0, 0, 0}, {0, 0, 1.0}, 0, &labels);
  EXPECT_EQ(cv::countNonZero(labels == 0), 0);
  cam.render({6, 0, std::numbers::pi}, {0, 0, 1.0}, 0, &labels);
  EXPECT_GT(cv::countNonZero(labels == 0), 100);
}

TEST(CameraRenderTest, NoiseIsReproduciblePerSeedAndHasTheConfiguredLevel) {
  const World w = parse_world(world_with_target(0.3, 0.2, 3.0), "/tmp/target.yaml");
  CameraOptions noisy = clean(w.camera);
  noisy.noise_sigma = 4.0;
  const CameraRenderer cam(w, noisy), exact(w, clean(w.camera));
  const cv::Mat a = cam.render({0, 0, 0}, {}, 7), b = cam.render({0, 0, 0}, {}, 7);
  const cv::Mat c = cam.render({0, 0, 0}, {}, 8), ref = exact.render({0, 0, 0}, {}, 7);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_L1), 0.0);
  cv::Mat diff;
  cv::subtract(a, ref, diff, cv::noArray(), CV_32F);
  cv::Scalar mean, stddev;
  cv::meanStdDev(diff.reshape(1), mean, stddev);
  EXPECT_NEAR(stddev[0], 4.0, 0.5);
  EXPECT_NEAR(mean[0], 0.0, 0.5);
}

TEST(CameraRenderTest, LightingVariesPerFrame) {
  const World w = parse_world(world_with_target(0.3, 0.2, 3.0), "/tmp/target.yaml");
  CameraOptions lit = clean(w.camera);
  lit.lighting_variation = 0.05;
  const CameraRenderer cam(w, lit);
  double lo = 1e9, hi = 0;
  for (std::uint64_t seed = 0; seed < 8; ++seed) {
    const double m = cv::mean(cam.render({0, 0, 0}, {}, seed))[1];
    lo = std::min(lo, m);
    hi = std::max(hi, m);
  }
  EXPECT_GT(hi - lo, 1.0);
  EXPECT_LT(hi / lo, 1.11);
}

TEST(CameraRenderTest, LargePhotoSeenSmallIsAveragedNotAliased) {
  // A fine chessboard photo far away: mipmapping gives its mean grey, point sampling would give
  // a random mix of black and white pixels.
  std::string text = world_with_target(0.3, 0.2, 3.0);
  text.replace(text.find("texture: building.jpg"), 21, "texture: chessboard.png");
  text.replace(text.find("{name: target"), 0, "");
  const World w = parse_world(text, "/tmp/chess.yaml");
  const CameraRenderer cam(w, clean(w.camera));
  const cv::Mat img = cam.render({0, 0, 0}, {0, 8 * kDeg, 1.0}, 0);
  cv::Mat grey;
  cv::cvtColor(img(cv::Rect(20, 20, 100, 40)), grey, cv::COLOR_BGR2GRAY);
  cv::Scalar mean, stddev;
  cv::meanStdDev(grey, mean, stddev);
  EXPECT_LT(stddev[0], 25.0);
}

TEST(CameraRenderTest, RejectsZoomBelow1) {
  const World w = parse_world(world_with_target(0.3, 0.2, 3.0), "/tmp/target.yaml");
  const CameraRenderer cam(w, w.camera);
  EXPECT_THROW(cam.render({0, 0, 0}, {0, 0, 0.5}), std::invalid_argument);
}
