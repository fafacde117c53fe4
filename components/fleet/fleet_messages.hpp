// The fleet's messages (lookout_msgs FleetReport, FleetShare, ViewPlan, ObjectFound) as the
// planning library's types, and the coordinator's small decisions on them, without DDS.
#pragma once

#include <optional>
#include <set>
#include <string>
#include <vector>

#include "msg/lookout_msgs.hpp"
#include "planning/fleet.hpp"
#include "planning/map.hpp"
#include "planning/view_plan.hpp"

namespace lookout::fleet {

// A robot's report as the ledger takes it. Throws std::invalid_argument naming the robot and
// what is wrong: no name, a node not in `graph`. (The ledger checks its rooms and time.)
planning::RobotReport to_robot_report(const lookout_msgs::msg::FleetReport& report,
                                      const planning::GraphIndex& graph);

// A plan's views not dropped, as the planning library's plan (for room_jobs).
planning::ViewPlan to_view_plan(const lookout_msgs::msg::ViewPlan& plan);

// What makes two finds one, whoever reports them: the object and where it lies, to the
// centimetre (a unique object is found once; a non-unique one may be found in several places).
std::string find_key(const lookout_msgs::msg::ObjectFound& found);

// Throws std::invalid_argument naming what is wrong with a leader's share: no leader, an
// assignment without a robot, a robot twice, a room that is not in `rooms`.
void check_share(const lookout_msgs::msg::FleetShare& share, const std::set<int>& rooms);

// The share as the ledger's (rooms by robot).
planning::FleetShare to_fleet_share(const lookout_msgs::msg::FleetShare& share);

// The first room of `robot`'s in `share` that is still open (nobody finished it or searches it).
std::optional<int> next_room(const planning::FleetShare& share, const std::string& robot,
                             const std::vector<int>& open);

// The requested objects still sought: a unique object any robot found is not.
std::vector<std::string> objects_left(const std::vector<std::string>& requested,
                                      const std::set<std::string>& unique,
                                      const std::set<std::string>& found);

}  // namespace lookout::fleet
