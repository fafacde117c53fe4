// lookout-render: writes one simulated camera frame to a PNG, so a person can see what the
// robot sees. Angles on the command line are in degrees (for people); the library uses radians.
#include "drivers/sim/camera.hpp"
#include "drivers/sim/world.hpp"
#include "tools/cli.hpp"

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>

namespace {

constexpr const char* kUsage =
    R"(usage: lookout-render --world FILE (--node ID | --pose X,Y,YAW_DEG)
                      [--pan DEG] [--tilt DEG] [--zoom Z] [--seed N] [--clean] --out FILE.png

Renders one 320x240 frame of the simulated pan/tilt/zoom camera and writes it as a PNG.
  --world FILE      world file (YAML, see docs/world_format.md)
  --node ID         put the robot at this navigation node, heading the world's start yaw
  --pose X,Y,YAW    or at this pose: metres in the map frame and heading in DEGREES
  --pan DEG         camera pan in DEGREES, positive to the left (default 0)
  --tilt DEG        camera tilt in DEGREES, positive up (default 0)
  --zoom Z          magnification, 1 (widest) to 13 (default 1)
  --seed N          noise and lighting seed (default 0)
  --clean           no noise, blur or lighting variation
  --out FILE.png    where to write the image
)";

}  // namespace

int main(int argc, char** argv) {
  using namespace lookout::sim;
  constexpr double deg = std::numbers::pi / 180.0;
  std::string world_path, out_path, pose_text;
  std::optional<int> node;
  PtzPose ptz;
  std::uint64_t seed = 0;
  bool clean = false;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string flag = argv[i];
      if (flag == "--help" || flag == "-h") {
        std::cout << kUsage;
        return 0;
      }
      if (flag == "--clean") {
        clean = true;
        continue;
      }
      if (i + 1 >= argc) throw std::invalid_argument(flag + " needs a value");
      const std::string value = argv[++i];
      if (flag == "--world") {
        world_path = value;
      } else if (flag == "--out") {
        out_path = value;
      } else if (flag == "--node") {
        node = static_cast<int>(lookout::tools::parse_integer(flag, value, 0, 1 << 30));
      } else if (flag == "--pose") {
        pose_text = value;
      } else if (flag == "--pan") {
        ptz.pan = lookout::tools::parse_number(flag, value) * deg;
      } else if (flag == "--tilt") {
        ptz.tilt = lookout::tools::parse_number(flag, value) * deg;
      } else if (flag == "--zoom") {
        ptz.zoom = lookout::tools::parse_number(flag, value);
      } else if (flag == "--seed") {
        seed = static_cast<std::uint64_t>(lookout::tools::parse_integer(flag, value, 0));
      } else {
        throw std::invalid_argument("unknown option " + flag);
      }
    }
    if (world_path.empty() || out_path.empty() || (!node && pose_text.empty())) {
      throw std::invalid_argument("--world, --out and one of --node or --pose are required");
    }
    const World world = load_world(world_path);
    Pose2D robot;
    if (node) {
      const NavNode* n = world.graph.find(*node);
      if (!n)
        throw std::invalid_argument("--node: node " + std::to_string(*node) + " not in world");
      robot = {n->position.x(), n->position.y(), world.start_yaw};
    } else {
      std::stringstream in(pose_text);
      std::string part;
      double v[3];
      for (int k = 0; k < 3; ++k) {
        if (!std::getline(in, part, ',')) throw std::invalid_argument("--pose needs X,Y,YAW_DEG");
        v[k] = lookout::tools::parse_number("--pose", part);
      }
      robot = {v[0], v[1], v[2] * deg};
    }
    if (ptz.pan < world.ptz.pan_min_deg * deg - 1e-9 ||
        ptz.pan > world.ptz.pan_max_deg * deg + 1e-9 ||
        ptz.tilt < world.ptz.tilt_min_deg * deg - 1e-9 ||
        ptz.tilt > world.ptz.tilt_max_deg * deg + 1e-9 || ptz.zoom < world.ptz.zoom_min ||
        ptz.zoom > world.ptz.zoom_max) {
      throw std::invalid_argument("pan, tilt or zoom outside the camera head's range");
    }
    CameraOptions options = world.camera;
    if (clean) {
      options.noise_sigma = 0;
      options.blur_sigma = 0;
      options.lighting_variation = 0;
    }
    const CameraRenderer camera(world, options);
    const cv::Mat image = camera.render(robot, ptz, seed);
    if (!cv::imwrite(out_path, image)) throw std::runtime_error("cannot write " + out_path);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "lookout-render: " << e.what() << "\n";
    return 2;
  }
}
