// Several robots, one search: rooms shared out so that the search ends soonest (the makespan,
// the last robot's finish). A room costs a robot its travel there on the navigation graph plus
// the room's modeled search time; each robot visits its rooms in the order given.
//
// Two rules, so the better one can be measured against the simple one:
// - Greedy: the robot that is free first takes the unassigned room nearest to it (travel only),
//   as a fleet without coordination beyond "do not take a taken room" would.
// - Sequential auction: round by round every robot bids, for every unassigned room, its finish
//   time with the room inserted at the best place of its route; the lowest bid wins the room
//   (the minimax team objective of sequential single-item auctions). Then rooms move from the
//   robot that finishes last to another, or are swapped with another's, while that brings the
//   makespan down.
#pragma once

#include <cstddef>
#include <numbers>
#include <string>
#include <vector>

#include "planning/map.hpp"
#include "planning/view_plan.hpp"

namespace lookout::planning {

// A room to search.
struct RoomJob {
  int room = 0;
  std::size_t entry = 0;        // GraphIndex position where a robot starts searching the room
  std::size_t exit = 0;         // GraphIndex position where it ends (its last view's node)
  double search_seconds = 0.0;  // modeled time of the room's views, motion inside it included
};

// A robot as the allocation sees it.
struct RobotStart {
  std::string name;
  std::size_t at = 0;          // GraphIndex position
  double ready_seconds = 0.0;  // time already committed (a room it is still searching)
};

enum class AllocationRule { Greedy, SequentialAuction };

struct AllocationOptions {
  AllocationRule rule = AllocationRule::SequentialAuction;
  double speed = 0.5;  // metres per second on the graph, the base's modeled speed
  // After the auction, move or swap rooms off the robot that finishes last while the makespan
  // falls.
  bool improve = true;
};

struct RobotRoute {
  std::vector<int> rooms;  // RoomJob::room, in visiting order
  double finish_seconds = 0.0;
};

struct RoomAllocation {
  std::vector<RobotRoute> routes;  // one per RobotStart, same order
  double makespan = 0.0;           // the largest finish_seconds
  std::vector<int> unreachable;    // rooms no robot can reach on the graph (not assigned)
};

// Throws std::invalid_argument naming the problem: no robots, a node position outside the
// graph, a negative or non-finite search time or ready time, a non-positive speed, a room listed
// twice.
RoomAllocation allocate_rooms(const GraphIndex& graph, const std::vector<RoomJob>& jobs,
                              const std::vector<RobotStart>& robots,
                              const AllocationOptions& options = {});

// The finish time of one robot visiting `rooms` (RoomJob::room) in order from `robot`;
// +infinity if a room is unreachable. Throws std::invalid_argument on a room not in `jobs`.
double route_finish_seconds(const GraphIndex& graph, const std::vector<RoomJob>& jobs,
                            const RobotStart& robot, const std::vector<int>& rooms, double speed);

// What a room's search costs in robot time, as the simulator models it (its defaults): the
// processing of each image, per object sought in it (paper 4.5), head turns and drives between
// the room's nodes. Zoom frames are not in a plan, so they are not counted.
struct SearchTimeModel {
  double processing_per_object_s = 2.0;
  double base_speed = 0.5;                  // m/s
  double pan_speed = std::numbers::pi / 2;  // rad/s (90 deg/s)
  double tilt_speed = std::numbers::pi / 2;
};

// One job per room with active views in `plan`: entry and exit are its first and last views'
// nodes in execution order, the search time its views' processing plus the head turns and
// drives between them. Throws std::invalid_argument on a view at a node not in `graph`.
std::vector<RoomJob> room_jobs(const ViewPlan& plan, const GraphIndex& graph,
                               const SearchTimeModel& model = {});

const char* to_string(AllocationRule rule);
// "greedy" or "auction"; throws std::invalid_argument naming the text otherwise.
AllocationRule parse_allocation_rule(const std::string& text);

}  // namespace lookout::planning
