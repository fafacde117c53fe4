// Coordinator: one per robot, in the robot's namespace (/robot1), so that several robots run one
// search together over one DDS domain (issue 27, docs/FLEET.md). A thin adapter over
// planning::FleetLedger: every coordinator keeps the same ledger from the same reports, so all
// reach the same decisions without a central server.
//
//   subscribes  /search/request         lookout_msgs/SearchRequest  default (`lookout search`)
//               /fleet/report           lookout_msgs/FleetReport    default (every robot's)
//               /fleet/share            lookout_msgs/FleetShare     latched (the leader's)
//               /search/found           lookout_msgs/ObjectFound    reliable, transient local,
//                                                                   keep all (what the fleet
//                                                                   already published)
//               search/status           lookout_msgs/SearchStatus   latched (its own robot's)
//               search/found            lookout_msgs/ObjectFound    keep all (its own robot's)
//               search/plan             lookout_msgs/ViewPlan       latched (the room costs)
//               nav_graph               lookout_msgs/NavGraph       latched
//               base/state              lookout_msgs/BaseState      default (node, robot time)
//   publishes   /fleet/report           every heartbeat_period and at every change (with
//                                       request 0 while it has no search)
//               /fleet/share            latched, the leader only, a new revision at each change
//               /search/status          latched, the leader only: the fleet's search
//               /search/found           keep all, the leader only: each find of the fleet once
//               search/request          its own search manager, one room at a time
//               search/found_elsewhere  reliable: finds of the other robots, for its manager
//               planner/request         its own planner, once per fleet request: the whole plan
//               /search/request         the leader only: the running request again, when a
//                                       robot with no search reports (it came back)
//
// The room costs come from its own robot's planner: it asks it for a plan of every requested
// room (planner/request) and takes room_jobs from the plan on search/plan (the search manager
// ignores a plan of a request that is not its own). A robot learns the world as a robot does.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "components/runtime/node.hpp"
#include "msg/lookout_msgs.hpp"
#include "planning/fleet.hpp"
#include "planning/map.hpp"
#include "vision/objects_file.hpp"

namespace lookout::fleet {

struct CoordinatorOptions {
  std::string robot;              // default: the namespace without its slash
  double heartbeat_period = 1.0;  // seconds between reports
  planning::FleetOptions fleet;   // heartbeat_timeout (5 s), allocation rule (auction)
  std::string objects_file;       // the objects the robot knows
  std::string planner;            // for the room costs; empty: the planner's own choice

  // Throws std::invalid_argument naming the option.
  void validate() const;
};

class Coordinator : public runtime::Node {
 public:
  explicit Coordinator(const runtime::NodeOptions& options);

 private:
  // One fleet search, from its request on.
  struct Search;

  void on_request(const lookout_msgs::msg::SearchRequest& request);
  void on_plan(const lookout_msgs::msg::ViewPlan& plan);
  void on_report(const lookout_msgs::msg::FleetReport& report);
  void on_share(const lookout_msgs::msg::FleetShare& share);
  void on_status(const lookout_msgs::msg::SearchStatus& status);
  void on_found(const lookout_msgs::msg::ObjectFound& found);
  void on_fleet_found(const lookout_msgs::msg::ObjectFound& found);
  void on_tick();
  // With the mutex held, below.
  double now() const;
  // A find of any robot, own or other; forwards another's to its own search manager.
  void record_find(const lookout_msgs::msg::ObjectFound& found, const std::string& robot);
  // A find of another robot (by find_key) to its own search manager, once per room.
  void forward(const std::string& key);
  // Its own report, to the fleet and to its own ledger.
  void report();
  void take_next_room();
  void send_room_request();
  // The leader's duties: a new share, the fleet's status and finds.
  void lead(bool changed);
  void publish_share();
  void publish_fleet_status(const std::string& message);
  bool fleet_finished() const;
  std::vector<std::string> objects_left() const;
  std::set<std::string> found_names() const;
  double makespan() const;
  std::string describe_fleet() const;
  uint32_t next_id();

  CoordinatorOptions options_;
  std::vector<vision::KnownObject> catalogue_;
  std::set<std::string> unique_;
  runtime::Clock::time_point started_;

  std::mutex mutex_;
  std::shared_ptr<const planning::GraphIndex> graph_;  // a search keeps the one it began with
  int node_id_ = -1;
  double base_time_ = 0.0;  // its robot's modeled time, seconds
  uint32_t id_counter_ = 0;
  std::unique_ptr<Search> search_;
  // Without a search of its own: what the fleet says of searches running without it (a robot
  // that came back in a new container), by request id, so that it joins where they stand.
  struct Running {
    double robot_time = 0.0;                                // the largest robot time reported
    std::map<std::string, int> searching;                   // robot -> the room it searches
    std::optional<lookout_msgs::msg::FleetShare> share;     // the latest
    std::vector<lookout_msgs::msg::ObjectFound> published;  // on /search/found
  };
  std::map<uint32_t, Running> running_;
  double hello_at_ = -1e9;

  std::shared_ptr<runtime::Publisher<lookout_msgs::msg::FleetReport>> report_pub_;
  std::shared_ptr<runtime::Publisher<lookout_msgs::msg::FleetShare>> share_pub_;
  std::shared_ptr<runtime::Publisher<lookout_msgs::msg::SearchStatus>> status_pub_;
  std::shared_ptr<runtime::Publisher<lookout_msgs::msg::ObjectFound>> found_pub_;
  std::shared_ptr<runtime::Publisher<lookout_msgs::msg::SearchRequest>> room_pub_;
  std::shared_ptr<runtime::Publisher<lookout_msgs::msg::ObjectFound>> elsewhere_pub_;
  std::shared_ptr<runtime::Publisher<lookout_msgs::msg::SearchRequest>> planner_pub_;
  std::shared_ptr<runtime::Publisher<lookout_msgs::msg::SearchRequest>> invite_pub_;
  std::vector<std::shared_ptr<runtime::Executable>> subscriptions_;
  std::shared_ptr<runtime::Timer> tick_;
};

}  // namespace lookout::fleet
