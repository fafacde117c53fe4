// The CameraDriver in another process (lookout_container --run) on opencv-doc's vtest.avi, seen
// over loopback DDS as vision sees a camera: image, camera info and frame info of each frame
// under one capture stamp; the camera info is the calibration file's at the head's zoom through
// the zoom table; the frame info carries the head state and base pose this process publishes,
// settled only once the head is.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>
#include <numbers>
#include <tuple>

#include "components/runtime/executor.hpp"
#include "components/runtime/node.hpp"
#include "components/runtime/time.hpp"
#include "drivers/camera/calibration.hpp"
#include "msg/lookout_msgs.hpp"
#include "msg/sensor_msgs.hpp"
#include "tests/integration/child_process.hpp"

using namespace lookout::runtime;
using namespace lookout::drivers::camera;
using namespace std::chrono_literals;
using lookout_msgs::msg::BaseState;
using lookout_msgs::msg::CameraFrameInfo;
using lookout_msgs::msg::PtzState;
using sensor_msgs::msg::CameraInfo;
using sensor_msgs::msg::Image;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
const std::string kVideo = "/usr/share/doc/opencv-doc/examples/data/vtest.avi";

using Key = std::tuple<int32_t, uint32_t>;
Key key(const builtin_interfaces::msg::Time& t) {
  return {t.sec, t.nanosec};
}

PtzState head(uint32_t command_id, double pan, double tilt, double zoom, bool settled) {
  PtzState s;
  s.command_id = command_id;
  s.pan = pan;
  s.tilt = tilt;
  s.zoom = zoom;
  s.settled = settled;
  s.pan_min = -100 * kDeg;
  s.pan_max = 100 * kDeg;
  s.tilt_min = -30 * kDeg;
  s.tilt_max = 90 * kDeg;
  s.zoom_min = 1;
  s.zoom_max = 10;
  return s;
}

}  // namespace

