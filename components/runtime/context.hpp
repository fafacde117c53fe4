// The process's view of the system: one DDS participant per process and domain, the
// intra-process topic table that makes in-process delivery zero-copy, and shutdown.
#pragma once

#include <dds/dds.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <typeindex>
#include <vector>

#include "components/runtime/qos.hpp"

struct ddsi_sertype;

namespace spdlog {
class logger;
}

namespace lookout::runtime {

struct ContextOptions {
  // Negative: $LOOKOUT_DOMAIN_ID, else $ROS_DOMAIN_ID, else 0.
  int32_t domain_id = -1;
};

// A local subscription as the intra-process table sees it: something to hand a message to.
class IntraProcessSink {
 public:
  virtual ~IntraProcessSink() = default;
  virtual void deliver(const std::shared_ptr<const void>& message) = 0;
};

class Context : public std::enable_shared_from_this<Context> {
 public:
  static std::shared_ptr<Context> create(const ContextOptions& options = {});
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  int32_t domain_id() const { return domain_id_; }
  // Created on first use, so a process that never leaves itself pays nothing for DDS.
  dds_entity_t participant();
  // One DDS topic per (name, type) and participant.
  dds_entity_t topic(const std::string& dds_name, const dds_topic_descriptor_t* descriptor);
  // The topic a Publisher writes with: the same name and type name, but the project's own sertype
  // (components/runtime/serdata.hpp), whose samples reference the message; `*sertype` is set to
  // it. One per (name, type) and participant.
  dds_entity_t writer_topic(const std::string& dds_name, const dds_topic_descriptor_t* descriptor,
                            const ddsi_sertype** sertype);

  // Intra-process table. A topic keeps one C++ type; a second type is an error naming both.
  // Publishers and subscriptions match as DDS matches them (incompatible_policies): a pair that
  // does not is warned about once, naming the topic and both QoS, and gets nothing.
  void add_local_publisher(const std::string& topic, std::type_index type, const void* publisher,
                           const QosProfile& qos);
  void remove_local_publisher(const std::string& topic, const void* publisher);
  // Registers a sink and, when it asks for transient local, hands it the latched samples of the
  // topic's publishers it matches.
  void add_local_subscription(const std::string& topic, std::type_index type,
                              const std::shared_ptr<IntraProcessSink>& sink, const QosProfile& qos);
  void remove_local_subscription(const std::string& topic, const IntraProcessSink* sink);
  // Delivers to every local subscription of the topic that matches the publisher; returns how
  // many got it.
  std::size_t publish_local(const std::string& topic, const void* publisher,
                            const std::shared_ptr<const void>& message);
  std::size_t local_subscription_count(const std::string& topic) const;
  // Publisher and subscription pairs of this process that did not match (each warned about).
  uint64_t incompatible_qos_count() const { return incompatible_qos_.load(); }
  // Where the context warns (logger "runtime").
  const std::shared_ptr<spdlog::logger>& logger() const { return logger_; }

  // Shutdown: ends every executor's spin. Signal handlers call it through a watcher thread.
  void shutdown();
  bool ok() const { return !shutdown_.load(); }
  // Guard condition that triggers on shutdown; executors attach it to their waitsets.
  dds_entity_t shutdown_guard();
  void on_shutdown(std::function<void()> callback);

 private:
  explicit Context(int32_t domain_id);

  struct LocalPublisher {
    const void* id;
    QosProfile qos;
    std::size_t depth;
    std::vector<std::shared_ptr<const void>> last;  // ring of the last `depth` samples
  };
  struct LocalSink {
    // Weak: a subscription holds the context, so a strong reference here would be a cycle.
    std::weak_ptr<IntraProcessSink> sink;
    const IntraProcessSink* id;
    QosProfile qos;
  };
  struct LocalTopic {
    std::type_index type = typeid(void);
    std::vector<LocalPublisher> publishers;
    std::vector<LocalSink> sinks;
    // Snapshot of `sinks` that publish_local can use without holding the lock while delivering.
    std::shared_ptr<const std::vector<LocalSink>> snapshot;
  };
  LocalTopic& local_topic(const std::string& topic, std::type_index type);
  void refresh_snapshot(LocalTopic& t);
  // Counts a pair that does not match and says why; returns whether they match.
  bool check_match(const std::string& topic, const QosProfile& offered, const QosProfile& requested,
                   std::vector<std::string>& warnings);

  int32_t domain_id_;
  std::mutex dds_mutex_;
  dds_entity_t participant_ = 0;
  dds_entity_t shutdown_guard_ = 0;
  std::map<std::pair<std::string, std::string>, dds_entity_t> topics_;
  struct WriterTopic {
    dds_entity_t topic;
    const ddsi_sertype* sertype;
  };
  std::map<std::pair<std::string, std::string>, WriterTopic> writer_topics_;

  mutable std::mutex local_mutex_;
  std::map<std::string, LocalTopic> local_topics_;
  std::atomic<uint64_t> incompatible_qos_{0};
  std::shared_ptr<spdlog::logger> logger_;

  std::atomic<bool> shutdown_{false};
  std::mutex shutdown_mutex_;
  std::vector<std::function<void()>> shutdown_callbacks_;
};

// SIGINT and SIGTERM shut the context down (once; a second signal exits at once).
void install_signal_handlers(const std::shared_ptr<Context>& context);

// Raises a DDS error return code as std::runtime_error naming what failed.
dds_return_t check_dds(dds_return_t rc, const std::string& what);

}  // namespace lookout::runtime
