// Per done view, what the planner sends and the search manager does with it, against the plan's
// size: before issue 25 the planner sent the whole plan (every view) and the manager copied it and
// scanned it for the next view; now a change of one id is applied to the reader's copy
// (idl/plan_mirror.hpp) and a cursor moves on. Views as the planner makes them (node, pan, tilt,
// two objects, reach).
#include <benchmark/benchmark.h>

#include "idl/plan_mirror.hpp"

using namespace lookout_msgs::msg;

namespace {

ViewPlan make_plan(std::size_t n) {
  ViewPlan p;
  p.request_id = 1;
  p.planner = "octomap";
  for (std::size_t i = 0; i < n; ++i) {
    PlannedView v;
    v.view_id = static_cast<uint32_t>(i);
    v.node_id = static_cast<int32_t>(i / 8);
    v.room_id = static_cast<int32_t>(i / 80);
    v.pan = 0.1 * static_cast<double>(i % 8);
    v.objects = {"book", "cup"};
    v.reach = {3.5, 4.0};
    v.covered_pairs = 12;
    p.views.push_back(v);
  }
  return p;
}

// Before: the planner's whole plan per done view; the manager's copy, its scan for the first
// pending view and its count of views not dropped.
void BM_DoneView_WholePlan(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  ViewPlan planner = make_plan(n);
  ViewPlan manager;
  std::size_t done = 0;
  for (auto _ : state) {
    planner.views[done % n].status = PlannedView::DONE;
    ++planner.revision;
    ViewPlan sent = planner;  // publish_plan built every view
    manager = sent;           // on_plan: plan_ = plan
    std::size_t next = 0, total = 0;
    while (next < n && manager.views[next].status != PlannedView::PENDING) ++next;
    for (const auto& v : manager.views) total += v.status != PlannedView::DROPPED;
    benchmark::DoNotOptimize(next);
    benchmark::DoNotOptimize(total);
    if (++done % n == 0) {
      state.PauseTiming();
      planner = make_plan(n);
      state.ResumeTiming();
    }
  }
}

// After: a change of one id, applied to the manager's copy; the cursor moves on.
void BM_DoneView_Changes(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  lookout::idl::PlanMirror manager;
  manager.on_plan(make_plan(n));
  std::size_t done = 0, cursor = 0;
  uint32_t revision = 0;
  for (auto _ : state) {
    ViewPlanChanges c;  // what the planner sends
    c.request_id = 1;
    c.base_revision = revision;
    c.revision = ++revision;
    c.done_views = {static_cast<uint32_t>(done % n)};
    manager.on_changes(c);
    const auto& views = manager.plan().views;
    while (cursor < n && views[cursor].status != PlannedView::PENDING) ++cursor;
    benchmark::DoNotOptimize(cursor);
    benchmark::DoNotOptimize(manager.views_not_dropped());
    if (++done % n == 0) {
      state.PauseTiming();
      manager.reset();
      manager.on_plan(make_plan(n));
      revision = 0;
      cursor = 0;
      state.ResumeTiming();
    }
  }
}

BENCHMARK(BM_DoneView_WholePlan)->Arg(100)->Arg(1000)->Arg(10000);
BENCHMARK(BM_DoneView_Changes)->Arg(100)->Arg(1000)->Arg(10000);

}  // namespace

BENCHMARK_MAIN();