TEST(CameraDriverDds, FramesCarryTheCalibrationAtTheHeadsZoomAndTheHeadState) {
  if (!std::filesystem::exists(kVideo)) GTEST_SKIP() << "opencv-doc's " << kVideo << " is absent";
  lookout::testing::TempDir dir("lookout-camera-dds");
  // A calibration with distortion and fx != fy, as a real one is.
  CameraCalibration cal = ideal_calibration(320, 240, 50.0, "vtest");
  cal.K[4] = cal.K[0] * 1.01;
  cal.P[5] = cal.K[4];
  cal.D = {-0.1, 0.02, 0.001, -0.002, 0.0};
  const auto cal_file = dir / "camera.yaml";
  write_calibration(cal, cal_file);
  const ZoomTable table({{1, 50.0}, {2, 26.0}, {4, 13.0}});

  lookout::testing::ChildProcess camera({LOOKOUT_CONTAINER,
                                         "--run",
                                         "lookout::drivers::camera::CameraDriver",
                                         "--name",
                                         "camera",
                                         "-p",
                                         "source:=" + kVideo,
                                         "-p",
                                         "calibration_file:=" + cal_file.string(),
                                         "-p",
                                         "loop:=true",
                                         "-p",
                                         "rate:=15",
                                         "-p",
                                         "zoom_table.zoom:=[1.0, 2.0, 4.0]",
                                         "-p",
                                         "zoom_table.hfov_deg:=[50.0, 26.0, 13.0]",
                                         "-p",
                                         "camera_height:=1.25",
                                         "-p",
                                         "settle_delay:=0.2"});

  auto c = Context::create();
  NodeOptions o;
  o.context = c;
  o.name = "vision_like";
  auto node = std::make_shared<Node>(o);
  std::mutex m;
  std::map<Key, std::shared_ptr<const Image>> images;
  std::map<Key, CameraInfo> cams;
  std::map<Key, CameraFrameInfo> infos;
  auto s1 = node->create_subscription<Image>("/camera/image_raw", "sensor_data",
                                             [&](std::shared_ptr<const Image> i) {
                                               std::lock_guard l(m);
                                               images[key(i->header.stamp)] = i;
                                             });
  auto s2 = node->create_subscription<CameraInfo>("/camera/camera_info", "sensor_data",
                                                  [&](const CameraInfo& i) {
                                                    std::lock_guard l(m);
                                                    cams[key(i.header.stamp)] = i;
                                                  });
  auto s3 = node->create_subscription<CameraFrameInfo>("/camera/frame_info", "default",
                                                       [&](const CameraFrameInfo& i) {
                                                         std::lock_guard l(m);
                                                         infos[key(i.header.stamp)] = i;
                                                       });
  auto ptz = node->create_publisher<PtzState>("/ptz/state");
  auto base = node->create_publisher<BaseState>("/base/state");
  Executor ex(c);
  ex.add_node(node);
  ASSERT_TRUE(ex.spin_until(
      [&] {
        return s1->remote_publisher_count() > 0 && s2->remote_publisher_count() > 0 &&
               s3->remote_publisher_count() > 0 && ptz->remote_subscription_count() > 0 &&
               base->remote_subscription_count() > 0;
      },
      60s))
      << camera.err();

  BaseState b;
  b.pose.x = 1.5;
  b.pose.y = -2.0;
  b.pose.theta = 0.25;
  // A frame with this process's head state in it; the head and base states are published until
  // the driver has them (a sample written before its reader matched is lost).
  auto wait_for = [&](const PtzState& h, bool settled) -> std::optional<CameraFrameInfo> {
    std::optional<CameraFrameInfo> found;
    const auto until = std::chrono::steady_clock::now() + 60s;
    while (!found && std::chrono::steady_clock::now() < until) {
      ptz->publish(h);
      base->publish(b);
      ex.spin_until(
          [&] {
            std::lock_guard l(m);
            for (const auto& [k, i] : infos) {
              if (i.ptz.command_id == h.command_id && i.ptz.settled == settled &&
                  i.base_pose.x == b.pose.x && images.count(k) && cams.count(k)) {
                found = i;
                return true;
              }
            }
            return false;
          },
          500ms);
    }
    return found;
  };

  // The head moving to 2x: frames not settled, the camera info at 2x.
  const auto moving = wait_for(head(7, 0.3, -0.1, 2.0, false), false);
  ASSERT_TRUE(moving) << camera.err();
  // Settled at 4x: settled frames come, at 4x, with the head's pose and the base's.
  const PtzState settled_head = head(8, -0.4, 0.2, 4.0, true);
  const auto settled = wait_for(settled_head, true);
  ASSERT_TRUE(settled) << camera.err();

  std::lock_guard l(m);
  for (const auto* info : {&*moving, &*settled}) {
    const Key k = key(info->header.stamp);
    const Image& image = *images.at(k);
    const CameraInfo& ci = cams.at(k);
    EXPECT_EQ(image.encoding, "bgr8");
    EXPECT_EQ(image.width, 320u);
    EXPECT_EQ(image.height, 240u);
    EXPECT_EQ(image.data.size(), 320u * 240u * 3u);
    EXPECT_EQ(image.header.frame_id, "camera");
    EXPECT_EQ(ci.header.frame_id, "camera");
    EXPECT_EQ(info->header.frame_id, "camera");
    // Stamped at capture, by the wall clock (within a minute of now on this machine).
    const double stamp = to_seconds(info->header.stamp);
    const double now =
        std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
    EXPECT_LT(std::fabs(now - stamp), 60.0);
    // The camera info: the file's, its focal lengths at the head's zoom by the table.
    const double scale =
        std::tan(50.0 * kDeg / 2) / std::tan(table.hfov_deg(info->ptz.zoom) * kDeg / 2);
    EXPECT_NEAR(ci.k[0], cal.K[0] * scale, 1e-9 * cal.K[0] * scale);
    EXPECT_NEAR(ci.k[4], cal.K[4] * scale, 1e-9 * cal.K[4] * scale);
    EXPECT_EQ(ci.k[2], cal.K[2]);
    EXPECT_EQ(ci.k[5], cal.K[5]);
    EXPECT_NEAR(ci.p[0], cal.P[0] * scale, 1e-9 * cal.P[0] * scale);
    EXPECT_EQ(ci.d, cal.D);
    EXPECT_EQ(ci.distortion_model, "plumb_bob");
    EXPECT_EQ(ci.width, 320u);
    EXPECT_EQ(ci.height, 240u);
    EXPECT_NEAR(info->ptz.horizontal_fov, table.hfov_deg(info->ptz.zoom) * kDeg, 1e-9);
    EXPECT_EQ(info->camera_height, 1.25);
    EXPECT_EQ(info->base_pose.y, -2.0);
    EXPECT_EQ(info->base_pose.theta, 0.25);
  }
  EXPECT_EQ(moving->ptz.zoom, 2.0);
  EXPECT_EQ(settled->ptz.pan, settled_head.pan);
  EXPECT_EQ(settled->ptz.tilt, settled_head.tilt);
  EXPECT_EQ(settled->ptz.zoom, 4.0);
  EXPECT_EQ(settled->ptz.zoom_max, 10.0);
  // Frames are stamped in capture order, and the first settled one came settle_delay after the
  // first frame with the settled head in it (which went out unsettled).
  EXPECT_GT(to_seconds(settled->header.stamp), to_seconds(moving->header.stamp));
  std::optional<double> first_settled, first_of_command;
  for (const auto& [k, i] : infos) {
    if (i.ptz.command_id != 8) continue;
    if (!first_of_command) first_of_command = to_seconds(i.header.stamp);
    if (i.ptz.settled && !first_settled) first_settled = to_seconds(i.header.stamp);
  }
  ASSERT_TRUE(first_settled && first_of_command);
  EXPECT_GE(*first_settled - *first_of_command, 0.2 - 0.07);  // a 15 fps frame's slack
  EXPECT_TRUE(camera.wait(0ms) == std::nullopt) << "the camera process ended: " << camera.err();
  EXPECT_EQ(camera.stop(), 0) << camera.err();
}
