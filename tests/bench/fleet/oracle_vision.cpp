#include "tests/bench/fleet/oracle_vision.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "components/runtime/registry.hpp"
#include "components/runtime/time.hpp"
#include "drivers/sim/face_view.hpp"
#include "drivers/sim/planning_map.hpp"
#include "tools/eval/search_eval.hpp"
#include "tools/problem.hpp"

namespace lookout::bench {
namespace {

// Stamps carry nanoseconds, the clock's sums doubles (as the vision component's).
constexpr double kClockTolerance = 1e-6;
// Wall seconds a command waits for the simulator's clock before it goes anyway.
constexpr double kClockWait = 1.0;

bool same_look(const lookout_msgs::msg::LookRequest& a, const lookout_msgs::msg::LookRequest& b) {
  return a.request_id == b.request_id && a.view_id == b.view_id && a.node_id == b.node_id &&
         a.pan == b.pan && a.tilt == b.tilt && a.objects == b.objects;
}

}  // namespace

VisionOracle::VisionOracle(sim::World world, const std::string& objects_file,
                           const planning::PlannerOptions& planner)
    : world_(std::move(world)), options_(sim::planner_options(world_, planner)) {
  // The objects as the planner knows them, read as `lookout eval search` reads them.
  tools::ProblemSources sources;
  sources.world = world_.source;
  sources.objects_file = objects_file.empty() ? world_.objects_file : objects_file;
  objects_ = tools::planning_problem(world_, sources, options_.cell_size).objects;
  constraints_ = planning::compute_constraints(objects_, options_);
  caster_ = std::make_unique<sim::WorldRayCaster>(world_, /*include_objects=*/true);
}

std::optional<Eigen::Vector2d> VisionOracle::node_position(int node) const {
  if (const sim::NavNode* n = world_.graph.find(node)) return n->position;
  return std::nullopt;
}

bool VisionOracle::knows(const std::string& object) const {
  return std::any_of(objects_.begin(), objects_.end(),
                     [&](const planning::ObjectModel& m) { return m.name == object; });
}

Eigen::Vector3d VisionOracle::camera_at(double x, double y, double theta, double height) const {
  const double forward = world_.camera.mount_forward;
  return {x + forward * std::cos(theta), y + forward * std::sin(theta), height};
}

std::vector<VisionOracle::Sighting> VisionOracle::look(
    const Eigen::Vector3d& camera, double pan, double tilt,
    const std::vector<std::string>& objects) const {
  std::vector<Sighting> out;
  for (const sim::SimObject& o : world_.objects) {
    if (std::find(objects.begin(), objects.end(), o.name) == objects.end()) continue;
    std::size_t k = 0;
    while (k < objects_.size() && objects_[k].name != o.name) ++k;
    if (k == objects_.size()) continue;  // placed, but not an object the robot knows
    const sim::FaceView face = sim::front_face_view(o.box, camera);
    Sighting s;
    s.object = o.name;
    s.position = face.centre;
    s.distance = face.distance;
    s.sight = tools::sight(*caster_, camera, tools::SightTarget{face.centre, face.normal},
                           constraints_[k], options_, tools::CameraView{pan, tilt});
    out.push_back(std::move(s));
  }
  return out;
}

OracleVision::OracleVision(const runtime::NodeOptions& o) : Node(o) {
  const std::string world_file = declare_parameter<std::string>(
      "world", "", {"the world file the simulator renders (sim.world): the ground truth"});
  const std::string objects_file = declare_parameter<std::string>(
      "objects_file", "", {"objects file (their sizes); empty: the one the world names"});
  planning::PlannerOptions planner = tools::shipped_search_planner_options();
  planner.detection_vote_cells = declare_parameter<double>(
      "detection_vote_cells", planner.detection_vote_cells,
      {"as the planner's: the distance intervals the objects are found in", 0.1, 100.0});
  planner.tilt_at_final_zoom = declare_parameter<bool>(
      "tilt_at_final_zoom", planner.tilt_at_final_zoom,
      {"as the planner's: an object the head cannot hold at its final zoom is not found"});
  processing_per_object_s_ = declare_parameter<double>(
      "processing_time_per_object", 2.0,
      {"modeled seconds per view and sought object (paper 4.5), as the vision component's", 0.0,
       60.0});
  view_timeout_ = declare_parameter<double>("view_timeout", 5.0,
                                            {"seconds to wait for a settled frame", 0.05, 600.0});
  retries_ =
      declare_parameter<int>("retries", 1, {"times a timed-out frame is asked again", 0, 10});
  // The vision component's, which search.params.yaml sets: accepted so that the bench launch
  // file shares the product's parameter files; an oracle has no recognition to configure.
  declare_parameter<bool>("geometric_check", true, {"ignored (the vision component's)"});
  if (world_file.empty()) reject_parameter("world", "give the world file the simulator renders");
  try {
    oracle_ = std::make_unique<VisionOracle>(sim::load_world(world_file), objects_file, planner);
  } catch (const std::exception& e) {
    reject_parameter("world", e.what());
  }
  logger().info("vision ORACLE (benchmarks only): answering from the ground truth of {}",
                world_file);

  ptz_pub_ = create_publisher<lookout_msgs::msg::PtzCommand>("ptz/command");
  result_pub_ = create_publisher<lookout_msgs::msg::LookResult>("vision/result");
  wait_pub_ = create_publisher<builtin_interfaces::msg::Duration>("sim/wait");
  look_sub_ = create_subscription<lookout_msgs::msg::LookRequest>(
      "vision/look", "default", [this](const lookout_msgs::msg::LookRequest& r) { on_look(r); });
  ptz_state_sub_ = create_subscription<lookout_msgs::msg::PtzState>(
      "ptz/state", "default", [this](const lookout_msgs::msg::PtzState& s) { on_ptz_state(s); });
  info_sub_ = create_subscription<lookout_msgs::msg::CameraFrameInfo>(
      "camera/frame_info", "default",
      [this](const lookout_msgs::msg::CameraFrameInfo& i) { on_frame_info(i); });
  watchdog_ = create_timer(std::chrono::milliseconds(50), [this] { on_watchdog(); });
}

void OracleVision::reply_failed(const lookout_msgs::msg::LookRequest& request,
                                const std::string& why) {
  lookout_msgs::msg::LookResult r;
  r.request_id = request.request_id;
  r.view_id = request.view_id;
  r.status = lookout_msgs::msg::LookResult::FAILED;
  r.error = why;
  logger().warn("view {} rejected: {}", request.view_id, why);
  result_pub_->publish(std::move(r));
}

void OracleVision::on_look(const lookout_msgs::msg::LookRequest& request) {
  std::lock_guard lock(mutex_);
  // Asked again (a reader joined the look topic): the view under way goes on, one done is
  // answered from its result.
  if (active_ && active_->request.request_id == request.request_id &&
      active_->request.view_id == request.view_id) {
    return;
  }
  if (!active_ && last_result_ && same_look(last_request_, request)) {
    result_pub_->publish(last_result_);
    return;
  }
  if (active_) {
    return reply_failed(request,
                        "vision is busy with view " + std::to_string(active_->request.view_id));
  }
  if (request.objects.empty()) return reply_failed(request, "no objects to look for");
  for (const auto& name : request.objects) {
    if (!oracle_->knows(name)) return reply_failed(request, "unknown object '" + name + "'");
  }
  if (!std::isfinite(request.pan) || !std::isfinite(request.tilt)) {
    return reply_failed(request, "pan and tilt must be finite");
  }
  active_.emplace();
  active_->request = request;
  command();
}

void OracleVision::command() {
  Active& a = *active_;
  // A view beyond the head's reach is looked at from as close as it goes (as the vision
  // component does); the settled frame reports where the camera really pointed.
  a.pan = a.request.pan;
  a.tilt = a.request.tilt;
  if (limits_) {
    a.pan = std::clamp(a.pan, limits_->pan_min, limits_->pan_max);
    a.tilt = std::clamp(a.tilt, limits_->tilt_min, limits_->tilt_max);
  }
  a.command_id = next_command_id_++;
  a.sent = runtime::Clock::now();
  a.deferred = clock_seen_ + kClockTolerance < clock_needed_;
  if (!a.deferred) send_command();
}

void OracleVision::send_command() {
  Active& a = *active_;
  a.deferred = false;
  lookout_msgs::msg::PtzCommand c;
  c.command_id = a.command_id;
  c.pan = a.pan;
  c.tilt = a.tilt;
  c.zoom = 1.0;
  ptz_pub_->publish(std::move(c));
}

void OracleVision::on_ptz_state(const lookout_msgs::msg::PtzState& state) {
  std::lock_guard lock(mutex_);
  if (state.pan_min < state.pan_max && state.tilt_min < state.tilt_max) limits_ = state;
  // The modeled processing is counted before the next command, so every stamp is the same in
  // every run (the vision component's send_command).
  clock_seen_ = std::max(clock_seen_, runtime::to_seconds(state.header.stamp));
  if (active_ && active_->deferred && clock_seen_ + kClockTolerance >= clock_needed_) {
    send_command();
  }
}

void OracleVision::on_frame_info(const lookout_msgs::msg::CameraFrameInfo& info) {
  std::lock_guard lock(mutex_);
  if (!active_ || info.ptz.command_id != active_->command_id || !info.ptz.settled) return;
  const Active& a = *active_;
  // The base stands at the view's node (the simulator drives to it exactly); the pose the frame
  // reports carries the simulated localization's error, which would move the camera between runs
  // and robots. Its heading has none (pose_error_theta is 0 unless a world sets it).
  const double theta = info.base_pose.theta;
  const Eigen::Vector2d at = oracle_->node_position(a.request.node_id)
                                 .value_or(Eigen::Vector2d(info.base_pose.x, info.base_pose.y));
  const Eigen::Vector3d camera = oracle_->camera_at(
      at.x(), at.y(), theta,
      info.camera_height > 0 ? info.camera_height : oracle_->options().camera_height);
  const auto seen = oracle_->look(camera, theta + info.ptz.pan, info.ptz.tilt, a.request.objects);

  const double processing =
      processing_per_object_s_ * static_cast<double>(a.request.objects.size());
  const double stamp = runtime::to_seconds(info.header.stamp);
  auto r = std::make_unique<lookout_msgs::msg::LookResult>();
  r->request_id = a.request.request_id;
  r->view_id = a.request.view_id;
  r->status = lookout_msgs::msg::LookResult::COMPLETED;
  r->header.stamp = runtime::to_stamp(stamp + processing);
  r->images = 1;
  r->zooms = 0;
  for (const auto& s : seen) {
    if (s.sight != tools::Sight::kSeen) continue;
    lookout_msgs::msg::ObjectFound m;
    m.header.frame_id = "map";
    m.header.stamp = info.header.stamp;
    m.request_id = a.request.request_id;
    m.object = s.object;
    m.position.x = s.position.x();
    m.position.y = s.position.y();
    m.position.z = s.position.z();
    m.distance = s.distance;
    m.distance_method = lookout_msgs::msg::Hypothesis::DISTANCE_SIFT;
    m.pan = info.ptz.pan;
    m.tilt = info.ptz.tilt;
    m.zoom = 1.0;
    m.node_id = a.request.node_id;
    m.view_id = a.request.view_id;
    logger().info("view {}: '{}' in sight, {:.2f} m away (ground truth)", a.request.view_id,
                  s.object, s.distance);
    r->found.push_back(std::move(m));
  }
  if (processing > 0.0) {
    clock_needed_ = stamp + processing;
    wait_pub_->publish(runtime::to_stamp<builtin_interfaces::msg::Duration>(processing));
  }
  last_request_ = a.request;
  active_.reset();
  last_result_ = std::move(r);
  result_pub_->publish(last_result_);
}

void OracleVision::on_watchdog() {
  std::lock_guard lock(mutex_);
  if (!active_) return;
  const double waited =
      std::chrono::duration<double>(runtime::Clock::now() - active_->sent).count();
  if (active_->deferred && waited >= kClockWait) {
    logger().warn("no PTZ state stamped after {:.3f} s within {:.0f} s: commanding anyway",
                  clock_needed_, kClockWait);
    send_command();
    return;
  }
  if (waited < view_timeout_) return;
  if (active_->attempts < retries_) {
    ++active_->attempts;
    logger().warn("view {}: no settled frame after {:.1f} s, asking again",
                  active_->request.view_id, waited);
    command();
    return;
  }
  auto r = std::make_unique<lookout_msgs::msg::LookResult>();
  r->request_id = active_->request.request_id;
  r->view_id = active_->request.view_id;
  r->status = lookout_msgs::msg::LookResult::TIMED_OUT;
  r->error = "no settled frame from the camera after " + std::to_string(retries_ + 1) + " attempts";
  logger().warn("view {}: {}", r->view_id, r->error);
  last_request_ = active_->request;
  active_.reset();
  last_result_ = std::move(r);
  result_pub_->publish(last_result_);
}

}  // namespace lookout::bench

LOOKOUT_REGISTER_COMPONENT(lookout::bench::OracleVision, "lookout::bench::OracleVision",
                           "benchmarks only: a vision stand-in answering from the world's ground "
                           "truth (object in the view's frustum, in range, facing, unoccluded)")
