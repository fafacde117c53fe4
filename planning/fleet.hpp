// Several robots, one search: what a robot's coordinator knows of the fleet and what it decides
// from it, without DDS (the coordinator component is the adapter). Every robot keeps the same
// ledger from the same reports, so every robot reaches the same decisions:
// - a robot is live while its reports keep coming (heartbeat_timeout); a robot that falls silent
//   loses its rooms, the one it was searching included, and what it found stays found;
// - the live robot with the smallest name leads: it shares out the rooms nobody has finished or
//   is searching (planning/room_allocation.hpp), each robot's ready time being its modeled time
//   plus what is left of the room it is searching;
// - each robot searches one room at a time, the first of its share, so a new share (a robot
//   finished, was lost or came back) never interrupts a room in progress.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "planning/room_allocation.hpp"

namespace lookout::planning {

struct FleetOptions {
  // Seconds (the coordinators' own clock) without a report after which a robot is lost.
  double heartbeat_timeout = 5.0;
  AllocationOptions allocation;
};

// What a robot says of itself, as often as it likes.
struct RobotReport {
  std::string robot;
  std::size_t node = 0;            // GraphIndex position where it stands
  double robot_time = 0.0;         // its modeled time, seconds
  std::optional<int> searching;    // the room it is searching
  std::vector<int> rooms_done;     // rooms it finished, every one so far
  std::vector<std::string> found;  // unique objects it found, every one so far
};

// The rooms of each robot, in visiting order; rooms left out are unreachable to every live robot.
struct FleetShare {
  std::map<std::string, std::vector<int>> rooms;
  double makespan = 0.0;  // modeled, from the robots' ready times
};

class FleetLedger {
 public:
  // Throws std::invalid_argument on an empty robot name or a job at a node outside `graph`
  // (the graph must outlive the ledger).
  FleetLedger(std::string self, const GraphIndex& graph, std::vector<RoomJob> jobs,
              FleetOptions options = {});

  // Rooms finished by robots no report names any more (a robot that came back in a new
  // container forgot what it finished before). Throws std::invalid_argument on a room that is
  // not a job.
  void add_done(const std::vector<int>& rooms);

  // A report received at `now`. Throws std::invalid_argument naming the robot on a node outside
  // the graph, a room that is not a job, or a negative or non-finite time.
  void heard(const RobotReport& report, double now);

  // Robots heard within the timeout at `now`, self always included, by name.
  std::vector<std::string> live(double now) const;
  std::vector<std::string> lost(double now) const;
  bool leads(double now) const;

  // Rooms no live robot has finished and none is searching.
  std::vector<int> rooms_open(double now) const;
  bool finished(double now) const;  // every reachable room finished
  // Unique objects any robot ever reported found (a lost robot's included).
  const std::set<std::string>& found() const { return found_; }

  // The leader's share of the open rooms among the live robots.
  FleetShare share(double now) const;

 private:
  struct Known {
    RobotReport report;
    double heard_at = 0.0;
  };
  const RoomJob& job(int room) const;

  std::string self_;
  const GraphIndex& graph_;
  std::vector<RoomJob> jobs_;
  FleetOptions options_;
  std::map<std::string, Known> robots_;
  std::set<int> done_;  // finished by anyone, a lost robot included
  std::set<std::string> found_;
};

}  // namespace lookout::planning
