// Planner: answers a search request with a view plan (paper section 2) and keeps it current.
//
//   subscribes  planner/request       lookout_msgs/SearchRequest   default
//               search/plan_update    lookout_msgs/PlanUpdate      default
//   publishes   search/plan           lookout_msgs/ViewPlan        latched
//
// A found unique object is removed from the plan (only the views holding it are touched);
// an unreachable node is cut out of the graph and the rest of the search is re-planned from the
// robot's node, so other nodes cover what they can. Planned views carry their pan as a bearing
// in the map frame; views come in execution order (room by room, node by node).
//
// `planner: grid` is the paper's 2D grid planner; `planner: octomap` the 3D-aware one, over the
// OctoMap file `octomap` or, when none is given, one built from the world by simulated depth
// sweeps from the navigation nodes (the room as mapped, without the objects).
#pragma once

#include <set>

#include "components/runtime/node.hpp"
#include "components/search/object_catalogue.hpp"
#include "msg/lookout_msgs.hpp"
#include "planning/grid_planner.hpp"
#include "planning/view_planner.hpp"

namespace lookout::search {

class PlannerComponent : public runtime::Node {
 public:
  explicit PlannerComponent(const runtime::NodeOptions& options);

 private:
  void on_request(const lookout_msgs::msg::SearchRequest& request);
  void on_update(const lookout_msgs::msg::PlanUpdate& update);
  // Plans `objects_` on the graph without the excluded nodes, from `start`.
  void replan(int start);
  void publish_plan(const std::string& why);

  planning::PlanningProblem problem_;  // map, full graph, every known object
  planning::PlannerOptions options_;
  std::unique_ptr<planning::ViewPlanner> planner_;
  std::vector<KnownObject> catalogue_;
  std::vector<std::string> objects_;  // still sought
  std::set<int> excluded_nodes_;
  std::set<uint32_t> done_views_;  // view ids the search manager has searched
  planning::ViewPlan plan_;
  uint32_t request_id_ = 0;
  uint32_t revision_ = 0;
  uint32_t view_id_base_ = 0;
  bool have_plan_ = false;
  std::shared_ptr<runtime::Publisher<lookout_msgs::msg::ViewPlan>> plan_pub_;
  std::shared_ptr<runtime::Subscription<lookout_msgs::msg::SearchRequest>> request_sub_;
  std::shared_ptr<runtime::Subscription<lookout_msgs::msg::PlanUpdate>> update_sub_;
};

}  // namespace lookout::search
