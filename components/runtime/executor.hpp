// Executors run the callbacks of nodes: subscriptions (local and remote messages) and timers.
// They wait on a Cyclone DDS waitset: the executor's guard condition (triggered by local
// delivery to its nodes, by changes to them and by cancel), each subscription's read condition
// (remote data) and the context's shutdown guard. No DDS listener is used: DDS
// threads never run user code.
//
// The single-threaded executor runs everything on the thread that spins. The multi-threaded
// one runs up to `threads` callbacks at once; one callback of an entity at a time, so a
// subscription sees its messages in order.
#pragma once

#include <dds/dds.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <set>
#include <vector>

#include "components/runtime/context.hpp"
#include "components/runtime/executable.hpp"

namespace lookout::runtime {

class Node;

class Executor {
 public:
  // threads == 1: single-threaded; more: a multi-threaded executor with that many threads.
  explicit Executor(std::shared_ptr<Context> context, unsigned threads = 1);
  ~Executor();
  Executor(const Executor&) = delete;
  Executor& operator=(const Executor&) = delete;

  void add_node(std::shared_ptr<Node> node);
  void remove_node(const std::shared_ptr<Node>& node);

  // Runs until cancel() or the context shuts down.
  void spin();
  // Runs ready work until `done` holds or the timeout passes; returns `done()`.
  bool spin_until(const std::function<bool()>& done, Clock::duration timeout);
  // Runs at most one unit of work, waiting up to `timeout` for it; true if it ran one.
  bool spin_once(Clock::duration timeout);
  void cancel();
  unsigned threads() const { return threads_; }

 private:
  std::shared_ptr<Executable> wait_for_work(Clock::time_point deadline);
  void release(const std::shared_ptr<Executable>& e);
  void run(const std::shared_ptr<Executable>& e);
  void refresh();
  void sync_attachments();
  void worker();

  std::shared_ptr<Context> context_;
  unsigned threads_;
  std::shared_ptr<spdlog::logger> log_;
  dds_entity_t waitset_ = 0;
  dds_entity_t cancel_guard_ = 0;
  std::atomic<bool> cancelled_{false};

  std::mutex nodes_mutex_;
  std::vector<std::shared_ptr<Node>> nodes_;
  bool nodes_changed_ = true;

  // One thread at a time scans and waits on the waitset (leader/followers). What it scans is
  // cached and rebuilt only when nodes or their executables change: the wake-up path of an
  // intra-process message then allocates nothing.
  std::mutex wait_mutex_;
  std::vector<std::shared_ptr<Node>> scanned_nodes_;
  std::vector<std::shared_ptr<Executable>> executables_;
  uint64_t generation_sum_ = ~uint64_t{0};
  std::atomic<bool> reattach_{true};
  std::set<dds_entity_t> attached_;
  std::size_t round_robin_ = 0;
};

}  // namespace lookout::runtime
