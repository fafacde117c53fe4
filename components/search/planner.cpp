#include "components/search/planner.hpp"

#include <chrono>
#include <cmath>
#include <map>
#include <numbers>
#include <tuple>
#include <utility>

#include "components/runtime/registry.hpp"
#include "components/search/conversions.hpp"
#include "planning/exhaustive_planner.hpp"
#include "planning/graph_file.hpp"
#include "planning/octomap_planner.hpp"
#include "planning/rooms.hpp"

namespace lookout::search {

Planner::Planner(const runtime::NodeOptions& o) : Node(o) {
  const auto objects_file = declare_parameter<std::string>(
      "objects_file", "", {"objects file: the objects the robot knows (docs/objects_format.md)"});
  const auto map_file = declare_parameter<std::string>(
      "map_file", "", {"ROS map_server map.yaml; empty: the map from /map"});
  const auto graph_file = declare_parameter<std::string>(
      "graph_file", "",
      {"navigation graph file (docs/world_format.md; lookout graph writes one); empty: /nav_graph "
       "or, with build_graph_from_map, one built from the map"});
  build_graph_ = declare_parameter<bool>(
      "build_graph_from_map", false,
      {"without graph_file: build the navigation graph from the map (planning/graph_from_map) "
       "instead of waiting for /nav_graph"});
  graph_options_.spacing = declare_parameter<double>(
      "graph_spacing", graph_options_.spacing, {"built graph: metres between nodes", 0.05, 10.0});
  graph_options_.robot_radius =
      declare_parameter<double>("robot_radius", graph_options_.robot_radius,
                                {"built graph: clearance of nodes and edges, m", 0.0, 2.0});
  graph_options_.door_width = declare_parameter<double>(
      "door_width", graph_options_.door_width,
      {"built graph: passages narrower than this between rooms get a door node, m", 0.1, 10.0});
  options_.cell_size =
      declare_parameter<double>("cell_size", options_.cell_size, {"grid cell, m", 0.05, 5.0});
  options_.pan_directions = declare_parameter<int>("pan_directions", options_.pan_directions,
                                                   {"candidate pan directions per node", 1, 360});
  options_.views_per_pair = declare_parameter<int>("views_per_pair", options_.views_per_pair,
                                                   {"views that must see each pair", 1, 10});
  options_.second_pass = declare_parameter<bool>(
      "second_pass", options_.second_pass,
      {"views_per_pair > 1: search a cover of every pair once first, then the other views for the "
       "objects not found (they may return to a node)"});
  options_.detection_vote_cells = declare_parameter<double>(
      "detection_vote_cells", options_.detection_vote_cells,
      {"vote cells the object's smaller side must span to be detected (paper: 1)", 1.0, 16.0});
  options_.cover_free_cells = declare_parameter<bool>(
      "cover_free_cells", options_.cover_free_cells,
      {"grid planner: also cover free cells, not only occupied ones (objects on open floor)"});
  options_.tilt_at_final_zoom = declare_parameter<bool>(
      "tilt_at_final_zoom", options_.tilt_at_final_zoom,
      {"octomap planner: a location counts only if the head's tilt range holds it in the frame "
       "at its final zoom"});
  default_planner_ = declare_parameter<std::string>(
      "planner", "grid",
      {"grid (paper 2.1), octomap (3D-aware) or exhaustive (every node, direction, object)",
       {"grid", "octomap", "exhaustive"}});
  const auto octomap_file = declare_parameter<std::string>(
      "octomap", "", {"OctoMap (.bt/.ot) for the octomap planner; empty: from /octomap_binary"});
  if (objects_file.empty()) reject_parameter("objects_file", "is required");
  try {
    options_.validate();
    planning::validate(graph_options_);
  } catch (const std::invalid_argument& e) {
    throw runtime::ParameterError(o.where.str() + ": component '" + name() + "': " + e.what());
  }
  if (!graph_file.empty()) build_graph_ = false;
  own_graph_ = !graph_file.empty() || build_graph_;
  // A graph of its own is published for the base driver (the Nav2 bridge turns node goals into
  // poses with it) and the report, as a robot's graph on /nav_graph would be.
  if (own_graph_)
    graph_pub_ = create_publisher<lookout_msgs::msg::NavGraph>("nav_graph", "latched");
  catalogue_ = vision::load_objects_file(objects_file);
  // Files fail at start: a bad map or OctoMap file stops the launch with its error.
  if (!map_file.empty()) {
    const nav_msgs::msg::OccupancyGrid map = load_map_file(map_file);
    problem_.grid = to_planning_grid(map, options_.cell_size);
    if (build_graph_) build_graph(map, map_file);
  }
  if (!graph_file.empty()) {
    problem_.graph = planning::load_graph_file(graph_file);
    try {
      planning::validate(problem_.graph, {});
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(graph_file + ": " + e.what());
    }
    have_graph_ = true;
    logger().info("graph from {}: {} nodes, {} edges", graph_file, problem_.graph.nodes.size(),
                  problem_.graph.edges.size());
    publish_own_graph();
  }
  if (!octomap_file.empty()) octree_ = planning::load_octomap(octomap_file);
  plan_pub_ =
      create_publisher<lookout_msgs::msg::ViewPlan>("search/plan", runtime::QosProfile::latched());
  // The last 64 changes stay for late readers: one that joins takes the whole plan and the changes
  // since; when they do not reach back to its revision (or a reader falls 64 behind) it asks.
  changes_pub_ = create_publisher<lookout_msgs::msg::ViewPlanChanges>(
      "search/plan_changes", runtime::QosProfile::latched(64));
  subscriptions_.push_back(create_subscription<lookout_msgs::msg::PlanRequest>(
      "search/plan_request", "default",
      [this](const lookout_msgs::msg::PlanRequest& r) { on_plan_request(r); }));
  auto request_sub = create_subscription<lookout_msgs::msg::SearchRequest>(
      "planner/request", "default",
      [this](const lookout_msgs::msg::SearchRequest& r) { on_request(r); });
  subscriptions_.push_back(request_sub);
  subscriptions_.push_back(create_subscription<lookout_msgs::msg::PlanUpdate>(
      "search/plan_update", "default",
      [this](const lookout_msgs::msg::PlanUpdate& u) { on_update(u); }));
  if (map_file.empty()) {
    subscriptions_.push_back(create_subscription<nav_msgs::msg::OccupancyGrid>(
        "map", runtime::QosProfile::latched(),
        [this](const nav_msgs::msg::OccupancyGrid& m) { on_map(m); }));
  }
  if (!own_graph_) {
    subscriptions_.push_back(create_subscription<lookout_msgs::msg::NavGraph>(
        "nav_graph", runtime::QosProfile::latched(),
        [this](const lookout_msgs::msg::NavGraph& g) { on_graph(g); }));
  }
  if (!octree_) {
    subscriptions_.push_back(create_subscription<octomap_msgs::msg::Octomap>(
        "octomap_binary", runtime::QosProfile::latched(),
        [this](const octomap_msgs::msg::Octomap& m) { on_octomap(m); }));
  }
  subscriptions_.push_back(create_subscription<sensor_msgs::msg::CameraInfo>(
      "camera/camera_info", "sensor_data",
      [this](const sensor_msgs::msg::CameraInfo& c) { on_camera_info(c); }));
  subscriptions_.push_back(create_subscription<lookout_msgs::msg::CameraFrameInfo>(
      "camera/frame_info", "default",
      [this](const lookout_msgs::msg::CameraFrameInfo& f) { on_frame_info(f); }));
  subscriptions_.push_back(create_subscription<lookout_msgs::msg::BaseState>(
      "base/state", "default", [this](const lookout_msgs::msg::BaseState& s) {
        std::lock_guard lock(mutex_);
        if (own_graph_) {
          // The base's node ids are of its own graph: the robot is at this graph's node nearest
          // its pose.
          robot_pose_ = Eigen::Vector2d(s.pose.x, s.pose.y);
          locate_robot();
        } else {
          if (s.node_id < 0) return;
          robot_node_ = s.node_id;
        }
        if (waiting_) retry_waiting();
      }));
  logger().info(
      "{} known objects; map from {}, graph from {}, OctoMap from {}; waiting for requests on "
      "'{}'",
      catalogue_.size(), map_file.empty() ? "/map" : map_file,
      !graph_file.empty() ? graph_file
      : build_graph_      ? "the map (built)"
                          : "/nav_graph",
      octomap_file.empty() ? "/octomap_binary" : octomap_file, request_sub->topic_name());
}

void Planner::build_graph(const nav_msgs::msg::OccupancyGrid& map, const std::string& from) {
  const planning::MapGraph built = planning::graph_from_map(to_native_grid(map), graph_options_);
  const planning::GraphIndex index(built.graph);
  const std::size_t rooms = planning::split_rooms(index).rooms.size();
  problem_.graph = built.graph;
  have_graph_ = true;
  publish_own_graph();
  logger().info(
      "graph built from {}: {} nodes ({} doors), {} edges, {} rooms (spacing {:.2f} m, robot "
      "radius {:.2f} m, door width {:.2f} m)",
      from, built.graph.nodes.size(), built.doors, built.graph.edges.size(), rooms,
      graph_options_.spacing, graph_options_.robot_radius, graph_options_.door_width);
  locate_robot();
}

void Planner::publish_own_graph() {
  const planning::GraphIndex index(problem_.graph);
  planning::RoomSegmentation rooms;
  try {
    rooms = planning::split_rooms(index);
  } catch (const std::invalid_argument&) {
    rooms.room_of_node.assign(index.size(), -1);  // every node a door: no rooms
  }
  lookout_msgs::msg::NavGraph g;
  g.header.frame_id = "map";
  for (std::size_t i = 0; i < index.size(); ++i) {
    const planning::NavigationNode& n = index.node(i);
    lookout_msgs::msg::NavNode m;
    m.id = n.id;
    m.x = n.x;
    m.y = n.y;
    m.is_door = n.is_door;
    m.room_id = rooms.room_of_node[i];
    g.nodes.push_back(m);
  }
  for (const auto& e : problem_.graph.edges) {
    lookout_msgs::msg::NavEdge m;
    m.source = e.from;
    m.target = e.to;
    g.edges.push_back(m);
  }
  graph_pub_->publish(g);
}

void Planner::locate_robot() {
  if (!have_graph_ || !robot_pose_) return;
  const planning::GraphIndex index(problem_.graph);
  robot_node_ = index.node(index.nearest_node(*robot_pose_, true)).id;
}

std::string Planner::missing_for(const std::string& planner_name) const {
  std::vector<std::string> missing;
  if (!problem_.grid) missing.push_back("/map");
  if (!have_graph_) missing.push_back(build_graph_ ? "the graph (built from /map)" : "/nav_graph");
  if (!have_camera_) missing.push_back("the camera (camera_info and frame_info)");
  if (robot_node_ < 0) missing.push_back("the robot's node (base/state)");
  const std::string which = planner_name.empty() ? default_planner_ : planner_name;
  if (which == "octomap" && !octree_) missing.push_back("/octomap_binary");
  std::string out;
  for (const auto& m : missing) out += (out.empty() ? "" : ", ") + m;
  return out;
}

void Planner::retry_waiting() {
  if (waiting_ && missing_for(waiting_->planner).empty()) {
    handle_request(*std::exchange(waiting_, std::nullopt));
  }
}

const planning::ViewPlanner& Planner::planner(const std::string& which_or_empty) {
  const std::string which = which_or_empty.empty() ? default_planner_ : which_or_empty;
  if (auto it = planners_.find(which); it != planners_.end()) return *it->second;
  std::unique_ptr<planning::ViewPlanner> made;
  if (which == "octomap") {
    if (!octree_) throw std::invalid_argument("the octomap planner has no OctoMap yet");
    made = std::make_unique<planning::OctoMapViewPlanner>(octree_, options_);
  } else if (which == "exhaustive") {
    made = std::make_unique<planning::ExhaustiveViewPlanner>(options_);
  } else if (which == "grid") {
    made = std::make_unique<planning::GridViewPlanner>(options_);
  } else {
    throw std::invalid_argument("unknown planner '" + which + "' (grid, octomap or exhaustive)");
  }
  return *planners_.emplace(which, std::move(made)).first->second;
}

void Planner::on_octomap(const octomap_msgs::msg::Octomap& m) {
  std::lock_guard lock(mutex_);
  if (octree_) return;  // the planners hold the first; a later map would need a replan
  try {
    octree_ = to_octree(m);
  } catch (const std::exception& e) {
    logger().error("{}; waiting for another OctoMap", e.what());
    return;
  }
  logger().info("OctoMap from /octomap_binary: {} nodes of {:.2f} m", octree_->size(),
                octree_->getResolution());
  retry_waiting();
}

void Planner::on_camera_info(const sensor_msgs::msg::CameraInfo& c) {
  std::lock_guard lock(mutex_);
  if (have_camera_) return;
  camera_info_ = c;
  describe_camera();
}

void Planner::on_frame_info(const lookout_msgs::msg::CameraFrameInfo& f) {
  std::lock_guard lock(mutex_);
  if (have_camera_) return;
  frame_info_ = f;
  describe_camera();
}

void Planner::describe_camera() {
  // The camera info and the frame info of one frame share its stamp.
  if (!camera_info_ || !frame_info_ ||
      camera_info_->header.stamp.sec != frame_info_->header.stamp.sec ||
      camera_info_->header.stamp.nanosec != frame_info_->header.stamp.nanosec) {
    return;
  }
  // A camera driver that has no head state yet sends a fixed camera (one zoom, no pan or tilt):
  // no plan for the head, so wait for a frame taken with the head's state.
  if (const auto& h = frame_info_->ptz;
      h.zoom_min == h.zoom_max && h.pan_min == h.pan_max && h.tilt_min == h.tilt_max) {
    frame_info_.reset();
    return;
  }
  try {
    planning::PlannerOptions with = with_camera(options_, *camera_info_, *frame_info_);
    with.validate();
    options_ = with;
  } catch (const std::invalid_argument& e) {
    logger().error("{}; waiting for another frame", e.what());
    camera_info_.reset();
    frame_info_.reset();
    return;
  }
  have_camera_ = true;
  constexpr double deg = 180.0 / std::numbers::pi;
  logger().info(
      "camera: {}x{}, {:.1f} deg wide at {:.0f}x, {:.2f} m high, zoom {:.0f}x to {:.0f}x, "
      "tilt {:.0f} to {:.0f} deg",
      options_.image_width, options_.image_height, options_.horizontal_fov * deg, options_.zoom_min,
      options_.camera_height, options_.zoom_min, options_.zoom_max, options_.tilt_min * deg,
      options_.tilt_max * deg);
  retry_waiting();
}

void Planner::on_map(const nav_msgs::msg::OccupancyGrid& m) {
  std::lock_guard lock(mutex_);
  try {
    problem_.grid = to_planning_grid(m, options_.cell_size);
  } catch (const std::invalid_argument& e) {
    logger().error("{}; waiting for another map", e.what());
    return;
  }
  logger().info("map from /map: {} x {} cells of {:.2f} m", problem_.grid->width(),
                problem_.grid->height(), options_.cell_size);
  if (build_graph_ && !have_graph_) {
    try {
      build_graph(m, "/map");
    } catch (const std::invalid_argument& e) {
      logger().error("no graph from /map: {}; waiting for another map", e.what());
      return;
    }
  }
  retry_waiting();
}

void Planner::on_graph(const lookout_msgs::msg::NavGraph& g) {
  std::lock_guard lock(mutex_);
  planning::NavigationGraph graph = to_planning_graph(g);
  try {
    planning::validate(graph, {});
  } catch (const std::invalid_argument& e) {
    logger().error("/nav_graph: {}; waiting for another graph", e.what());
    return;
  }
  problem_.graph = std::move(graph);
  have_graph_ = true;
  logger().info("graph from /nav_graph: {} nodes, {} edges", problem_.graph.nodes.size(),
                problem_.graph.edges.size());
  retry_waiting();
}

void Planner::on_request(const lookout_msgs::msg::SearchRequest& request) {
  std::lock_guard lock(mutex_);
  handle_request(request);
}

void Planner::handle_request(const lookout_msgs::msg::SearchRequest& request) {
  if (have_plan_ && request.request_id == request_id_) {
    publish_plan("repeated request");  // a manager that missed the plan asks again
    return;
  }
  if (const std::string missing = missing_for(request.planner); !missing.empty()) {
    if (!waiting_) logger().info("request {} waits for {}", request.request_id, missing);
    waiting_ = request;
    return;
  }
  have_plan_ = false;
  try {
    objects_.clear();
    for (const auto& k : select_objects(catalogue_, request.objects)) objects_.push_back(k.name);
    planner_ = &planner(request.planner);
    // The rooms by their nodes: a repair re-plans without unreachable nodes, and the rooms of
    // the graph left may be numbered differently.
    room_nodes_.clear();
    const planning::GraphIndex graph(problem_.graph);
    const planning::RoomSegmentation rooms = planning::split_rooms(graph);
    planning::PlanningProblem asked;
    asked.rooms.assign(request.rooms.begin(), request.rooms.end());
    const std::vector<bool> searched = planning::rooms_to_search(rooms, asked);
    for (std::size_t r = 0; r < rooms.rooms.size(); ++r) {
      if (!request.rooms.empty() && searched[r]) {
        for (std::size_t n : rooms.rooms[r].nodes) room_nodes_.insert(graph.node(n).id);
      }
    }
  } catch (const std::exception& e) {
    publish_error(request.request_id, e.what());
    return;
  }
  request_id_ = request.request_id;
  excluded_nodes_.clear();
  pairs_at_excluded_.clear();
  done_views_.clear();
  searched_.clear();
  revision_ = 0;
  views_.clear();
  position_.clear();
  plan_ids_.clear();
  next_view_id_ = 0;
  replan(robot_node_);
}

void Planner::replan(int start) {
  planning::PlanningProblem p;
  p.map = problem_.map;
  p.grid = problem_.grid;
  for (const auto& n : problem_.graph.nodes) {
    if (!excluded_nodes_.count(n.id)) p.graph.nodes.push_back(n);
  }
  for (const auto& e : problem_.graph.edges) {
    if (!excluded_nodes_.count(e.from) && !excluded_nodes_.count(e.to)) p.graph.edges.push_back(e);
  }
  for (const auto& k : select_objects(catalogue_, objects_)) {
    planning::ObjectModel m;
    m.name = k.name;
    m.width = k.width_m;
    m.height = k.height_m;
    m.unique = k.unique;
    p.objects.push_back(m);
  }
  if (start >= 0 && !excluded_nodes_.count(start)) p.start_node = start;
  // A repair plans only from the nodes the robot can still reach: a node cut off behind an
  // unreachable one would get views it can never drive to.
  if (p.start_node && !excluded_nodes_.empty()) {
    const planning::GraphIndex graph(p.graph);
    if (graph.contains(*p.start_node)) {
      const std::vector<double> d = graph.path_distances(graph.index_of(*p.start_node));
      std::set<int> cut;
      for (std::size_t n = 0; n < graph.size(); ++n)
        if (!std::isfinite(d[n])) cut.insert(graph.node(n).id);
      std::erase_if(p.graph.nodes, [&](const auto& n) { return cut.count(n.id) > 0; });
      std::erase_if(p.graph.edges,
                    [&](const auto& e) { return cut.count(e.from) > 0 || cut.count(e.to) > 0; });
    }
  }
  // A repair keeps what was searched: the pairs done views covered, and the finished rooms.
  std::size_t searched_pairs = 0;
  for (std::size_t o = 0; o < p.objects.size(); ++o) {
    const auto at = searched_.find(p.objects[o].name);
    if (at == searched_.end()) continue;
    for (const auto& [location, nodes] : at->second) {
      ++searched_pairs;
      for (std::size_t k = 0; k < nodes.size(); ++k)
        p.searched.push_back({static_cast<int>(o), location});
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  try {
    const std::set<int> finished = finished_nodes();
    if (!room_nodes_.empty() || !finished.empty()) {
      const planning::GraphIndex graph(p.graph);
      const planning::RoomSegmentation rooms = planning::split_rooms(graph);
      std::set<int> wanted;
      for (std::size_t n = 0; n < graph.size(); ++n) {
        if (rooms.room_of_node[n] >= 0 && room_nodes_.count(graph.node(n).id))
          wanted.insert(rooms.room_of_node[n]);
      }
      if (!room_nodes_.empty()) p.rooms.assign(wanted.begin(), wanted.end());
      for (const planning::Room& room : rooms.rooms) {
        if (std::all_of(room.nodes.begin(), room.nodes.end(),
                        [&](std::size_t n) { return finished.count(graph.node(n).id) > 0; }))
          p.finished_rooms.push_back(room.id);
      }
    }
    if (!room_nodes_.empty() && p.rooms.empty()) {
      // Every node of the requested rooms cut off: nothing is left to plan there.
      std::vector<std::string> names;
      for (const auto& m : p.objects) names.push_back(m.name);
      plan_ = planning::ViewPlan(std::move(names), {});
    } else {
      plan_ = planner_->plan(p);
    }
  } catch (const std::exception& e) {
    publish_error(request_id_, e.what());
    return;
  }
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  have_plan_ = true;
  number_views();
  logger().info("{} planner: {} views at {} nodes for {} objects in {:.1f} ms ({} pairs uncovered)",
                planner_->name(), plan_.active_view_count(), plan_.node_order().size(),
                p.objects.size(), ms, plan_.uncovered.size());
  if (searched_pairs > 0 || !p.finished_rooms.empty())
    logger().info("repair kept what was searched: {} pairs left out, {} rooms finished",
                  searched_pairs, p.finished_rooms.size());
  // Why the robot goes back into a finished room: objects no room still to search can hold.
  std::map<int, std::set<std::string>> again;
  for (std::size_t v : plan_.active_views()) {
    const auto& view = plan_.views()[v];
    if (std::find(p.finished_rooms.begin(), p.finished_rooms.end(), view.room) ==
        p.finished_rooms.end())
      continue;
    for (int o : view.objects)
      again[view.room].insert(plan_.object_names()[static_cast<std::size_t>(o)]);
  }
  for (const auto& [room, names] : again) {
    std::string list;
    for (const auto& name : names) list += (list.empty() ? "" : ", ") + name;
    logger().info("room {} was finished and is searched again: no room still to search can hold {}",
                  room, list);
  }
  publish_plan(revision_ == 0 ? "new request" : "repaired");
}

void Planner::publish_error(uint32_t request_id, const std::string& error) {
  logger().warn("request {} cannot be planned: {}", request_id, error);
  auto msg = std::make_unique<lookout_msgs::msg::ViewPlan>();
  msg->header.frame_id = "map";
  msg->request_id = request_id;
  msg->revision = revision_;
  msg->planner = planner_ ? planner_->name() : default_planner_;
  msg->error = error;
  plan_pub_->publish(std::move(msg));
}

void Planner::on_update(const lookout_msgs::msg::PlanUpdate& update) {
  std::lock_guard lock(mutex_);
  if (!have_plan_ || update.request_id != request_id_) return;
  using PV = lookout_msgs::msg::PlannedView;
  auto changes = std::make_unique<lookout_msgs::msg::ViewPlanChanges>();
  for (const auto& name : update.found_objects) {
    const auto it = std::find(objects_.begin(), objects_.end(), name);
    if (it == objects_.end()) continue;
    const auto known = select_objects(catalogue_, {name});
    if (!known.front().unique) continue;
    objects_.erase(it);
    const auto removal = plan_.remove_object(name);
    logger().info("'{}' found: removed from {} views, {} dropped", name, removal.touched.size(),
                  removal.dropped.size());
    changes->removed_objects.push_back(name);
    // Only the views that held the object change.
    for (std::size_t v : removal.touched) {
      PV& pv = views_[position_.at(plan_ids_[v])];
      const bool drop = plan_.dropped(v) && pv.status != PV::DONE;
      pv = planned_view(v, pv.view_id, drop ? PV::DROPPED : pv.status);
      if (drop) {
        changes->dropped_views.push_back(pv.view_id);
      } else {
        changes->changed_views.push_back(pv);
      }
    }
  }
  for (uint32_t id : update.done_views) {
    const auto at = position_.find(id);
    if (at == position_.end() || views_[at->second].status == PV::DONE) continue;
    done_views_.insert(id);
    views_[at->second].status = PV::DONE;
    changes->done_views.push_back(id);
  }
  bool repair = false;
  for (int node : update.unreachable_nodes) {
    if (!excluded_nodes_.insert(node).second) continue;
    repair = true;
    for (std::size_t v : plan_.active_views()) {
      const auto& view = plan_.views()[v];
      if (view.node_id != node) continue;
      for (const auto& pair : view.pairs) {
        const auto& object = plan_.object_names()[static_cast<std::size_t>(pair.object)];
        if (std::find(objects_.begin(), objects_.end(), object) != objects_.end())
          pairs_at_excluded_[object].insert(pair.cell);
      }
    }
  }
  if (repair) {
    // A repaired plan is a whole plan of its own revision: what changed before it is in it.
    keep_searched();
    ++revision_;
    replan(update.robot_node);
    return;
  }
  if (changes->done_views.empty() && changes->dropped_views.empty() &&
      changes->changed_views.empty() && changes->removed_objects.empty())
    return;
  changes->header.frame_id = "map";
  changes->request_id = request_id_;
  changes->base_revision = revision_;
  changes->revision = ++revision_;
  logger().debug("plan revision {}: {} done, {} dropped, {} changed", revision_,
                 changes->done_views.size(), changes->dropped_views.size(),
                 changes->changed_views.size());
  changes_pub_->publish(std::move(changes));
}

void Planner::keep_searched() {
  // A pair is searched from a node once every view there at its pan that holds it is done: a
  // level view and its tilt views see one pair at different heights. A node's views at one pan
  // come one after another (assemble_plan).
  const auto& views = plan_.views();
  for (std::size_t begin = 0, end = 0; begin < views.size(); begin = end) {
    std::map<std::pair<int, std::size_t>, bool> done;  // (object, cell) -> all its views done
    for (end = begin; end < views.size() && views[end].node_id == views[begin].node_id &&
                      views[end].pan == views[begin].pan;
         ++end) {
      const bool is_done = done_views_.count(plan_ids_[end]) > 0;
      for (const auto& pair : views[end].pairs) {
        const auto [at, fresh] = done.try_emplace({pair.object, pair.cell}, is_done);
        if (!fresh) at->second = at->second && is_done;
      }
    }
    for (const auto& [pair, all_done] : done) {
      if (!all_done) continue;
      auto& locations = searched_[plan_.object_names()[static_cast<std::size_t>(pair.first)]];
      for (std::size_t l : plan_.locations_of(pair.second))
        locations[l].insert(views[begin].node_id);
    }
  }
}

std::set<int> Planner::finished_nodes() const {
  using PV = lookout_msgs::msg::PlannedView;
  if (done_views_.empty()) return {};
  // Rooms of the whole graph, so that a room whose unreachable node still had views to search is
  // not finished.
  const planning::GraphIndex graph(problem_.graph);
  const planning::RoomSegmentation rooms = planning::split_rooms(graph);
  std::vector<bool> searched(rooms.rooms.size(), false), open(rooms.rooms.size(), false);
  for (const PV& v : views_) {
    if (!graph.contains(v.node_id)) continue;
    const int r = rooms.room_of_node[graph.index_of(v.node_id)];
    if (r < 0) continue;
    if (v.status == PV::DONE) searched[static_cast<std::size_t>(r)] = true;
    if (v.status == PV::PENDING) open[static_cast<std::size_t>(r)] = true;
  }
  std::set<int> out;
  for (const planning::Room& room : rooms.rooms) {
    const auto r = static_cast<std::size_t>(room.id);
    if (!searched[r] || open[r]) continue;
    for (std::size_t n : room.nodes) out.insert(graph.node(n).id);
  }
  return out;
}

void Planner::on_plan_request(const lookout_msgs::msg::PlanRequest& request) {
  std::lock_guard lock(mutex_);
  // Readers that missed changes since the last whole plan get it once per revision.
  if (!have_plan_ || request.request_id != request_id_ || revision_ == whole_revision_) return;
  publish_plan("asked at revision " + std::to_string(request.revision));
}

lookout_msgs::msg::PlannedView Planner::planned_view(std::size_t v, uint32_t id,
                                                     uint8_t status) const {
  const auto& view = plan_.views()[v];
  lookout_msgs::msg::PlannedView pv;
  pv.view_id = id;
  pv.node_id = view.node_id;
  pv.room_id = view.room;
  pv.pan = view.pan;
  pv.tilt = view.tilt;
  for (int o : view.objects)
    pv.objects.push_back(plan_.object_names()[static_cast<std::size_t>(o)]);
  pv.reach = view.reach;
  pv.covered_pairs = static_cast<uint32_t>(view.pairs.size());
  pv.status = status;
  return pv;
}

void Planner::number_views() {
  using PV = lookout_msgs::msg::PlannedView;
  // A pending view the new plan makes again (same node, pan and tilt) keeps its id.
  auto key = [](int node, double pan, double tilt) {
    return std::tuple(node, std::lround(pan * 1e6), std::lround(tilt * 1e6));
  };
  std::map<std::tuple<int, long, long>, uint32_t> pending;
  std::vector<PV> views;
  for (PV& v : views_) {
    if (v.status == PV::PENDING) {
      pending.emplace(key(v.node_id, v.pan, v.tilt), v.view_id);
      v.status = PV::DROPPED;  // unless the new plan keeps it, below
    }
  }
  std::set<uint32_t> kept;
  plan_ids_.assign(plan_.views().size(), 0);
  for (std::size_t v = 0; v < plan_.views().size(); ++v) {
    const auto& view = plan_.views()[v];
    const auto old = pending.find(key(view.node_id, view.pan, view.tilt));
    if (old != pending.end() && !plan_.dropped(v)) {
      plan_ids_[v] = old->second;
      kept.insert(old->second);
      pending.erase(old);
    } else {
      plan_ids_[v] = next_view_id_++;
    }
  }
  for (PV& v : views_) {
    if (!kept.count(v.view_id)) views.push_back(std::move(v));
  }
  for (std::size_t v = 0; v < plan_.views().size(); ++v)
    views.push_back(planned_view(v, plan_ids_[v], plan_.dropped(v) ? PV::DROPPED : PV::PENDING));
  views_ = std::move(views);
  position_.clear();
  for (std::size_t i = 0; i < views_.size(); ++i) position_[views_[i].view_id] = i;
}

void Planner::publish_plan(const std::string& why) {
  auto msg = std::make_unique<lookout_msgs::msg::ViewPlan>();
  msg->header.frame_id = "map";
  msg->request_id = request_id_;
  msg->revision = revision_;
  msg->planner = planner_->name();
  msg->horizontal_fov = options_.horizontal_fov;
  const auto& plan = plan_;
  // Every view in execution order, dropped and done ones too, so that a reader joining late sees
  // the whole plan.
  msg->views = views_;
  std::size_t pairs = plan.uncovered.size();
  for (const auto& v : plan.views()) pairs += v.pairs.size();
  msg->total_pairs = static_cast<uint32_t>(pairs);
  msg->uncovered_pairs = static_cast<uint32_t>(plan.uncovered.size());
  std::vector<uint32_t> by_object(plan.object_names().size(), 0);
  for (const auto& pair : plan.uncovered) ++by_object[static_cast<std::size_t>(pair.object)];
  for (std::size_t o = 0; o < by_object.size(); ++o)
    msg->uncovered_by_object.push_back({plan.object_names()[o], by_object[o]});
  for (const auto& [object, cells] : pairs_at_excluded_)
    msg->pairs_at_unreachable_nodes.push_back({object, static_cast<uint32_t>(cells.size())});
  logger().debug("publishing plan revision {} ({}): {} views", revision_, why, msg->views.size());
  whole_revision_ = revision_;
  plan_pub_->publish(std::move(msg));
}

}  // namespace lookout::search

LOOKOUT_REGISTER_COMPONENT(
    lookout::search::Planner, "lookout::search::Planner",
    "plans the views of a search (grid, octomap or exhaustive) and keeps the plan current")
