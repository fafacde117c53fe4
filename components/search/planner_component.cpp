#include "components/search/planner_component.hpp"

#include <chrono>
#include <numbers>

#include "components/runtime/registry.hpp"
#include "drivers/sim/octomap_builder.hpp"
#include "drivers/sim/planning_map.hpp"
#include "drivers/sim/world.hpp"
#include "planning/exhaustive_planner.hpp"
#include "planning/octomap_planner.hpp"

namespace lookout::search {

PlannerComponent::PlannerComponent(const runtime::NodeOptions& o) : Node(o) {
  const std::string world =
      declare_parameter<std::string>("world", "", {"world file: map and graph"});
  std::string models = declare_parameter<std::string>(
      "object_models", "", {"file whose objects are the known objects (default: world)"});
  options_.cell_size =
      declare_parameter<double>("cell_size", options_.cell_size, {"grid cell, m", 0.05, 5.0});
  options_.pan_directions = declare_parameter<int>("pan_directions", options_.pan_directions,
                                                   {"candidate pan directions per node", 1, 360});
  options_.views_per_pair = declare_parameter<int>("views_per_pair", options_.views_per_pair,
                                                   {"views that must see each pair", 1, 10});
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
  const std::string which = declare_parameter<std::string>(
      "planner", "grid",
      {"grid (paper 2.1), octomap (3D-aware) or exhaustive (every node, direction, object)",
       {"grid", "octomap", "exhaustive"}});
  const std::string octomap_file = declare_parameter<std::string>(
      "octomap", "", {"OctoMap (.bt/.ot) for the octomap planner; empty: built from the world"});
  const double resolution = declare_parameter<double>("octomap_resolution", 0.05,
                                                      {"voxel size when building, m", 0.01, 1.0});
  if (world.empty()) {
    throw runtime::ParameterError(o.where.str() + ": component '" + name() +
                                  "': parameter 'world' is required");
  }
  if (models.empty()) models = world;
  const sim::World w = sim::load_world(world);
  // The camera and head of the world (tilt views must stay within what the head can do).
  options_ = sim::planner_options(w, options_);
  options_.validate();
  const auto input = sim::to_planning_input(w);
  problem_.map = input.map;
  problem_.graph = input.graph;
  problem_.start_node = w.start_node;
  catalogue_ = load_catalogue(models);
  if (which == "octomap") {
    std::shared_ptr<const octomap::OcTree> tree;
    if (!octomap_file.empty()) {
      tree = planning::load_octomap(octomap_file);
    } else {
      sim::OctoMapBuildOptions b;
      b.resolution = resolution;
      sim::OctoMapBuildStats stats;
      tree = sim::build_octomap(w, b, &stats);
      logger().info("built an OctoMap of the world: {} sweeps, {} points, {:.1f} s", stats.sweeps,
                    stats.points, stats.seconds);
    }
    planner_ = std::make_unique<planning::OctoMapViewPlanner>(tree, options_);
  } else if (which == "exhaustive") {
    planner_ = std::make_unique<planning::ExhaustiveViewPlanner>(options_);
  } else {
    planner_ = std::make_unique<planning::GridViewPlanner>(options_);
  }
  plan_pub_ =
      create_publisher<lookout_msgs::msg::ViewPlan>("search/plan", runtime::QosProfile::latched());
  request_sub_ = create_subscription<lookout_msgs::msg::SearchRequest>(
      "planner/request", "default",
      [this](const lookout_msgs::msg::SearchRequest& r) { on_request(r); });
  update_sub_ = create_subscription<lookout_msgs::msg::PlanUpdate>(
      "search/plan_update", "default",
      [this](const lookout_msgs::msg::PlanUpdate& u) { on_update(u); });
  logger().info("{} nodes, {} known objects; waiting for requests on '{}'",
                problem_.graph.nodes.size(), catalogue_.size(), request_sub_->topic_name());
}

void PlannerComponent::on_request(const lookout_msgs::msg::SearchRequest& request) {
  if (have_plan_ && request.request_id == request_id_) {
    publish_plan("repeated request");  // a manager that missed the plan asks again
    return;
  }
  try {
    objects_.clear();
    for (const auto& k : select_objects(catalogue_, request.objects)) objects_.push_back(k.name);
  } catch (const std::invalid_argument& e) {
    logger().warn("request {} rejected: {}", request.request_id, e.what());
    return;
  }
  request_id_ = request.request_id;
  excluded_nodes_.clear();
  done_views_.clear();
  revision_ = 0;
  view_id_base_ = 0;
  replan(problem_.start_node.value_or(-1));
}

void PlannerComponent::replan(int start) {
  planning::PlanningProblem p;
  p.map = problem_.map;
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
  const auto t0 = std::chrono::steady_clock::now();
  plan_ = planner_->plan(p);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  have_plan_ = true;
  logger().info("{} planner: {} views at {} nodes for {} objects in {:.1f} ms ({} pairs uncovered)",
                planner_->name(), plan_.active_view_count(), plan_.node_order().size(),
                p.objects.size(), ms, plan_.uncovered.size());
  publish_plan(revision_ == 0 ? "new request" : "repaired");
}

void PlannerComponent::on_update(const lookout_msgs::msg::PlanUpdate& update) {
  if (!have_plan_ || update.request_id != request_id_) return;
  bool changed = false;
  for (const auto& name : update.found_objects) {
    const auto it = std::find(objects_.begin(), objects_.end(), name);
    if (it == objects_.end()) continue;
    const auto known = select_objects(catalogue_, {name});
    if (!known.front().unique) continue;
    objects_.erase(it);
    const auto removal = plan_.remove_object(name);
    logger().info("'{}' found: removed from {} views, {} dropped", name, removal.touched.size(),
                  removal.dropped.size());
    changed = true;
  }
  for (uint32_t view : update.done_views) changed |= done_views_.insert(view).second;
  bool repair = false;
  for (int node : update.unreachable_nodes) repair |= excluded_nodes_.insert(node).second;
  if (repair) {
    ++revision_;
    view_id_base_ = revision_ * 100000;
    replan(update.robot_node);
    return;
  }
  if (changed) {
    ++revision_;
    publish_plan("views done or object removed");
  }
}

void PlannerComponent::publish_plan(const std::string& why) {
  auto msg = std::make_unique<lookout_msgs::msg::ViewPlan>();
  msg->header.frame_id = "map";
  msg->request_id = request_id_;
  msg->revision = revision_;
  msg->planner = planner_->name();
  const auto& plan = plan_;
  // Every view in execution order (the plan keeps a node's views together), dropped and done
  // ones too, so that a dashboard joining late sees the whole plan.
  for (std::size_t i = 0; i < plan.views().size(); ++i) {
    const auto& v = plan.views()[i];
    lookout_msgs::msg::PlannedView pv;
    pv.view_id = view_id_base_ + static_cast<uint32_t>(i);
    pv.node_id = v.node_id;
    pv.room_id = v.room;
    pv.pan = v.pan;
    pv.tilt = v.tilt;
    for (int o : v.objects) pv.objects.push_back(plan.object_names()[static_cast<std::size_t>(o)]);
    pv.covered_pairs = static_cast<uint32_t>(v.pairs.size());
    using PV = lookout_msgs::msg::PlannedView;
    // A searched view stays done even when a later find leaves it with nothing to look for.
    pv.status = done_views_.count(pv.view_id) ? PV::DONE
                : plan.dropped(i)             ? PV::DROPPED
                                              : PV::PENDING;
    msg->views.push_back(std::move(pv));
  }
  std::size_t pairs = plan.uncovered.size();
  for (const auto& v : plan.views()) pairs += v.pairs.size();
  msg->total_pairs = static_cast<uint32_t>(pairs);
  msg->uncovered_pairs = static_cast<uint32_t>(plan.uncovered.size());
  logger().debug("publishing plan revision {} ({}): {} views", revision_, why, msg->views.size());
  plan_pub_->publish(std::move(msg));
}

}  // namespace lookout::search

LOOKOUT_REGISTER_COMPONENT(lookout::search::PlannerComponent, "lookout::search::Planner",
                           "plans the views of a search (grid planner) and keeps the plan current")
