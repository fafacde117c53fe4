// The one planning core (paper 2, 2.1.4) that the grid, OctoMap and exhaustive planners share: the
// planning problem and its rooms, the per-room loop, the candidate views per node and pan
// direction with the one rule for several views per pair, the set cover and the plan in execution
// order. A planner brings only its visibility (a RoomSight): 2D cells in the field of view for the
// grid planner, 3D support locations a free ray reaches for the OctoMap planner.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <unordered_map>
#include <vector>

#include "planning/map.hpp"
#include "planning/object_constraints.hpp"
#include "planning/occupancy_grid.hpp"
#include "planning/options.hpp"
#include "planning/rooms.hpp"
#include "planning/set_cover.hpp"
#include "planning/view_plan.hpp"
#include "planning/views.hpp"

namespace lookout::planning {

struct PlanningProblem {
  LineMap map;
  NavigationGraph graph;
  std::vector<ObjectModel> objects;
  // When absent the grid is rasterized from `map` with options.cell_size (then `map` must have
  // segments); a grid from laser scans can be given instead.
  std::optional<OccupancyGrid> grid;
  // Node id the robot starts from; the first non-door node when absent.
  std::optional<int> start_node;
  // Rooms to search (ids of split_rooms(graph)); empty: every room.
  std::vector<int> rooms;
  // What a repair keeps (issue 25). The (object, location) pairs already searched, one entry per
  // node whose searched views covered the pair; a pair whose every location is listed
  // views_per_pair times is covered and left out of the plan. Locations are ids that stay between
  // plans of one map (ViewPlan::locations_of).
  std::vector<ObjectCellPair> searched;
  // Rooms already finished (ids of split_rooms(graph)), every view planned in them searched: they
  // get views only for the objects that no other room to search can still hold.
  std::vector<int> finished_rooms;
};

// GraphIndex position the robot starts from: problem.start_node, else the first non-door node.
// Throws std::invalid_argument when the start node is not in the graph.
std::size_t start_index(const GraphIndex& graph, const PlanningProblem& problem);

// Per room of `rooms`, whether the problem asks to search it. Throws std::invalid_argument naming
// a room id that is not in the graph.
std::vector<bool> rooms_to_search(const RoomSegmentation& rooms, const PlanningProblem& problem);

class RoomSight;

// The pairs a repair keeps (PlanningProblem::searched): how many nodes searched each (object,
// location) pair.
class SearchedPairs {
 public:
  SearchedPairs() = default;
  // Throws std::invalid_argument naming a pair whose object is not one of `objects`.
  SearchedPairs(const std::vector<ObjectCellPair>& searched, std::size_t objects);
  bool empty() const { return times_.empty(); }
  // Whether every location of the sight's pair (object, c) was searched `views_per_pair` times.
  bool cover(const RoomSight& sight, std::size_t object, std::size_t c, int views_per_pair) const;

