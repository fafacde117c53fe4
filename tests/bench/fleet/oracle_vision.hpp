// OracleVision: a stand-in for the vision component, for the fleet benchmark only
// (tests/bench/fleet_makespan.sh --oracle, issue 27), so that the robots' coordination is measured
// apart from recognition: it answers each look from the world file's ground truth, the same
// world the simulator renders. Never loaded by a product launch file (only by
// tests/bench/fleet/fleet_oracle.launch.yaml, in lookout_bench_container).
//
// A sought object is found when `lookout eval search` would call it covered by the view
// (tools/octomap/coverage.hpp `sight`): its front face's centre in range (the planner's distance
// interval for it), its face turned toward the camera within sim::kMaxFaceViewAngle, inside the
// view's 1x frustum, and nothing of the world (walls, furniture, other objects) in between. It is
// found at its front face's true centre.
//
// As the vision component does, it commands the head to the view (pan and tilt relative to the
// base, zoom 1) and waits for the settled frame: the camera stands at the view's node (the
// base's true position), heading and head as the frame reports them;
// it then asks the simulator's clock for `processing_time_per_object` seconds per sought object
// (one image, as the real vision's first image at 1x; no zoom frames, which a plan's room costs do
// not count either) on sim/wait, and stamps the result after them.
//
//   subscribes  vision/look         lookout_msgs/LookRequest       default
//               camera/frame_info   lookout_msgs/CameraFrameInfo   default
//               ptz/state           lookout_msgs/PtzState          default (the head's limits, and
//                                   the clock that counted the processing)
//   publishes   ptz/command         lookout_msgs/PtzCommand        default
//               vision/result       lookout_msgs/LookResult        default
//               sim/wait            builtin_interfaces/Duration    default
#pragma once

#include <Eigen/Core>

#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "components/runtime/node.hpp"
#include "drivers/sim/octomap_builder.hpp"
#include "drivers/sim/world.hpp"
#include "msg/builtin_interfaces.hpp"
#include "msg/lookout_msgs.hpp"
#include "planning/object_constraints.hpp"
#include "planning/options.hpp"
#include "tools/octomap/coverage.hpp"

namespace lookout::bench {

// The ground truth's answer to a view, without DDS (tested on its own).
class VisionOracle {
 public:
  // `objects_file` empty: the world's objects file, else the world's objects (their sizes give
  // the distance intervals, as the planner's). `planner`: the options the planner plans with;
  // the world's camera and head are laid over them (sim::planner_options). Throws
  // std::invalid_argument or common::YamlError naming the file.
  VisionOracle(sim::World world, const std::string& objects_file,
               const planning::PlannerOptions& planner);

  struct Sighting {
    std::string object;
    Eigen::Vector3d position{0, 0, 0};  // the front face's true centre, map frame
    double distance = 0.0;              // camera to it
    tools::Sight sight = tools::Sight::kRange;
  };
  // Every placed object named in `objects`, and how a camera at `camera` (map frame) panned to
  // `pan` (map frame) and tilted to `tilt`, at 1x, sees it; sight kSeen is found.
  std::vector<Sighting> look(const Eigen::Vector3d& camera, double pan, double tilt,
                             const std::vector<std::string>& objects) const;
  // The camera's optical centre for a base pose (map frame) and camera height: the world's
  // camera sits mount_forward ahead of the base centre.
  Eigen::Vector3d camera_at(double x, double y, double theta, double height) const;
  // Where a node of the world's graph stands; nullopt for one it does not have.
  std::optional<Eigen::Vector2d> node_position(int node) const;
  bool knows(const std::string& object) const;
  const planning::PlannerOptions& options() const { return options_; }

 private:
  sim::World world_;
  planning::PlannerOptions options_;
  std::vector<planning::ObjectModel> objects_;
  std::vector<planning::ObjectConstraints> constraints_;
  std::unique_ptr<sim::WorldRayCaster> caster_;  // holds the objects: they occlude each other
};

class OracleVision : public runtime::Node {
 public:
  explicit OracleVision(const runtime::NodeOptions& options);

 private:
  struct Active {
    lookout_msgs::msg::LookRequest request;
    uint32_t command_id = 0;
    double pan = 0.0, tilt = 0.0;  // as commanded (within the head's limits)
    runtime::Clock::time_point sent;
    int attempts = 0;
    bool deferred = false;  // the command waits for the simulator's clock (send_command)
  };

  void on_look(const lookout_msgs::msg::LookRequest& request);
  void on_frame_info(const lookout_msgs::msg::CameraFrameInfo& info);
  void on_ptz_state(const lookout_msgs::msg::PtzState& state);
  void on_watchdog();
  // With the lock held.
  void command();
  void send_command();
  void reply_failed(const lookout_msgs::msg::LookRequest& request, const std::string& why);

  std::unique_ptr<VisionOracle> oracle_;
  double processing_per_object_s_ = 2.0;
  double view_timeout_ = 5.0;
  int retries_ = 1;
  std::mutex mutex_;
  std::optional<Active> active_;
  std::optional<lookout_msgs::msg::PtzState> limits_;  // the head's, from its latest state
  // The last view's result, for a view asked again (as the vision component answers it).
  std::shared_ptr<const lookout_msgs::msg::LookResult> last_result_;
  lookout_msgs::msg::LookRequest last_request_;
  uint32_t next_command_id_ = 1;
  double clock_needed_ = 0.0;  // modeled seconds: the last frame's stamp and its processing
  double clock_seen_ = 0.0;    // the latest PTZ state's stamp

  std::shared_ptr<runtime::Publisher<lookout_msgs::msg::PtzCommand>> ptz_pub_;
  std::shared_ptr<runtime::Publisher<lookout_msgs::msg::LookResult>> result_pub_;
  std::shared_ptr<runtime::Publisher<builtin_interfaces::msg::Duration>> wait_pub_;
  std::shared_ptr<runtime::Subscription<lookout_msgs::msg::LookRequest>> look_sub_;
  std::shared_ptr<runtime::Subscription<lookout_msgs::msg::CameraFrameInfo>> info_sub_;
  std::shared_ptr<runtime::Subscription<lookout_msgs::msg::PtzState>> ptz_state_sub_;
  std::shared_ptr<runtime::Timer> watchdog_;
};

}  // namespace lookout::bench
