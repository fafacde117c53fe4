// Planner: answers a search request with a view plan (paper section 2) and keeps it current.
//
//   subscribes  planner/request       lookout_msgs/SearchRequest   default
//               search/plan_update    lookout_msgs/PlanUpdate      default
//               map, nav_graph        nav_msgs/OccupancyGrid, lookout_msgs/NavGraph (latched;
//                                     only without `world`)
//               base/state            lookout_msgs/BaseState       default (the start node,
//                                     only without `world`)
//   publishes   search/plan           lookout_msgs/ViewPlan        latched
//
// A found unique object is removed from the plan (only the views holding it are touched);
// an unreachable node is cut out of the graph and the rest of the search is re-planned from the
// robot's node, so other nodes cover what they can. Planned views carry their pan as a bearing
// in the map frame; views come in execution order (room by room, node by node). A request that
// cannot be planned (an unknown room, a bad map) gets a plan without views whose `error` says why.
//
// The map and graph come from the world file `world`, or, without one, from `/map` (resampled to
// `cell_size`: a cell is occupied when any map cell in it is) and `/nav_graph`, as a mapping robot
// publishes them; requests wait until both have come.
//
// `planner: grid` is the paper's 2D grid planner; `planner: octomap` the 3D-aware one, over the
// OctoMap file `octomap` or, when none is given, one built from the world by simulated depth
// sweeps from the navigation nodes (the room as mapped, without the objects). A request may name
// another planner; it is made when first asked for.
#pragma once

#include <map>
#include <mutex>
#include <optional>
#include <set>

#include "components/runtime/node.hpp"
#include "components/search/object_catalogue.hpp"
#include "msg/lookout_msgs.hpp"
#include "msg/nav_msgs.hpp"
#include "planning/grid_planner.hpp"
#include "planning/view_planner.hpp"

namespace lookout::search {

class PlannerComponent : public runtime::Node {
 public:
  explicit PlannerComponent(const runtime::NodeOptions& options);

 private:
  void on_request(const lookout_msgs::msg::SearchRequest& request);
  // With the mutex held.
  void handle_request(const lookout_msgs::msg::SearchRequest& request);
  void on_update(const lookout_msgs::msg::PlanUpdate& update);
  void on_map(const nav_msgs::msg::OccupancyGrid& map);
  void on_graph(const lookout_msgs::msg::NavGraph& graph);
  // Plans `objects_` in the requested rooms on the graph without the excluded nodes, from `start`.
  void replan(int start);
  void publish_plan(const std::string& why);
  // A plan without views that says why request `request_id` could not be planned.
  void publish_error(uint32_t request_id, const std::string& error);
  // The planner `name` names (empty: the launch file's), made on first use.
  const planning::ViewPlanner& planner(const std::string& name);
  bool have_map() const { return problem_.grid || !problem_.map.segments.empty(); }

  std::mutex mutex_;
  std::string world_;
  std::string default_planner_;
  std::string octomap_file_;
  double octomap_resolution_ = 0.05;
  planning::PlanningProblem problem_;  // map, full graph, every known object
  bool have_graph_ = false;
  planning::PlannerOptions options_;
  std::map<std::string, std::unique_ptr<planning::ViewPlanner>> planners_;
  const planning::ViewPlanner* planner_ = nullptr;  // of the current request
  std::vector<KnownObject> catalogue_;
  std::optional<lookout_msgs::msg::SearchRequest> waiting_;  // until the map and graph come
  std::vector<std::string> objects_;                         // still sought
  std::set<int> room_nodes_;  // the requested rooms' node ids; empty: every room
  std::set<int> excluded_nodes_;
  // (object, cell) pairs the views at excluded nodes were to cover, by object name.
  std::map<std::string, std::set<std::size_t>> pairs_at_excluded_;
  std::set<uint32_t> done_views_;  // view ids the search manager has searched
  planning::ViewPlan plan_;
  uint32_t request_id_ = 0;
  uint32_t revision_ = 0;
  uint32_t view_id_base_ = 0;
  int robot_node_ = -1;
  bool have_plan_ = false;
  std::shared_ptr<runtime::Publisher<lookout_msgs::msg::ViewPlan>> plan_pub_;
  std::vector<std::shared_ptr<runtime::Executable>> subscriptions_;
};

}  // namespace lookout::search
