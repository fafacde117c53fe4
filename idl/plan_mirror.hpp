// A reader's copy of the view plan, kept current from the whole plan (lookout_msgs/ViewPlan on
// search/plan, at (re)plan time and when a reader asks) and the changes between (ViewPlanChanges
// on search/plan_changes). Applying a change costs what the change holds, never the plan's size.
// A change against a revision the reader does not hold means one was missed: the mirror keeps it
// until the gap is filled (changes come out of order across topics) and says the reader should ask
// for the whole plan (PlanRequest). The search manager, the dashboard and tools share it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "msg/lookout_msgs.hpp"

namespace lookout::idl {

class PlanMirror {
 public:
  enum class Result {
    kApplied,  // the plan changed
    kIgnored,  // old news (a revision already held) or another request's
    kGap,      // a revision is missing: kept until it comes; ask for the whole plan
  };

  // A whole plan of `request_id`: taken when newer than the one held (or of another request, or
  // when none is held); the changes kept for later revisions then apply.
  Result on_plan(const lookout_msgs::msg::ViewPlan& plan);
  Result on_changes(const lookout_msgs::msg::ViewPlanChanges& changes);
  // Forgets everything (a new search); with a request id, only that request's plans are taken.
  void reset(std::optional<uint32_t> request_id = std::nullopt);

  bool has_plan() const { return has_plan_; }
  // The plan as of revision(): views in execution order, with their status. Only valid with
  // has_plan().
  const lookout_msgs::msg::ViewPlan& plan() const { return plan_; }
  uint32_t revision() const { return plan_.revision; }
  uint32_t request_id() const { return plan_.request_id; }
  // Changes held for revisions after a missing one: the reader should ask for the whole plan.
  bool missing_revision() const { return !held_.empty(); }
  // Grows each time a whole plan is taken, across reset() too: view positions change only then.
  uint64_t layout() const { return layout_; }
  // Position in plan().views of view `id`, if it is in the plan.
  std::optional<std::size_t> position(uint32_t view_id) const;
  // The views not dropped (pending or done), kept as changes come.
  std::size_t views_not_dropped() const { return not_dropped_; }
  // The room of `node` in the plan, -1 when no view is there.
  int room_of_node(int node) const;

  // Most changes held for missing revisions; older ones are let go (the whole plan replaces them).
  static constexpr std::size_t kMaxHeld = 256;

 private:
  void apply(const lookout_msgs::msg::ViewPlanChanges& c);
  void set_status(uint32_t view_id, uint8_t status);
  void rebuild_index();
  void apply_held();

  bool has_plan_ = false;
  std::optional<uint32_t> only_request_;
  lookout_msgs::msg::ViewPlan plan_;
  std::unordered_map<uint32_t, std::size_t> position_;
  std::unordered_map<int, int> room_of_node_;
  std::size_t not_dropped_ = 0;
  uint64_t layout_ = 0;
  // By request and base revision.
  std::map<std::pair<uint32_t, uint32_t>, lookout_msgs::msg::ViewPlanChanges> held_;
};

}  // namespace lookout::idl
