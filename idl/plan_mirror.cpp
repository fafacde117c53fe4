#include "idl/plan_mirror.hpp"

namespace lookout::idl {

using lookout_msgs::msg::PlannedView;

void PlanMirror::reset(std::optional<uint32_t> request_id) {
  // The layout counts on: a reader's cursors over the last search's plan must not pass for
  // cursors over the next one's (the next search's first plan had the same layout, 1, and a
  // search manager asked a second time found every view already passed over).
  const uint64_t layout = layout_;
  *this = PlanMirror{};
  layout_ = layout;
  only_request_ = request_id;
}

std::optional<std::size_t> PlanMirror::position(uint32_t view_id) const {
  const auto it = position_.find(view_id);
  if (it == position_.end()) return std::nullopt;
  return it->second;
}

int PlanMirror::room_of_node(int node) const {
  const auto it = room_of_node_.find(node);
  return it == room_of_node_.end() ? -1 : it->second;
}

void PlanMirror::rebuild_index() {
  position_.clear();
  room_of_node_.clear();
  not_dropped_ = 0;
  for (std::size_t i = 0; i < plan_.views.size(); ++i) {
    const PlannedView& v = plan_.views[i];
    position_[v.view_id] = i;
    room_of_node_[v.node_id] = v.room_id;
    not_dropped_ += v.status != PlannedView::DROPPED;
  }
  ++layout_;
}

PlanMirror::Result PlanMirror::on_plan(const lookout_msgs::msg::ViewPlan& p) {
  if (only_request_ && p.request_id != *only_request_) return Result::kIgnored;
  if (has_plan_ && p.request_id == plan_.request_id && p.revision <= plan_.revision)
    return Result::kIgnored;
  plan_ = p;
  has_plan_ = true;
  rebuild_index();
  // What is held for this plan's revision or earlier, or for another request, is of no use now.
  std::erase_if(held_, [&](const auto& h) {
    return h.first.first != p.request_id || h.first.second < p.revision;
  });
  apply_held();
  return Result::kApplied;
}

PlanMirror::Result PlanMirror::on_changes(const lookout_msgs::msg::ViewPlanChanges& c) {
  if (only_request_ && c.request_id != *only_request_) return Result::kIgnored;
  const bool same_request = has_plan_ && c.request_id == plan_.request_id;
  if (same_request && c.revision <= plan_.revision) return Result::kIgnored;
  if (same_request && c.base_revision == plan_.revision) {
    apply(c);
    apply_held();
    return Result::kApplied;
  }
  // Ahead of what is held, or of a request whose plan has not come: keep it for later.
  held_[{c.request_id, c.base_revision}] = c;
  while (held_.size() > kMaxHeld) held_.erase(held_.begin());
  return Result::kGap;
}

void PlanMirror::apply_held() {
  for (auto it = held_.find({plan_.request_id, plan_.revision}); it != held_.end();
       it = held_.find({plan_.request_id, plan_.revision})) {
    const lookout_msgs::msg::ViewPlanChanges c = std::move(it->second);
    held_.erase(it);
    apply(c);
  }
  std::erase_if(held_, [&](const auto& h) {
    return h.first.first == plan_.request_id && h.first.second < plan_.revision;
  });
}

void PlanMirror::set_status(uint32_t view_id, uint8_t status) {
  const auto it = position_.find(view_id);
  if (it == position_.end()) return;
  uint8_t& s = plan_.views[it->second].status;
  not_dropped_ -= s != PlannedView::DROPPED;
  s = status;
  not_dropped_ += s != PlannedView::DROPPED;
}

void PlanMirror::apply(const lookout_msgs::msg::ViewPlanChanges& c) {
  for (uint32_t id : c.done_views) set_status(id, PlannedView::DONE);
  for (uint32_t id : c.dropped_views) {
    // A searched view stays done even when a later find leaves it nothing to look for.
    const auto at = position(id);
    if (at && plan_.views[*at].status != PlannedView::DONE) set_status(id, PlannedView::DROPPED);
  }
  for (const PlannedView& v : c.changed_views) {
    const auto at = position(v.view_id);
    if (!at) continue;
    set_status(v.view_id, v.status);
    plan_.views[*at] = v;
  }
  plan_.revision = c.revision;
  plan_.header = c.header;
}

}  // namespace lookout::idl
