#include "drivers/sim/components/simulator.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <random>

#include <opencv2/imgproc.hpp>

#include "components/runtime/registry.hpp"
#include "drivers/image_message.hpp"
#include "drivers/sim/components/messages.hpp"
#include "drivers/sim/ground_truth.hpp"
#include "drivers/sim/octomap_builder.hpp"

namespace lookout::sim {
namespace {

using lookout_msgs::msg::BaseState;

// Distinct, reproducible noise per frame and per scan from one seed.
uint64_t mix(uint64_t seed, uint64_t salt, uint64_t seq) {
  uint64_t z = seed * 0x9E3779B97F4A7C15ull + salt * 0xBF58476D1CE4E5B9ull + seq;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

std::chrono::duration<double> period(double rate_hz) {
  return std::chrono::duration<double>(1.0 / rate_hz);
}

// Robots agree on the wall clock only: each one's modeled clock is its own.
double wall_seconds() {
  return std::chrono::duration<double>(runtime::Clock::now().time_since_epoch()).count();
}

}  // namespace

Simulator::Simulator(const runtime::NodeOptions& options) : Node(options) {
  const auto world_file = declare_parameter<std::string>(
      "world", "", {"world file to simulate (docs/world_format.md); required"});
  const double camera_rate = declare_parameter<double>(
      "camera_rate", 10.0, {"free-running frames per wall-clock second; 0: none", 0.0, 200.0});
  const double scan_rate = declare_parameter<double>(
      "scan_rate", 5.0, {"free-running scans per wall-clock second; 0: none", 0.0, 200.0});
  const double state_rate = declare_parameter<double>(
      "state_rate", 5.0,
      {"base and PTZ state republished per wall-clock second; 0: only on change", 0.0, 200.0});
  camera_frames_ = declare_parameter<int64_t>(
      "camera_frames", -1,
      {"frames the camera publishes before it fails (a camera that stops); -1: no limit", -1.0,
       9.007199254740992e15});
  frame_on_motion_ = declare_parameter<bool>(
      "frame_on_motion", true,
      {"publish a frame (and, after driving, a scan) as soon as a motion completes"});
  noise_seed_ = static_cast<uint64_t>(declare_parameter<int64_t>(
      "noise_seed", 1,
      {"seed of camera, laser and localization noise", 0.0, 9.007199254740992e15}));
  const double map_resolution = declare_parameter<double>(
      "map_resolution", 0.05, {"occupancy grid cell size, metres", 0.01, 1.0});
  const double octomap_resolution = declare_parameter<double>(
      "octomap_resolution", 0.05,
      {"voxel size of the OctoMap published on octomap_binary, metres; 0: none", 0.0, 1.0});
  if (octomap_resolution > 0 && octomap_resolution < 0.01) {
    reject_parameter("octomap_resolution", "must be 0 (no OctoMap) or at least 0.01");
  }
  // A real robot knows its pose from its localization (AMCL's error at rest is a few centimetres
  // and a degree or two), so the pose it reports is off by an error drawn anew on each arrival and
  // held while it stays; what it sees is rendered from where it truly is (issue 23).
  pose_error_xy_ = declare_parameter<double>(
      "pose_error_xy", 0.05,
      {"standard deviation of the reported base position's error, metres, per axis; 0: exact", 0.0,
       1.0});
  pose_error_theta_ =
      declare_parameter<double>(
          "pose_error_theta_deg", 2.0,
          {"standard deviation of the reported base heading's error, degrees; 0: exact", 0.0,
           45.0}) *
      std::numbers::pi / 180.0;
  pose_goal_tolerance_ = declare_parameter<double>(
      "pose_goal_tolerance", 0.1,
      {"a pose goal (node_id < 0) must be this close to a graph node, metres", 0.0, 10.0});
  for (int64_t n : declare_parameter<std::vector<int64_t>>(
           "blocked_nodes", {},
           {"nodes the base cannot reach though the graph has them (a closed door): goals there "
            "fail"})) {
    blocked_nodes_.insert(static_cast<int>(n));
  }
  // Several robots in one world (issue 27) start at nodes of their own.
  const int64_t start_node = declare_parameter<int64_t>(
      "start_node", -1, {"node the robot starts at; -1: the world file's start.node"});
  // Several robots in one world (issue 27): each robot's name is its namespace.
  const bool reservation = declare_parameter<bool>(
      "reservation", get_namespace() != "/",
      {"reserve graph nodes against the other robots on /fleet/reservations (the robot's name is "
       "its namespace); default: on under a namespace"});
  ReservationOptions reservation_options;
  reservation_options.timeout = declare_parameter<double>(
      "reservation_timeout", reservation_options.timeout,
      {"wall seconds after which a robot not heard holds no node", 0.1, 600.0});
  reservation_options.period = declare_parameter<double>(
      "reservation_period", reservation_options.period,
      {"wall seconds between publications of this robot's reservation", 0.01, 60.0});
  reservation_options.settle = declare_parameter<double>(
      "reservation_settle", reservation_options.settle,
      {"wall seconds a wanted node is published before the base drives into it", 0.0, 10.0});
  if (reservation) {
    if (get_namespace() == "/")
      reject_parameter("reservation", "needs a namespace (the robot's name)");
    if (auto err = reservation_options.validate()) reject_parameter(err->key, err->message);
    reservations_.emplace(get_namespace().substr(1), reservation_options);
  }
  const bool publish_truth =
      declare_parameter<bool>("publish_ground_truth", true,
                              {"publish object poses on sim/ground_truth (evaluation tools only)"});
  const auto truth_file = declare_parameter<std::string>(
      "ground_truth_file", "", {"also write the object poses (YAML) to this file; empty: no"});
  camera_frame_ = declare_parameter<std::string>("camera_frame", "camera", {"camera frame id"});
  image_encoding_ = declare_parameter<std::string>(
      "image_encoding", "bgr8",
      {"encoding of camera/image_raw, as cameras give them",
       std::vector<std::string>{"bgr8", "rgb8", "mono8", "bgra8", "rgba8"}});
  laser_frame_ = declare_parameter<std::string>("laser_frame", "laser", {"laser frame id"});
  base_frame_ = declare_parameter<std::string>("base_frame", "base_link", {"base frame id"});
  map_frame_ = declare_parameter<std::string>("map_frame", "map", {"map frame id"});
  const std::pair<const char*, const std::string*> frames[] = {{"camera_frame", &camera_frame_},
                                                               {"laser_frame", &laser_frame_},
                                                               {"base_frame", &base_frame_},
                                                               {"map_frame", &map_frame_}};
  for (const auto& [key, frame] : frames) {
    if (frame->empty()) {
      throw runtime::ParameterError(options.where.str() + ": component '" + name() +
                                    "': parameter '" + key + "' must not be empty");
    }
  }
  if (world_file.empty()) {
    throw runtime::ParameterError(options.where.str() + ": component '" + name() + "' (" +
                                  options.class_name +
                                  "): parameter 'world' is required (a world file path)");
  }
  // A malformed world throws WorldError, whose message is file:line: key: problem.
  World world = load_world(world_file);
  if (start_node >= 0) {
    if (start_node > std::numeric_limits<int>::max() ||
        !world.graph.find(static_cast<int>(start_node))) {
      throw runtime::ParameterError(
          options.where.str() + ": component '" + name() + "': parameter 'start_node': node " +
          std::to_string(start_node) + " is not in the graph of " + world_file);
    }
    world.start_node = static_cast<int>(start_node);
  }
  robot_ = std::make_unique<SimulatedRobot>(std::move(world));
  const World& w = robot_->world();
  draw_pose_error_locked();

  image_pub_ = create_publisher<sensor_msgs::msg::Image>("camera/image_raw", "sensor_data");
  frame_info_pub_ =
      create_publisher<lookout_msgs::msg::CameraFrameInfo>("camera/frame_info", "default");
  camera_info_pub_ =
      create_publisher<sensor_msgs::msg::CameraInfo>("camera/camera_info", "sensor_data");
  ptz_state_pub_ = create_publisher<lookout_msgs::msg::PtzState>("ptz/state", "default");
  ptz_error_pub_ = create_publisher<std_msgs::msg::String>("ptz/error", "default");
  scan_pub_ = create_publisher<sensor_msgs::msg::LaserScan>("scan", "sensor_data");
  base_state_pub_ = create_publisher<lookout_msgs::msg::BaseState>("base/state", "default");
  map_pub_ = create_publisher<nav_msgs::msg::OccupancyGrid>("map", "latched");
  graph_pub_ = create_publisher<lookout_msgs::msg::NavGraph>("nav_graph", "latched");

  map_pub_->publish(occupancy_grid(w, map_resolution, map_frame_));
  graph_pub_->publish(nav_graph(w, map_frame_));
  if (octomap_resolution > 0) {
    // The room as a robot's depth sweeps from the nodes map it, without the objects (issue 7).
    OctoMapBuildOptions b;
    b.resolution = octomap_resolution;
    OctoMapBuildStats stats;
    const auto tree = build_octomap(w, b, &stats);
    octomap_pub_ = create_publisher<octomap_msgs::msg::Octomap>("octomap_binary", "latched");
    octomap_pub_->publish(octomap_message(*tree, map_frame_));
    logger().info("OctoMap of the room published: {} sweeps, {} points, {:.1f} s", stats.sweeps,
                  stats.points, stats.seconds);
  }
  if (publish_truth) {
    ground_truth_pub_ = create_publisher<std_msgs::msg::String>("sim/ground_truth", "latched");
    std_msgs::msg::String truth;
    truth.data = ground_truth_yaml(w);
    ground_truth_pub_->publish(std::move(truth));
  }
  if (!truth_file.empty()) {
    std::ofstream out(truth_file);
    out << ground_truth_yaml(w);
    if (!out.flush()) {
      throw std::runtime_error("component '" + name() + "': cannot write ground_truth_file '" +
                               truth_file + "'");
    }
  }

  ptz_sub_ = create_subscription<lookout_msgs::msg::PtzCommand>(
      "ptz/command", "default",
      [this](const lookout_msgs::msg::PtzCommand& c) { on_ptz_command(c); });
  goal_sub_ = create_subscription<lookout_msgs::msg::NavGoal>(
      "base/goal", "default", [this](const lookout_msgs::msg::NavGoal& g) { on_goal(g); });
  wait_sub_ = create_subscription<builtin_interfaces::msg::Duration>(
      "sim/wait", "default", [this](const builtin_interfaces::msg::Duration& d) { on_wait(d); });
  if (reservations_) {
    reservation_pub_ = create_publisher<lookout_msgs::msg::NodeReservation>("/fleet/reservations");
    reservation_sub_ = create_subscription<lookout_msgs::msg::NodeReservation>(
        "/fleet/reservations", "default",
        [this](const lookout_msgs::msg::NodeReservation& r) { on_reservation(r); });
    drive_timer_ = create_timer(period(50.0), [this] {
      std::lock_guard lock(mutex_);
      try {
        step_drive_locked();
        publish_reservation_locked(true);
      } catch (const std::exception& e) {
        logger().error("driving node by node failed: {}", e.what());
      }
    });
  }
  if (camera_rate > 0) camera_timer_ = create_timer(period(camera_rate), [this] { capture(); });
  if (scan_rate > 0) scan_timer_ = create_timer(period(scan_rate), [this] { scan(); });
  if (state_rate > 0) state_timer_ = create_timer(period(state_rate), [this] { publish_states(); });

  logger().info("simulating '{}' ({}): {} nodes, {} objects, start at node {}", w.name, w.source,
                w.graph.nodes.size(), w.objects.size(), w.start_node);
}

double Simulator::robot_time() const {
  std::lock_guard lock(mutex_);
  return robot_->time();
}

RobotSnapshot Simulator::snapshot() const {
  std::lock_guard lock(mutex_);
  return robot_->snapshot();
}

uint64_t Simulator::frames_published() const {
  std::lock_guard lock(mutex_);
  return frame_seq_;
}

void Simulator::capture() {
  std::lock_guard lock(mutex_);
  try {
    capture_locked();
  } catch (const std::exception& e) {
    logger().error("rendering a frame failed: {}", e.what());
  }
}

void Simulator::scan() {
  std::lock_guard lock(mutex_);
  try {
    scan_locked();
  } catch (const std::exception& e) {
    logger().error("a laser scan failed: {}", e.what());
  }
}

void Simulator::publish_states() {
  std::lock_guard lock(mutex_);
  const RobotSnapshot s = robot_->snapshot();
  publish_ptz_state_locked(s);
  publish_base_state_locked(s);
}

void Simulator::capture_locked() {
  if (camera_frames_ >= 0 && frame_seq_ >= static_cast<uint64_t>(camera_frames_)) return;
  const RobotSnapshot s = robot_->snapshot();
  const uint64_t seq = ++frame_seq_;
  // Noise follows the state, not the frame count: every frame between two motions is the same.
  const cv::Mat frame = robot_->render(s, mix(noise_seed_, 1, motions_));

  std_msgs::msg::Header header;
  header.stamp = to_stamp(s.time);
  header.frame_id = camera_frame_;

  auto info = std::make_unique<lookout_msgs::msg::CameraFrameInfo>();
  info->header = header;
  info->frame_seq = seq;
  info->ptz = ptz_state_locked(s);
  const Pose2D reported = reported_pose_locked(s);
  info->base_pose.x = reported.x;
  info->base_pose.y = reported.y;
  info->base_pose.theta = reported.theta;
  info->camera_height = robot_->world().camera.mount_height;

  auto cam =
      std::make_unique<sensor_msgs::msg::CameraInfo>(camera_info(robot_->camera(), s.ptz.zoom));
  cam->header = header;

  auto image = std::make_unique<sensor_msgs::msg::Image>();
  image->header = header;
  image->is_bigendian = 0;
  // Rendered BGR, given as a camera of this encoding would (for the vision's conversions).
  static const std::map<std::string, int> kConversions = {{"rgb8", cv::COLOR_BGR2RGB},
                                                          {"mono8", cv::COLOR_BGR2GRAY},
                                                          {"bgra8", cv::COLOR_BGR2BGRA},
                                                          {"rgba8", cv::COLOR_BGR2RGBA}};
  cv::Mat pixels = frame;
  if (const auto c = kConversions.find(image_encoding_); c != kConversions.end()) {
    cv::cvtColor(frame, pixels, c->second);
  }
  drivers::fill_image(pixels, image_encoding_, *image);

  // The info goes first: a consumer that gets the image can already pair it by stamp.
  frame_info_pub_->publish(std::move(info));
  camera_info_pub_->publish(std::move(cam));
  image_pub_->publish(std::move(image));
}

void Simulator::scan_locked() {
  const RobotSnapshot s = robot_->snapshot();
  const LaserScanner& laser = robot_->laser();
  auto msg = std::make_unique<sensor_msgs::msg::LaserScan>();
  msg->header.stamp = to_stamp(s.time);
  msg->header.frame_id = laser_frame_;
  msg->angle_min = static_cast<float>(laser.angle_min());
  msg->angle_increment = static_cast<float>(laser.angle_increment());
  msg->angle_max =
      static_cast<float>(laser.angle_min() + (laser.options().beams - 1) * laser.angle_increment());
  msg->range_min = static_cast<float>(laser.options().range_min);
  msg->range_max = static_cast<float>(laser.options().range_max);
  msg->ranges = robot_->scan(s, mix(noise_seed_, 2, drives_));
  scan_pub_->publish(std::move(msg));
}

lookout_msgs::msg::PtzState Simulator::ptz_state_locked(const RobotSnapshot& s) const {
  const CameraDescription head = camera_description(robot_->world().camera, robot_->world().ptz);
  lookout_msgs::msg::PtzState m;
  m.header.stamp = to_stamp(s.time);
  m.header.frame_id = base_frame_;
  m.command_id = s.ptz_command_id;
  m.pan = s.ptz.pan;
  m.tilt = s.ptz.tilt;
  m.zoom = s.ptz.zoom;
  m.settled = s.ptz_settled;
  m.horizontal_fov = s.horizontal_fov;
  m.vertical_fov = s.vertical_fov;
  m.error = ptz_error_;
  m.pan_min = head.pan_min_rad();
  m.pan_max = head.pan_max_rad();
  m.tilt_min = head.tilt_min_rad();
  m.tilt_max = head.tilt_max_rad();
  m.zoom_min = head.zoom_min;
  m.zoom_max = head.zoom_max;
  return m;
}

void Simulator::publish_ptz_state_locked(const RobotSnapshot& s) {
  ptz_state_pub_->publish(ptz_state_locked(s));
}

void Simulator::draw_pose_error_locked() {
  std::mt19937_64 random(mix(noise_seed_, 3, ++arrivals_));
  std::normal_distribution<double> normal;
  pose_error_ = {pose_error_xy_ * normal(random), pose_error_xy_ * normal(random),
                 pose_error_theta_ * normal(random)};
}

Pose2D Simulator::reported_pose_locked(const RobotSnapshot& s) const {
  return {s.base.x + pose_error_.x, s.base.y + pose_error_.y,
          std::remainder(s.base.theta + pose_error_.theta, 2 * std::numbers::pi)};
}

void Simulator::publish_base_state_locked(const RobotSnapshot& s) {
  lookout_msgs::msg::BaseState m;
  m.header.stamp = to_stamp(s.time);
  m.header.frame_id = map_frame_;
  m.goal_id = goal_id_;
  m.status = base_status_;
  const Pose2D reported = reported_pose_locked(s);
  m.pose.x = reported.x;
  m.pose.y = reported.y;
  m.pose.theta = reported.theta;
  m.node_id = s.node;
  m.distance_travelled = s.distance_travelled;
  m.robot_time = s.time;
  if (base_status_ == lookout_msgs::msg::BaseState::FAILED) {
    m.error = base_error_;
  } else if (drive_) {
    m.error = drive_->waiting;  // while it waits for another robot (no status of its own)
  }
  base_state_pub_->publish(std::move(m));
}

void Simulator::report_ptz_error_locked(uint32_t command_id, const std::string& what) {
  logger().warn("PTZ command {} rejected: {}", command_id, what);
  std_msgs::msg::String m;
  m.data = "PTZ command " + std::to_string(command_id) + " rejected: " + what;
  ptz_error_pub_->publish(std::move(m));
}

void Simulator::on_ptz_command(const lookout_msgs::msg::PtzCommand& c) {
  std::lock_guard lock(mutex_);
  try {
    const RobotSnapshot before = robot_->snapshot();
    const PtzOutcome out = robot_->command_ptz({c.pan, c.tilt, c.zoom}, c.command_id);
    if (!out.accepted) {
      report_ptz_error_locked(c.command_id, out.error);
      ptz_error_ = "PTZ command " + std::to_string(c.command_id) + " rejected: " + out.error;
      publish_ptz_state_locked(before);  // where the head still is
      return;
    }
    ptz_error_.clear();
    ++motions_;
    if (out.duration > 0) {
      RobotSnapshot moving = before;
      moving.ptz_command_id = c.command_id;
      moving.ptz_settled = false;
      publish_ptz_state_locked(moving);
    }
    const RobotSnapshot after = robot_->snapshot();
    publish_ptz_state_locked(after);
    logger().debug("PTZ command {}: pan {:.4f} tilt {:.4f} zoom {:.2f}, settled after {:.3f} s",
                   c.command_id, c.pan, c.tilt, c.zoom, out.duration);
    if (frame_on_motion_) capture_locked();
  } catch (const std::exception& e) {
    logger().error("PTZ command {} failed: {}", c.command_id, e.what());
  }
}

std::optional<int> Simulator::goal_node_locked(const lookout_msgs::msg::NavGoal& g,
                                               std::string& error) {
  if (g.node_id >= 0) return g.node_id;
  if (!std::isfinite(g.pose.x) || !std::isfinite(g.pose.y)) {
    error = "the goal pose is not finite";
    return std::nullopt;
  }
  // The simulated base drives along graph edges only: a pose goal must be at a node. The goal is
  // where the robot believes it should be, so it ends where its localization's error puts it.
  const Eigen::Vector2d goal(g.pose.x - pose_error_.x, g.pose.y - pose_error_.y);
  const NavNode* best = nullptr;
  double best_d = std::numeric_limits<double>::infinity();
  for (const auto& n : robot_->world().graph.nodes) {
    const double d = (n.position - goal).norm();
    if (d < best_d) {
      best_d = d;
      best = &n;
    }
  }
  if (!best || best_d > pose_goal_tolerance_) {
    error = "pose (" + std::to_string(g.pose.x) + ", " + std::to_string(g.pose.y) +
            ") is not within " + std::to_string(pose_goal_tolerance_) +
            " m of a navigation graph node (the simulated base drives along graph edges only)";
    return std::nullopt;
  }
  return best->id;
}

void Simulator::on_goal(const lookout_msgs::msg::NavGoal& g) {
  std::lock_guard lock(mutex_);
  try {
    const RobotSnapshot before = robot_->snapshot();
    std::string error;
    std::optional<int> node = goal_node_locked(g, error);
    if (node && blocked_nodes_.count(*node)) {
      error = "node " + std::to_string(*node) + " cannot be reached (blocked_nodes)";
      node.reset();
    }
    GoalOutcome out;
    if (node && reservations_) {
      // Node by node: the route now, each edge once its next node is free (step_drive_locked).
      robot_->stop();
      out = robot_->set_goal(*node);
    } else if (node) {
      out = robot_->drive_to(*node);
      // A pose goal's heading: the base turns in place once there.
      if (out.accepted && g.node_id < 0) robot_->face(g.pose.theta - pose_error_.theta);
    }
    if (node) error = out.error;
    if (!node || !out.accepted) {
      drive_.reset();
      return fail_goal_locked(g.goal_id, error);
    }
    goal_id_ = g.goal_id;
    if (out.duration > 0) {
      base_status_ = BaseState::MOVING;
      publish_base_state_locked(before);
    }
    if (reservations_) {
      drive_ = Drive{g.goal_id, *node, std::nullopt, before, wall_seconds(), wall_seconds(), ""};
      if (g.node_id < 0) drive_->heading = g.pose.theta - pose_error_.theta;
      return step_drive_locked();
    }
    arrive_locked(g.goal_id, *node, out.length, out.duration);
  } catch (const std::exception& e) {
    logger().error("base goal {} failed: {}", g.goal_id, e.what());
  }
}

void Simulator::fail_goal_locked(uint32_t goal_id, const std::string& error) {
  goal_id_ = goal_id;
  logger().warn("base goal {} rejected: {}", goal_id, error);
  base_status_ = BaseState::FAILED;
  base_error_ = "goal " + std::to_string(goal_id) + " rejected: " + error;
  publish_base_state_locked(robot_->snapshot());
}

void Simulator::arrive_locked(uint32_t goal_id, int node, double length, double duration) {
  base_status_ = BaseState::ARRIVED;
  ++motions_;
  ++drives_;
  if (duration > 0) draw_pose_error_locked();
  publish_base_state_locked(robot_->snapshot());
  logger().debug("base goal {}: node {}, {:.3f} m in {:.3f} s", goal_id, node, length, duration);
  if (frame_on_motion_) {
    scan_locked();
    capture_locked();
  }
}

std::string Simulator::waiting() const {
  std::lock_guard lock(mutex_);
  return drive_ ? drive_->waiting : "";
}

void Simulator::on_reservation(const lookout_msgs::msg::NodeReservation& r) {
  std::lock_guard lock(mutex_);
  const std::vector<int> nodes(r.nodes.begin(), r.nodes.end());
  const std::string why = reservations_->hear(r.robot, nodes, wall_seconds(), [&](int n) {
    return robot_->world().graph.find(n) != nullptr;
  });
  if (!why.empty() && ignored_reservations_.insert(why).second) {
    logger().warn("ignored a reservation on /fleet/reservations: {}", why);
  }
}

void Simulator::publish_reservation_locked(bool periodic) {
  std::vector<int32_t> nodes{robot_->base().current_node()};
  if (const auto next = robot_->base().next_node()) nodes.push_back(*next);
  const double now = wall_seconds();
  if (nodes == reserved_ && (!periodic || now - reserved_at_ < reservations_->options().period))
    return;
  const bool new_want = nodes.size() > 1 && (reserved_.size() < 2 || reserved_[1] != nodes[1]);
  if (drive_ && new_want) drive_->want_since = now;
  reserved_ = nodes;
  reserved_at_ = now;
  lookout_msgs::msg::NodeReservation m;
  m.header.stamp = to_stamp(robot_->time());
  m.header.frame_id = map_frame_;
  m.robot = reservations_->self();
  m.nodes = nodes;
  reservation_pub_->publish(std::move(m));
}

void Simulator::step_drive_locked() {
  if (!drive_) return;
  const double now = wall_seconds();
  const double waited = now - drive_->last_step;
  drive_->last_step = now;
  while (const auto next = robot_->base().next_node()) {
    const int stands = robot_->base().current_node();
    publish_reservation_locked(false);
    if (!reservations_->any_live(now)) {
      robot_->drive_to_next_node();  // alone in the world: the whole route at once, as before
      ++motions_;
      ++drives_;
      continue;
    }
    const auto d = reservations_->decide(stands, *next, now);
    using Kind = NodeReservations::Decision::Kind;
    if (d.kind == Kind::kGo) {
      if (now - drive_->want_since < reservations_->options().settle) return;
      if (!drive_->waiting.empty()) {
        logger().info("node {} is free: driving on", *next);
        drive_->waiting.clear();
      }
      robot_->drive_to_next_node();
      ++motions_;
      ++drives_;
      publish_reservation_locked(false);
      if (robot_->base().moving()) return;  // one edge per step while other robots are about
      break;
    }
    if (d.kind == Kind::kBackOff) {
      logger().warn(
          "deadlock at node {}: robots wait for each other's nodes in a ring (this one for node "
          "{}, held by robot '{}'); this robot, the largest name of the ring, routes around it",
          stands, *next, d.holder);
      robot_->stop();
      const GoalOutcome around = robot_->set_goal(drive_->node, {*next});
      // No way around: the node it wants is its goal, or every path passes it. Then it steps
      // aside into a free neighbour, so that the other can pass, and makes for its goal again
      // from there; failing the goal would make its search manager drop the node as unreachable.
      if (!around.accepted || robot_->base().next_node() == next) {
        robot_->stop();
        if (const auto aside = drive_->steps_aside < kMaxStepsAside
                                   ? free_neighbour_locked(stands, *next, drive_->node, now)
                                   : std::nullopt) {
          logger().warn(
              "node {} is held by robot '{}' in a ring with no way around it: stepping "
              "aside to node {}, then on to node {}",
              *next, d.holder, *aside, drive_->node);
          robot_->set_goal(*aside);
          drive_->aside = true;
          drive_->left = stands;
          ++drive_->steps_aside;
          continue;
        }
        const uint32_t id = drive_->goal_id;
        drive_.reset();
        fail_goal_locked(id, "node " + std::to_string(*next) + " is held by robot '" + d.holder +
                                 "', which waits in a ring with this robot, and there is no "
                                 "way around it");
        publish_reservation_locked(false);
        return;
      }
      continue;
    }
    const std::string why =
        "waiting at node " + std::to_string(stands) + ": node " + std::to_string(*next) +
        (d.holder_stands ? " is held by robot '" : " is wanted first by robot '") + d.holder + "'";
    // Modeled time passes while it waits, as much as the wall clock's.
    robot_->hold(waited);
    if (drive_->waiting != why) {
      drive_->waiting = why;
      logger().info("{}", why);
      publish_base_state_locked(robot_->snapshot());
    }
    return;
  }
  if (drive_->aside && robot_->base().current_node() != drive_->node) {
    drive_->aside = false;
    // Around the node it left where it can: the other robot may stay there (its goal).
    GoalOutcome on = robot_->set_goal(drive_->node, {drive_->left});
    if (!on.accepted) on = robot_->set_goal(drive_->node);
    if (!on.accepted) {
      const uint32_t id = drive_->goal_id;
      drive_.reset();
      fail_goal_locked(id, on.error);
      publish_reservation_locked(false);
      return;
    }
    return step_drive_locked();
  }
  const Drive done = *std::exchange(drive_, std::nullopt);
  if (done.heading) robot_->face(*done.heading);
  arrive_locked(done.goal_id, done.node,
                robot_->base().distance_travelled() - done.before.distance_travelled,
                robot_->time() - done.before.time);
  publish_reservation_locked(false);
}

std::optional<int> Simulator::free_neighbour_locked(int stands, int wanted, int goal,
                                                    double now) const {
  // The free neighbour nearest the goal by the path that does not come back through `stands`
  // (where the other robot is about to go); any free neighbour when none has such a path.
  std::optional<int> best;
  std::size_t best_hops = SIZE_MAX;
  for (const NavEdge& e : robot_->world().graph.edges) {
    if (e.a != stands && e.b != stands) continue;
    const int n = e.a == stands ? e.b : e.a;
    if (n == wanted || n == stands) continue;
    if (reservations_->decide(stands, n, now).kind != NodeReservations::Decision::Kind::kGo)
      continue;
    const auto path = robot_->base().shortest_path(n, goal, {stands});
    const std::size_t hops = path ? path->size() : SIZE_MAX - 1;
    if (!best || hops < best_hops) {
      best = n;
      best_hops = hops;
    }
  }
  return best;
}

void Simulator::on_wait(const builtin_interfaces::msg::Duration& d) {
  std::lock_guard lock(mutex_);
  if (d.sec < 0 || d.nanosec >= 1000000000u) {
    logger().warn("ignored a sim/wait of {} s {} ns: a duration is non-negative, nanosec < 1e9",
                  d.sec, d.nanosec);
    return;
  }
  robot_->wait(to_seconds(d));
  const RobotSnapshot s = robot_->snapshot();
  publish_ptz_state_locked(s);
  publish_base_state_locked(s);
}

}  // namespace lookout::sim

LOOKOUT_REGISTER_COMPONENT(lookout::sim::Simulator, "lookout::sim::Simulator",
                           "the simulated robot (camera, PTZ, laser, base, map) on modeled time")
