// Recorder: `lookout record` as a component inside the container. It subscribes like any other
// component, so messages of its own process reach it zero-copy (the publisher serializes
// nothing for it); its own thread serializes them to CDR and writes the MCAP file, so the
// executors only queue a pointer.
//
// Parameters: topics (empty: every topic with a Lookout type), out (the .mcap file), max_size
// (megabytes, 0: no limit; recording stops there), chunk_size (KiB), queue (messages waiting to
// be written; beyond it they are dropped and counted, so a slow disk never stalls the search).
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "components/runtime/node.hpp"
#include "tools/record/mcap.hpp"

namespace lookout::record {

class Recorder : public runtime::Node {
 public:
  explicit Recorder(const runtime::NodeOptions& options);
  ~Recorder() override;

  uint64_t messages_written() const { return written_.load(); }
  uint64_t messages_dropped() const { return dropped_.load(); }

 private:
  struct Pending {
    uint16_t channel = 0;
    uint64_t log_time = 0;
    std::function<void(std::vector<uint8_t>&)> serialize;  // holds the message
  };
  void discover();
  template <class T>
  void subscribe(const std::string& topic, uint16_t channel, const runtime::QosProfile& qos);
  void enqueue(Pending p);
  void write_loop();

  std::vector<std::string> topics_;
  std::string out_;
  double max_size_mb_ = 0;
  std::size_t queue_limit_ = 0;
  mcap::WriterOptions writer_options_;
  std::unique_ptr<mcap::Writer> writer_;  // made at the first discovery; under mutex_
  dds_entity_t discovery_ = 0;
  std::map<std::string, uint16_t> schemas_;
  std::set<std::string> recorded_, skipped_;
  std::vector<std::shared_ptr<void>> subscriptions_;
  std::shared_ptr<runtime::Timer> timer_;

  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Pending> queue_;
  bool stopping_ = false;
  bool full_ = false;
  std::atomic<uint64_t> written_{0}, dropped_{0};
  double thread_cpu_s_ = 0;  // the writer thread's CPU, once it has ended
  std::thread thread_;
};

}  // namespace lookout::record
