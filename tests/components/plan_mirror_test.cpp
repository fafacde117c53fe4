// A reader's copy of the plan (idl/plan_mirror.hpp): changes apply against the revision they
// name, a missed revision is detected and the changes after it are kept until it comes, old news
// and other requests' changes are ignored, and a whole plan replaces what was held.
#include "idl/plan_mirror.hpp"

#include <gtest/gtest.h>

using lookout::idl::PlanMirror;
using namespace lookout_msgs::msg;

namespace {

ViewPlan plan(uint32_t request, uint32_t revision, std::size_t views) {
  ViewPlan p;
  p.request_id = request;
  p.revision = revision;
  for (std::size_t i = 0; i < views; ++i) {
    PlannedView v;
    v.view_id = static_cast<uint32_t>(10 + i);
    v.node_id = static_cast<int32_t>(i / 2);
    v.room_id = 3;
    v.objects = {"book", "cup"};
    p.views.push_back(v);
  }
  return p;
}

ViewPlanChanges done(uint32_t request, uint32_t base, uint32_t view) {
  ViewPlanChanges c;
  c.request_id = request;
  c.base_revision = base;
  c.revision = base + 1;
  c.done_views = {view};
  return c;
}

uint8_t status(const PlanMirror& m, uint32_t view) {
  return m.plan().views.at(*m.position(view)).status;
}

}  // namespace

TEST(PlanMirror, AppliesChangesInOrder) {
  PlanMirror m;
  ASSERT_EQ(m.on_plan(plan(1, 0, 4)), PlanMirror::Result::kApplied);
  EXPECT_EQ(m.on_changes(done(1, 0, 10)), PlanMirror::Result::kApplied);
  ViewPlanChanges c;
  c.request_id = 1;
  c.base_revision = 1;
  c.revision = 2;
  c.dropped_views = {12};
  PlannedView changed = m.plan().views[1];
  changed.objects = {"cup"};
  c.changed_views = {changed};
  EXPECT_EQ(m.on_changes(c), PlanMirror::Result::kApplied);
  EXPECT_EQ(m.revision(), 2u);
  EXPECT_EQ(status(m, 10), PlannedView::DONE);
  EXPECT_EQ(status(m, 12), PlannedView::DROPPED);
  EXPECT_EQ(m.plan().views[1].objects, std::vector<std::string>{"cup"});
  EXPECT_EQ(m.views_not_dropped(), 3u);
  EXPECT_EQ(m.room_of_node(1), 3);
  EXPECT_EQ(m.room_of_node(7), -1);
  EXPECT_FALSE(m.missing_revision());
}

TEST(PlanMirror, AMissedRevisionIsDetectedAndFilledLater) {
  PlanMirror m;
  m.on_plan(plan(1, 0, 4));
  // Revision 1 is lost or late: 2 and 3 wait for it.
  EXPECT_EQ(m.on_changes(done(1, 1, 11)), PlanMirror::Result::kGap);
  EXPECT_EQ(m.on_changes(done(1, 2, 12)), PlanMirror::Result::kGap);
  EXPECT_TRUE(m.missing_revision());
  EXPECT_EQ(m.revision(), 0u);
  EXPECT_EQ(status(m, 11), PlannedView::PENDING);
  EXPECT_EQ(m.on_changes(done(1, 0, 10)), PlanMirror::Result::kApplied);
  EXPECT_EQ(m.revision(), 3u);
  EXPECT_FALSE(m.missing_revision());
  for (uint32_t v : {10u, 11u, 12u}) EXPECT_EQ(status(m, v), PlannedView::DONE) << v;
  EXPECT_EQ(status(m, 13), PlannedView::PENDING);
}

TEST(PlanMirror, AWholePlanHealsAGapAndTheChangesAfterItApply) {
  PlanMirror m;
  m.on_plan(plan(1, 0, 4));
  EXPECT_EQ(m.on_changes(done(1, 4, 13)), PlanMirror::Result::kGap);
  EXPECT_EQ(m.on_changes(done(1, 2, 11)), PlanMirror::Result::kGap);
  ViewPlan whole = plan(1, 4, 4);
  whole.views[0].status = PlannedView::DONE;
  const uint64_t layout = m.layout();
  EXPECT_EQ(m.on_plan(whole), PlanMirror::Result::kApplied);
  EXPECT_GT(m.layout(), layout);
  // The change against revision 4 applies; the one against 2 is older than the plan.
  EXPECT_EQ(m.revision(), 5u);
  EXPECT_FALSE(m.missing_revision());
  EXPECT_EQ(status(m, 10), PlannedView::DONE);
  EXPECT_EQ(status(m, 11), PlannedView::PENDING);
  EXPECT_EQ(status(m, 13), PlannedView::DONE);
}

TEST(PlanMirror, ChangesBeforeTheirPlanWaitForIt) {
  PlanMirror m;
  EXPECT_EQ(m.on_changes(done(1, 0, 10)), PlanMirror::Result::kGap);
  EXPECT_TRUE(m.missing_revision());
  m.on_plan(plan(1, 0, 2));
  EXPECT_EQ(m.revision(), 1u);
  EXPECT_EQ(status(m, 10), PlannedView::DONE);
}

// A new search's first plan is a new layout, though the mirror was reset in between: cursors a
// reader kept over the last search's plan are not taken for cursors over this one.
TEST(PlanMirror, ANewSearchsPlanIsANewLayout) {
  PlanMirror m;
  m.reset(1);
  m.on_plan(plan(1, 0, 3));
  const uint64_t first = m.layout();
  m.reset(2);
  EXPECT_FALSE(m.has_plan());
  m.on_plan(plan(2, 0, 3));
  EXPECT_NE(m.layout(), first);
}

TEST(PlanMirror, OldNewsAndOtherRequestsAreIgnored) {
  PlanMirror m;
  m.reset(1);
  EXPECT_EQ(m.on_plan(plan(2, 0, 2)), PlanMirror::Result::kIgnored);
  EXPECT_FALSE(m.has_plan());
  m.on_plan(plan(1, 3, 2));
  EXPECT_EQ(m.on_plan(plan(1, 2, 2)), PlanMirror::Result::kIgnored);
  EXPECT_EQ(m.on_changes(done(1, 1, 10)), PlanMirror::Result::kIgnored);
  EXPECT_EQ(m.on_changes(done(2, 3, 10)), PlanMirror::Result::kIgnored);
  EXPECT_EQ(status(m, 10), PlannedView::PENDING);
  // A searched view stays done when a later change drops it.
  m.on_changes(done(1, 3, 10));
  ViewPlanChanges drop;
  drop.request_id = 1;
  drop.base_revision = 4;
  drop.revision = 5;
  drop.dropped_views = {10, 11};
  m.on_changes(drop);
  EXPECT_EQ(status(m, 10), PlannedView::DONE);
  EXPECT_EQ(status(m, 11), PlannedView::DROPPED);
}
