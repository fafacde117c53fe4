#include "drivers/sim/reservations.hpp"

#include <set>
#include <stdexcept>

namespace lookout::sim {

NodeReservations::NodeReservations(std::string self, ReservationOptions options)
    : self_(std::move(self)), options_(options) {
  if (self_.empty()) throw std::invalid_argument("node reservation: the robot needs a name");
  if (auto err = options_.validate()) {
    throw std::invalid_argument("reservation option " + err->key + ": " + err->message);
  }
}

bool NodeReservations::any_live(double now) const {
  for (const auto& [robot, h] : others_) {
    if (now - h.heard <= options_.timeout) return true;
  }
  return false;
}

std::optional<std::string> NodeReservations::waits_for(const std::string& robot, int next,
                                                       const std::map<std::string, Held>& all,
                                                       bool* stands_there) {
  std::optional<std::string> contest;
  for (const auto& [other, h] : all) {
    if (other == robot) continue;
    if (h.stands == next) {
      if (stands_there) *stands_there = true;
      return other;
    }
    // Both want a node nobody stands at: the smaller name first (the map is in name order).
    if (!contest && h.next == next && other < robot) contest = other;
  }
  if (stands_there) *stands_there = false;
  return contest;
}

NodeReservations::Decision NodeReservations::decide(int stands, int next, double now) const {
  std::map<std::string, Held> live;
  for (const auto& [robot, h] : others_) {
    if (now - h.heard <= options_.timeout) live.emplace(robot, h);
  }
  live[self_] = {stands, next, now};
  Decision d;
  const auto first = waits_for(self_, next, live, &d.holder_stands);
  if (!first) return d;
  d.kind = Decision::Kind::kWait;
  d.holder = *first;
  // Follow the chain of waits: back to us is a deadlock, and the largest name in it backs off.
  std::set<std::string> ring{self_};
  std::string at = *first;
  std::string largest = self_;
  while (true) {
    if (at == self_) {
      if (largest == self_) d.kind = Decision::Kind::kBackOff;
      return d;
    }
    if (!ring.insert(at).second) return d;  // a ring without us: its own largest backs off
    largest = std::max(largest, at);
    const Held& h = live.at(at);
    if (!h.next) return d;  // it waits for nobody: it will move on, or stay (then we wait)
    const auto then = waits_for(at, *h.next, live, nullptr);
    if (!then) return d;
    at = *then;
  }
}

}  // namespace lookout::sim
