// The navigation plan (paper 2, 2.1.4): views in execution order, room by room and node by node,
// each listing the objects to search for. Found unique objects are removed through an index from
// object to views, touching only the views that hold the object; views left empty are dropped.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "planning/views.hpp"

namespace lookout::planning {

struct View {
  int node_id = 0;  // NavigationNode::id
  int room = 0;
  double pan = 0.0;   // bearing of the optical axis, map frame, rad
  double tilt = 0.0;  // rad, positive up
  bool tilt_view = false;
  // The search pass the view belongs to (PlannerOptions::second_pass): 1, or 2 for a view that
  // only a second look at its pairs needs.
  int pass = 1;
  // Object indices (into ViewPlan::object_names) to search for, ascending.
  std::vector<int> objects;
  // Per entry of `objects`: the farthest of that object's planned locations from the camera,
  // metres (2.1.3: the view looks for it only that far; its farther locations are other views').
  // Empty when the planner bounds no distance (the exhaustive one).
  std::vector<double> reach;
  // The (object, cell) pairs the view was planned to cover.
  std::vector<ObjectCellPair> pairs;
};

struct RoomStats {
  int room = 0;
  double area = 0.0;  // m2, free cells plus half of the occupied cells bounding them
  int nodes = 0;
  int nodes_used = 0;
  int searches = 0;  // views, tilt views included
  int tilt_views = 0;
  int candidate_views = 0;
  int pairs = 0;
  int uncovered_pairs = 0;
  double plan_seconds = 0.0;
};

struct RemovalResult {
  std::vector<std::size_t> touched;  // views the object was removed from
  std::vector<std::size_t> dropped;  // of those, views left empty and dropped
};

class ViewPlan {
 public:
  ViewPlan() = default;
  ViewPlan(std::vector<std::string> object_names, std::vector<View> views);

  const std::vector<std::string>& object_names() const { return object_names_; }
  // All views in execution order, dropped ones included (their slot stays so indices are stable).
  const std::vector<View>& views() const { return views_; }
  bool dropped(std::size_t view) const { return dropped_[view]; }
  std::size_t active_view_count() const { return active_; }
  // Indices of views still to run, in execution order.
  std::vector<std::size_t> active_views() const;
  // Views that currently search for `object`.
  const std::vector<std::size_t>& views_with(int object) const;
  // Node ids with at least one active view, in execution order.
  std::vector<int> node_order() const;

  // Removes a found object: O(number of views holding it), no geometry. Throws
  // std::out_of_range on an unknown object index. Removing it again touches nothing.
  RemovalResult remove_object(int object);
  // By name; throws std::invalid_argument on an unknown name.
  RemovalResult remove_object(const std::string& name);

  // Filled by the planner.
  std::vector<RoomStats> room_stats;
  std::vector<int> room_order;  // room ids in visiting order (rooms with views)
  std::vector<ObjectCellPair> uncovered;
  // Per cell of the plan's pairs, the map locations it groups when a cell is not a location of
  // its own (the OctoMap planner's location cells: support locations); empty for the grid
  // planner's grid cells. Location ids stay between plans of one map, so that a repair names
  // what was searched by them (PlanningProblem::searched).
  std::vector<std::vector<std::size_t>> cell_locations;
  // The locations of `cell`: cell_locations[cell], or the cell itself. Throws std::out_of_range
  // on a cell beyond cell_locations.
  std::vector<std::size_t> locations_of(std::size_t cell) const;

 private:
  std::vector<std::string> object_names_;
  std::vector<View> views_;
  std::vector<bool> dropped_;
  std::vector<std::vector<std::size_t>> index_;
  std::size_t active_ = 0;
};

}  // namespace lookout::planning
