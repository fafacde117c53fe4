// Planner: answers a search request with a view plan (paper section 2) and keeps it current.
// It learns the world as a robot does: from its stack's topics and from files a robot has.
//
//   subscribes  planner/request       lookout_msgs/SearchRequest   default
//               search/plan_update    lookout_msgs/PlanUpdate      default
//               search/plan_request   lookout_msgs/PlanRequest     default (a reader that missed
//                                                                  a change asks the whole plan)
//               map                   nav_msgs/OccupancyGrid       latched (without `map_file`)
//               nav_graph             lookout_msgs/NavGraph        latched (without `graph_file`
//                                                                  or `build_graph_from_map`)
//               octomap_binary        octomap_msgs/Octomap         latched (without `octomap`)
//               camera/camera_info    sensor_msgs/CameraInfo       sensor_data (image size, focal
//                                                                  length)
//               camera/frame_info     lookout_msgs/CameraFrameInfo default (the head's limits and
//                                                                  zoom, the camera's height)
//               base/state            lookout_msgs/BaseState       default (the start node)
//   publishes   search/plan           lookout_msgs/ViewPlan        latched: the whole plan, at
//                                                                  (re)plan time and when asked
//               search/plan_changes   lookout_msgs/ViewPlanChanges latched, the last 64: views
//                                                                  done and dropped, against a
//                                                                  revision
//
// Each done view or find is a change of one revision, sized by what it touches (a done view is
// one id), so an update never costs the plan's size; readers apply it (idl/plan_mirror.hpp).
// View ids are the planner's own and stay: a repaired plan gives a view it keeps (same node, pan
// and tilt) its old id, new views new ids; the whole plan keeps the views done or dropped before.
// A found unique object is removed from the plan (only the views holding it are touched);
// an unreachable node is cut out of the graph and the rest of the search is re-planned from the
// robot's node, so other nodes cover what they can. A repair keeps what was searched: it plans
// only the pairs no done view covered, and a room whose planned views are all done or dropped
// (finished) gets views again only for an object that no room still to search can hold. Planned
// views carry their pan as a bearing in the map frame; views come in execution order (room by room,
// node by node). A request that cannot be planned (an unknown room, a bad map) gets a plan without
// views whose `error` says why.
//
// The known objects come from the objects file `objects_file`; the map from `/map` (resampled to
// `cell_size`: a cell is occupied when any map cell in it is) or a map_server file `map_file`;
// the navigation graph from `/nav_graph`, a graph file `graph_file` (docs/world_format.md) or,
// with `build_graph_from_map`, built from the map (planning/graph_from_map.hpp: `graph_spacing`,
// `robot_radius`, `door_width`); with a graph of its own the robot's node is the one nearest its
// pose on base/state (the base's node ids are of another graph);
// the camera from the first frame whose camera info and frame info both come. A request waits
// until what it needs has come, and the log says what it waits for.
//
// `planner: grid` is the paper's 2D grid planner; `planner: octomap` the 3D-aware one, over the
// OctoMap file `octomap` or the first map on `/octomap_binary`. A request may name another
// planner; it is made when first asked for.
#pragma once

#include <octomap/OcTree.h>

#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <unordered_map>

#include "components/runtime/node.hpp"
#include "components/search/object_catalogue.hpp"
#include "msg/lookout_msgs.hpp"
#include "msg/nav_msgs.hpp"
#include "msg/octomap_msgs.hpp"
#include "msg/sensor_msgs.hpp"
#include "planning/graph_from_map.hpp"
#include "planning/grid_planner.hpp"
#include "planning/view_planner.hpp"

namespace lookout::search {

class Planner : public runtime::Node {
 public:
  explicit Planner(const runtime::NodeOptions& options);

