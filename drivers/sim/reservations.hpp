// Node reservation between robots in one world (issue 27): what one robot's base knows of the
// others' reservations (lookout_msgs/NodeReservation on /fleet/reservations: the node a robot
// stands at, then the next node of its path) and whether it may drive into its next node. No DDS
// here; the Simulator component carries the messages.
//
// The rule, which cannot deadlock:
//   - a node another live robot stands at is never entered: wait for it to leave;
//   - two robots that want the same free node: the smaller name goes first;
//   - a robot waits for at most one other (the one standing at its next node, else the smallest
//     name that wants it too), so waits form chains; a chain that closes on itself is a deadlock
//     (two robots each at the node the other wants, or a longer ring), and every robot of the
//     ring sees the same ring: the one with the largest name backs off (routes around the node it
//     wants, or gives its goal up), and the others wait.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "drivers/sim/options.hpp"

namespace lookout::sim {

class NodeReservations {
 public:
  NodeReservations(std::string self, ReservationOptions options);

  const std::string& self() const { return self_; }
  const ReservationOptions& options() const { return options_; }

  // A reservation heard at `now` (wall seconds): `nodes` is where the robot stands, then the next
  // node of its path if it drives. Returns why it is ignored (empty robot name, no nodes, more
  // than two, a node for which `in_graph` is false), empty when taken; our own is ignored too.
  template <class InGraph>
  std::string hear(const std::string& robot, const std::vector<int>& nodes, double now,
                   InGraph in_graph) {
    if (robot.empty()) return "no robot name";
    if (nodes.empty() || nodes.size() > 2)
      return "robot '" + robot + "': " + std::to_string(nodes.size()) +
             " node(s), not where it stands and its next node";
    for (int n : nodes) {
      if (!in_graph(n))
        return "robot '" + robot + "': node " + std::to_string(n) + " is not in the graph";
    }
    if (robot == self_) return "";
    others_[robot] = {nodes[0], nodes.size() > 1 ? std::optional<int>(nodes[1]) : std::nullopt,
                      now};
    return "";
  }

  // Whether any other robot is live (heard within the timeout) at `now`.
  bool any_live(double now) const;

  struct Decision {
    enum class Kind { kGo, kWait, kBackOff } kind = Kind::kGo;
    std::string holder;  // the robot waited for (kWait, kBackOff)
    // kWait: it stands at the node (else it wants it too and goes first).
    bool holder_stands = false;
  };
  // Whether this robot, standing at `stands`, may drive into `next` at `now`.
  Decision decide(int stands, int next, double now) const;

 private:
  struct Held {
    int stands = -1;
    std::optional<int> next;
    double heard = 0.0;
  };
  // Who `robot`, wanting `next`, waits for among `all`, if anyone.
  static std::optional<std::string> waits_for(const std::string& robot, int next,
                                              const std::map<std::string, Held>& all,
                                              bool* stands_there);

  std::string self_;
  ReservationOptions options_;
  std::map<std::string, Held> others_;
};

}  // namespace lookout::sim