 private:
  std::unordered_map<std::uint64_t, int> times_;  // key: object << 40 | location
};

// What every planner reads from a problem first: the graph (validated against the map), its rooms
// cut at the door nodes, where the robot starts and which rooms to search. Throws
// std::invalid_argument naming a bad graph, a node outside the map, an unknown start node or room.
struct PlanSetup {
  GraphIndex graph;
  RoomSegmentation rooms;
  std::vector<int> node_ids;   // GraphIndex position -> node id
  std::size_t start = 0;       // GraphIndex position
  std::vector<bool> searched;  // per room
  std::vector<bool> finished;  // per room (PlanningProblem::finished_rooms)
  SearchedPairs searched_pairs;
};
PlanSetup set_up(const PlanningProblem& problem);

// One RoomStats per room with its id and node count, the rest zero.
std::vector<RoomStats> room_stats(const RoomSegmentation& rooms);

// Views chosen per room and node, in the order a planner made them.
using RoomNodeViews = std::vector<std::map<std::size_t, std::vector<View>>>;

// The plan every planner returns: each node's views swept by pan then tilt, nodes visited next
// closest room first and nearest node first from `start` (a GraphIndex position), and each
// room's searches counted into `stats`. Views of pass 2 (View::pass) come after every view of
// pass 1, in the same order from where pass 1 ends: the plan returns to their nodes.
ViewPlan assemble_plan(const GraphIndex& graph, RoomNodeViews views_by_node, std::size_t start,
                       const std::vector<ObjectModel>& objects, std::vector<RoomStats> stats,
                       std::vector<ObjectCellPair> uncovered);

// Pass 1 of a search in two passes (PlannerOptions::second_pass): of a cover's chosen sets, a
// greedy cover of every element once over what each chosen set contributed (pruned of sets it
// does not need). Per chosen set (positions in cover.chosen), whether it is in pass 1; the others
// only cover elements a second time.
std::vector<bool> first_pass(const SetCoverResult& cover, std::size_t pairs);

// The one rule for several views per pair (views_per_pair > 1): a pair's views must come from
// different nodes (paper 5.4: a face is seen from some directions only), so a node offers each
// pair in one direction only, the middle one of the run of directions that see it. `directions`
// are those directions, ascending (a run around the circle of n_directions). A run of even length
// has two middles: the pair goes to the one nearer its `bearing` where the sight knows one (a grid
// cell's centre; then this is the direction the pair is most central in), else to the later one
// (counter-clockwise), as the OctoMap planner's cells, seen in part, have no one bearing.
int offered_direction(const std::vector<int>& directions, int n_directions,
                      std::optional<double> bearing = std::nullopt);

// A camera stop of a chosen view: its tilt, whether it is an extra tilt view (2.1.5), and the
// pairs it searches for (positions in the pairs the view was chosen for).
struct Shot {
  double tilt = 0.0;
  bool tilt_view = false;
  std::vector<std::size_t> pairs;
};

// What a planner sees in one room, all the core asks of it. Cells are the room's own, numbered
// from 0; a pair (object, c) here names room cell c.
class RoomSight {
 public:
  virtual ~RoomSight() = default;
  virtual std::size_t cells() const = 0;
  // ObjectCellPair::cell in the plan of room cell c.
  virtual std::size_t cell_id(std::size_t c) const = 0;
  // Whether (object, c) is a pair to cover at all.
  virtual bool exists(std::size_t /*object*/, std::size_t /*c*/) const { return true; }
  // Appends the map locations that pair (object, c) stands for, in ids that stay between plans of
  // one map (ViewPlan::locations_of; a repair names searched pairs by them): the cell itself,
  // cell_id(c), unless a cell groups locations.
  virtual void locations(std::size_t /*object*/, std::size_t c,
                         std::vector<std::size_t>& out) const {
    out.push_back(cell_id(c));
  }
  // Appends to `directions` (empty on entry), ascending, the pan directions
  // (candidate_pan(k, options.pan_directions)) from which `node` (a GraphIndex position) sees
  // (object, c), and may set `bearing` to the pair's bearing from the node (offered_direction).
  virtual void seen_in(std::size_t node, std::size_t object, std::size_t c,
                       std::vector<int>& directions, std::optional<double>& bearing) const = 0;
  // How far from `node`'s camera (object, c) can lie, metres: the farthest of its locations.
  virtual double reach(std::size_t node, std::size_t object, std::size_t c) const = 0;
  // The camera stops of the view from `node` at `pan` chosen for `pairs`, in the order to take.
  virtual std::vector<Shot> shots(std::size_t node, double pan,
                                  const std::vector<ObjectCellPair>& pairs) const = 0;
  // Searched area of the room (m2), for RoomStats.
  virtual double area() const = 0;
};

// Whether a pair (object, room cell) of a sight is left out of the cover.
using PairFilter = std::function<bool(std::size_t object, std::size_t c)>;

// Candidate views of `nodes` (GraphIndex positions) over the sight's pairs: every node and pan
// direction with the pairs it sees (with views_per_pair > 1 each pair in its offered_direction
// only). Pair ids number the existing pairs that `left_out` keeps, object-major, so each view's
// come out ascending; `pairs`, when given, receives each id's (object, room cell). Throws
// std::invalid_argument when there are too many pairs for 32-bit ids.
CandidateViews offer_views(const std::vector<std::size_t>& nodes, std::size_t objects,
                           const RoomSight& sight, const PlannerOptions& options,
                           std::vector<ObjectCellPair>* pairs = nullptr,
                           const PairFilter& left_out = {});

// A cover planner's plan and what both cover planners compute it from, for display and tests.
struct CoverPlan {
  ViewPlan plan;
  RoomSegmentation rooms;
  std::vector<int> node_ids;                   // GraphIndex position -> node id
  std::vector<ObjectConstraints> constraints;  // per object (2.1.3)
};

// The cover planners' first step: checks the options, sets the problem up and fills `out`'s
// rooms, node ids and object constraints. Throws std::invalid_argument naming what is wrong.
PlanSetup begin_cover_plan(const PlanningProblem& problem, const PlannerOptions& options,
                           CoverPlan& out);

// A planner's sight of one room, made when the loop reaches it.
using SightOfRoom = std::function<std::unique_ptr<RoomSight>(const Room& room)>;

// The per-room loop of the cover planners: for every room the problem searches, the candidate
// views, the solver's cover of every pair views_per_pair times (improved by swaps or pruned, as
// the options say), each chosen view's camera stops with the objects of their pairs and the room's
// statistics; then the plan in execution order (assemble_plan). Pairs already searched are left
// out; a finished room is planned last, and only for the objects that no view of the other rooms
// holds (none: its sight is not even made).
ViewPlan plan_rooms(const PlanSetup& setup, const std::vector<ObjectModel>& objects,
                    const PlannerOptions& options, const SetCoverSolver& solver,
                    const SightOfRoom& sight_of);

// A look of the camera from one stop, on the floor plan (map frame): where the camera stands, the
// direction it faces (pan), half its horizontal field of view, and how far it is planned to see
// (metres; infinity: as far as the look goes). Its height and tilt are left out: two looks meet
// whenever they do from above, so a check on them errs towards looking again.
struct LookWedge {
  double x = 0.0;
  double y = 0.0;
  double pan = 0.0;
  double half_fov = 0.0;
  double range = std::numeric_limits<double>::infinity();
};

// Whether some point of the floor plan lies in both looks (within `margin` radians more than
// either's half field of view, for the pose's error), up to `max_range` metres from either
// camera when a look's range is infinite. Sampled along rays of `a` every `step` metres and at
// most 5 degrees apart, so it may miss a crossing smaller than that.
bool looks_meet(const LookWedge& a, const LookWedge& b, double margin = 0.05,
                double max_range = 20.0, double step = 0.1);

}  // namespace lookout::planning
