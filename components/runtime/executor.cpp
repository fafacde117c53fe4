#include "components/runtime/executor.hpp"

#include <algorithm>
#include <thread>

#include "components/runtime/logging.hpp"
#include "components/runtime/node.hpp"

namespace lookout::runtime {

Executor::Executor(std::shared_ptr<Context> context, unsigned threads)
    : context_(std::move(context)), threads_(std::max(1u, threads)), log_(make_logger("executor")) {
  waitset_ = dds_create_waitset(context_->participant());
  check_dds(waitset_, "creating the executor's waitset");
  cancel_guard_ = dds_create_guardcondition(context_->participant());
  check_dds(cancel_guard_, "creating the executor's guard condition");
  check_dds(dds_waitset_attach(waitset_, cancel_guard_, 0), "attaching the cancel guard");
  check_dds(dds_waitset_attach(waitset_, context_->shutdown_guard(), 0),
            "attaching the shutdown guard");
}

Executor::~Executor() {
  cancel();
  {
    std::lock_guard lock(nodes_mutex_);
    for (const auto& n : nodes_) n->detach_executor(cancel_guard_);
  }
  std::lock_guard lock(wait_mutex_);
  dds_delete(waitset_);
  dds_delete(cancel_guard_);
}

void Executor::add_node(std::shared_ptr<Node> node) {
  node->attach_executor(cancel_guard_);
  {
    std::lock_guard lock(nodes_mutex_);
    if (std::find(nodes_.begin(), nodes_.end(), node) == nodes_.end()) nodes_.push_back(node);
    nodes_changed_ = true;
  }
  dds_set_guardcondition(cancel_guard_, true);
}

void Executor::remove_node(const std::shared_ptr<Node>& node) {
  node->detach_executor(cancel_guard_);
  {
    std::lock_guard lock(nodes_mutex_);
    std::erase(nodes_, node);
    nodes_changed_ = true;
  }
  dds_set_guardcondition(cancel_guard_, true);
  // Wait until no thread holds the scan lock, so the node's entities are detached.
  std::lock_guard lock(wait_mutex_);
  refresh();
}

void Executor::cancel() {
  cancelled_ = true;
  dds_set_guardcondition(cancel_guard_, true);
}

// Rebuilds the cached view of nodes and executables when they changed, and re-syncs the
// waitset when that or a released entity asks for it. Called with wait_mutex_ held.
void Executor::refresh() {
  bool rebuild = false;
  {
    std::lock_guard lock(nodes_mutex_);
    if (nodes_changed_) {
      scanned_nodes_ = nodes_;
      nodes_changed_ = false;
      rebuild = true;
    }
  }
  uint64_t sum = 0;
  for (const auto& n : scanned_nodes_) sum += n->generation();
  if (rebuild || sum != generation_sum_) {
    generation_sum_ = sum;
    executables_.clear();
    for (const auto& n : scanned_nodes_) {
      const auto list = n->executables();
      executables_.insert(executables_.end(), list->begin(), list->end());
    }
    reattach_ = true;
  }
  if (reattach_.exchange(false)) sync_attachments();
}

// Attaches the wake guard of every node and the read condition of every idle entity; detaches
// what is gone. Called with wait_mutex_ held.
void Executor::sync_attachments() {
  std::set<dds_entity_t> wanted;
  for (const auto& e : executables_) {
    // A busy entity's condition stays detached (multi-threaded): its data waits for it.
    if (e->condition() && !(threads_ > 1 && e->busy)) wanted.insert(e->condition());
  }
  for (auto it = attached_.begin(); it != attached_.end();) {
    if (!wanted.count(*it)) {
      dds_waitset_detach(waitset_, *it);
      it = attached_.erase(it);
    } else {
      ++it;
    }
  }
  for (dds_entity_t c : wanted) {
    if (!attached_.count(c) && dds_waitset_attach(waitset_, c, 0) >= 0) attached_.insert(c);
  }
}

std::shared_ptr<Executable> Executor::wait_for_work(Clock::time_point deadline) {
  std::unique_lock lock(wait_mutex_);
  while (!cancelled_ && context_->ok()) {
    // Reset the guard before scanning: a wake after this point makes the wait return.
    bool triggered;
    dds_take_guardcondition(cancel_guard_, &triggered);
    refresh();

    const auto now = Clock::now();
    std::optional<Clock::time_point> next_deadline;
    const std::size_t count = executables_.size();
    for (std::size_t k = 0; k < count; ++k) {
      // Round robin, so a flooded subscription cannot starve the others.
      const auto& e = executables_[(round_robin_ + k) % count];
      if (e->busy) continue;
      if (e->ready(now)) {
        round_robin_ = (round_robin_ + k + 1) % count;
        e->busy = true;
        // With other threads waiting, a busy entity's data must not wake them again and again;
        // a single thread never waits while it runs, so it keeps the condition attached.
        if (threads_ > 1 && e->condition() && attached_.erase(e->condition())) {
          dds_waitset_detach(waitset_, e->condition());
        }
        return e;
      }
      if (auto d = e->deadline(); d && (!next_deadline || *d < *next_deadline)) next_deadline = d;
    }
    if (now >= deadline) return nullptr;
    const auto until = next_deadline ? std::min(*next_deadline, deadline) : deadline;
    dds_duration_t timeout = DDS_INFINITY;
    if (until != Clock::time_point::max()) {
      timeout = std::max<dds_duration_t>(
          0, std::chrono::duration_cast<std::chrono::nanoseconds>(until - now).count());
    }
    dds_waitset_wait(waitset_, nullptr, 0, timeout);
  }
  return nullptr;
}

void Executor::release(const std::shared_ptr<Executable>& e) {
  e->busy = false;
  // Whoever waits now rescans: this entity may have more work, and its condition is detached.
  if (threads_ > 1) {
    if (e->condition()) reattach_ = true;
    dds_set_guardcondition(cancel_guard_, true);
  }
}

void Executor::run(const std::shared_ptr<Executable>& e) {
  // A callback that throws is reported and the executor goes on: one bad message or bug in
  // one component must not take the process (and every result it holds) down.
  try {
    e->execute();
  } catch (const std::exception& ex) {
    log_->error("a callback threw: {}", ex.what());
  } catch (...) {
    log_->error("a callback threw an exception that is not a std::exception");
  }
  release(e);
}

bool Executor::spin_once(Clock::duration timeout) {
  auto e = wait_for_work(Clock::now() + timeout);
  if (!e) return false;
  run(e);
  return true;
}

bool Executor::spin_until(const std::function<bool()>& done, Clock::duration timeout) {
  cancelled_ = false;
  const auto deadline = Clock::now() + timeout;
  while (!done() && Clock::now() < deadline && context_->ok() && !cancelled_) {
    const auto left = deadline - Clock::now();
    spin_once(std::min<Clock::duration>(left, std::chrono::milliseconds(20)));
  }
  return done();
}

void Executor::worker() {
  while (!cancelled_ && context_->ok()) {
    auto e = wait_for_work(Clock::time_point::max());
    if (e) run(e);
  }
  // Wake the other workers so they see the cancellation too.
  dds_set_guardcondition(cancel_guard_, true);
}

void Executor::spin() {
  cancelled_ = false;
  std::vector<std::thread> extra;
  for (unsigned i = 1; i < threads_; ++i) extra.emplace_back([this] { worker(); });
  worker();
  for (auto& t : extra) t.join();
}

}  // namespace lookout::runtime
