#include "components/fleet/fleet_messages.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace lookout::fleet {

planning::RobotReport to_robot_report(const lookout_msgs::msg::FleetReport& r,
                                      const planning::GraphIndex& graph) {
  if (r.robot.empty()) throw std::invalid_argument("a report without a robot name");
  if (!graph.contains(r.node_id)) {
    throw std::invalid_argument("robot '" + r.robot + "' stands at node " +
                                std::to_string(r.node_id) + ", which is not in the graph");
  }
  planning::RobotReport out;
  out.robot = r.robot;
  out.node = graph.index_of(r.node_id);
  out.robot_time = r.robot_time;
  if (r.searching >= 0) out.searching = r.searching;
  out.rooms_done.assign(r.rooms_done.begin(), r.rooms_done.end());
  for (const auto& f : r.found) out.found.push_back(f.object);
  return out;
}

planning::ViewPlan to_view_plan(const lookout_msgs::msg::ViewPlan& plan) {
  using PV = lookout_msgs::msg::PlannedView;
  std::vector<std::string> names;
  std::map<std::string, int> index;
  std::vector<planning::View> views;
  for (const PV& v : plan.views) {
    if (v.status == PV::DROPPED) continue;
    planning::View view;
    view.node_id = v.node_id;
    view.room = v.room_id;
    view.pan = v.pan;
    view.tilt = v.tilt;
    for (const auto& o : v.objects) {
      const auto [it, added] = index.try_emplace(o, static_cast<int>(names.size()));
      if (added) names.push_back(o);
      view.objects.push_back(it->second);
    }
    std::sort(view.objects.begin(), view.objects.end());
    views.push_back(std::move(view));
  }
  return planning::ViewPlan(std::move(names), std::move(views));
}

std::string find_key(const lookout_msgs::msg::ObjectFound& f) {
  const auto cm = [](double m) { return std::to_string(std::llround(m * 100.0)); };
  return f.object + "@" + cm(f.position.x) + "," + cm(f.position.y) + "," + cm(f.position.z);
}

void check_share(const lookout_msgs::msg::FleetShare& share, const std::set<int>& rooms) {
  if (share.leader.empty()) throw std::invalid_argument("a share without a leader");
  std::set<std::string> robots;
  for (const auto& a : share.assignments) {
    if (a.robot.empty()) throw std::invalid_argument("an assignment without a robot name");
    if (!robots.insert(a.robot).second)
      throw std::invalid_argument("robot '" + a.robot + "' is assigned twice");
    for (int room : a.rooms) {
      if (!rooms.count(room)) {
        throw std::invalid_argument("robot '" + a.robot + "' is given room " +
                                    std::to_string(room) + ", which is not a room of the search");
      }
    }
  }
}

planning::FleetShare to_fleet_share(const lookout_msgs::msg::FleetShare& share) {
  planning::FleetShare out;
  for (const auto& a : share.assignments) out.rooms[a.robot].assign(a.rooms.begin(), a.rooms.end());
  out.makespan = share.makespan;
  return out;
}

std::optional<int> next_room(const planning::FleetShare& share, const std::string& robot,
                             const std::vector<int>& open) {
  const auto mine = share.rooms.find(robot);
  if (mine == share.rooms.end()) return std::nullopt;
  for (int room : mine->second) {
    if (std::find(open.begin(), open.end(), room) != open.end()) return room;
  }
  return std::nullopt;
}

std::vector<std::string> objects_left(const std::vector<std::string>& requested,
                                      const std::set<std::string>& unique,
                                      const std::set<std::string>& found) {
  std::vector<std::string> out;
  for (const auto& o : requested) {
    if (!(unique.count(o) && found.count(o))) out.push_back(o);
  }
  return out;
}

}  // namespace lookout::fleet