 private:
  void on_request(const lookout_msgs::msg::SearchRequest& request);
  // With the mutex held.
  void handle_request(const lookout_msgs::msg::SearchRequest& request);
  void on_update(const lookout_msgs::msg::PlanUpdate& update);
  void on_map(const nav_msgs::msg::OccupancyGrid& map);
  void on_graph(const lookout_msgs::msg::NavGraph& graph);
  // With the mutex held: the graph built from `map` (named `from` in the log); throws
  // std::invalid_argument on a map without room for the robot.
  void build_graph(const nav_msgs::msg::OccupancyGrid& map, const std::string& from);
  // With the mutex held: robot_node_ from robot_pose_ on a graph of the planner's own.
  void locate_robot();
  // The graph of its own on nav_graph (latched), with each node's room.
  void publish_own_graph();
  void on_octomap(const octomap_msgs::msg::Octomap& map);
  void on_camera_info(const sensor_msgs::msg::CameraInfo& camera);
  void on_frame_info(const lookout_msgs::msg::CameraFrameInfo& frame);
  // With the mutex held: the camera options from a camera info and frame info of one frame.
  void describe_camera();
  // With the mutex held: what a request for `planner_name` still waits for ("" when nothing).
  std::string missing_for(const std::string& planner_name) const;
  // With the mutex held: plans the waiting request once nothing is missing.
  void retry_waiting();
  // Plans `objects_` in the requested rooms on the graph without the excluded nodes, from `start`,
  // leaving out the pairs searched_ holds and finished rooms (finished_nodes()).
  void replan(int start);
  // Before a repair: the pairs plan_'s done views searched, into searched_.
  void keep_searched();
  // The node ids of the finished rooms of the whole graph: a view planned in each is done, and
  // every one is done or dropped.
  std::set<int> finished_nodes() const;
  void publish_plan(const std::string& why);
  // A reader that missed a change asks: the whole plan again, once per revision.
  void on_plan_request(const lookout_msgs::msg::PlanRequest& request);
  // The published views after a (re)plan: those done or dropped before, then plan_'s, kept ones
  // with their ids.
  void number_views();
  // The message of plan_'s view `v` (a position in plan_.views()) with id `id`.
  lookout_msgs::msg::PlannedView planned_view(std::size_t v, uint32_t id, uint8_t status) const;
  // A plan without views that says why request `request_id` could not be planned.
  void publish_error(uint32_t request_id, const std::string& error);
  // The planner `name` names (empty: the launch file's), made on first use.
  const planning::ViewPlanner& planner(const std::string& name);

  std::mutex mutex_;
  std::string default_planner_;
  std::shared_ptr<const octomap::OcTree> octree_;
  std::optional<sensor_msgs::msg::CameraInfo> camera_info_;
  std::optional<lookout_msgs::msg::CameraFrameInfo> frame_info_;
  bool have_camera_ = false;
  planning::PlanningProblem problem_;  // map, full graph, every known object
  bool have_graph_ = false;
  bool own_graph_ = false;    // from graph_file or built: not /nav_graph's
  bool build_graph_ = false;  // built from the map
  planning::GraphFromMapOptions graph_options_;
  std::optional<Eigen::Vector2d> robot_pose_;  // from base/state, with a graph of its own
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
  // By object name: the locations (ViewPlan::locations_of) done views searched, with the nodes
  // they were searched from.
  std::map<std::string, std::map<std::size_t, std::set<int>>> searched_;
  planning::ViewPlan plan_;
  // The plan as published: views in execution order with their status, those done or dropped
  // before a repair first; plan_ view v is views_[position_[plan_ids_[v]]].
  std::vector<lookout_msgs::msg::PlannedView> views_;
  std::unordered_map<uint32_t, std::size_t> position_;
  std::vector<uint32_t> plan_ids_;
  uint32_t next_view_id_ = 0;
  uint32_t request_id_ = 0;
  uint32_t revision_ = 0;
  uint32_t whole_revision_ = 0;  // of the last whole plan published
  int robot_node_ = -1;
  bool have_plan_ = false;
  std::shared_ptr<runtime::Publisher<lookout_msgs::msg::ViewPlan>> plan_pub_;
  std::shared_ptr<runtime::Publisher<lookout_msgs::msg::ViewPlanChanges>> changes_pub_;
  std::shared_ptr<runtime::Publisher<lookout_msgs::msg::NavGraph>> graph_pub_;  // own graph only
  std::vector<std::shared_ptr<runtime::Executable>> subscriptions_;
};

}  // namespace lookout::search
