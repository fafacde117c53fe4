// Subscription<T>: receives messages published in this process as the very buffer the
// publisher made (std::shared_ptr<const T>), and messages from other processes through a DDS
// reader that ignores this process's own writers. Samples from outside are validated first;
// an invalid one is dropped with a rate-limited warning and never reaches the callback.
//
// Size limit: a sample from outside is taken serialized (dds_takecdr) and refused by its CDR size
// (SubscriptionOptions::max_sample_bytes) before it is deserialized, so an oversized one costs
// nothing more. An accepted one is read from Cyclone's buffer straight into the C++ message
// (idl/cdr.hpp), with no C sample in between; one that is not XCDR1 is dropped as invalid. What it
// still costs is Cyclone's own reassembled copy of it (the serdata, made on receipt, before any
// reader sees it); only the domain-wide Internal/MaxSampleSize of the Cyclone configuration refuses
// samples before that, at their first fragment (config/cyclonedds_loopback.xml sets it). Samples
// published in this process are delivered as the publisher's buffer: nothing is allocated for them,
// no limit applies.
#pragma once

#include <dds/ddsi/ddsi_serdata.h>
#include <spdlog/spdlog.h>

#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <type_traits>
#include <variant>

#include "components/runtime/context.hpp"
#include "components/runtime/executable.hpp"
#include "components/runtime/logging.hpp"
#include "components/runtime/names.hpp"
#include "components/runtime/qos.hpp"
#include "idl/cdr.hpp"
#include "idl/type_support.hpp"
#include "idl/validation.hpp"

namespace lookout::runtime {

// A received sample (`size` bytes of CDR, as ddsi_serdata_size gives) read from Cyclone's buffer
// straight into the message, one copy of an image's data. Only XCDR1 is read (what ROS 2 and this
// project write); any other encoding is refused, naming it, never handed to Cyclone's own
// deserializer, which reads past a truncated XCDR2 sample (docs/RELIABILITY.md). Returns what is
// wrong, or nothing.
template <class T>
std::string read_serdata(ddsi_serdata* sd, std::size_t size, T& m) {
  ddsrt_iovec_t ref{};
  ddsi_serdata* held = ddsi_serdata_to_ser_ref(sd, 0, size, &ref);
  if (held == nullptr) return "its CDR could not be read";
  std::string problem;
  try {
    idl::read_cdr(static_cast<const uint8_t*>(ref.iov_base), ref.iov_len, m);
  } catch (const idl::CdrError& e) {
    problem = e.what();
  }
  ddsi_serdata_to_ser_unref(held, &ref);
  return problem;
}

struct SubscriptionOptions {
  // Samples from other processes larger than this, serialized (CDR bytes), are refused before they
  // are deserialized, with a rate-limited warning. 0: the type's default
  // (idl::default_max_sample_bytes<T>(): 64 MiB for images and maps, 8 MiB otherwise).
  std::size_t max_sample_bytes = 0;
};

template <class T>
class Subscription : public Executable, public IntraProcessSink {
  using TS = idl::TypeSupport<T>;

 public:
  // Zero-copy: the callback shares the published buffer.
  using SharedCallback = std::function<void(std::shared_ptr<const T>)>;
  // Ownership: the callback may modify the message; a local message is copied for it.
  using UniqueCallback = std::function<void(std::unique_ptr<T>)>;
  using RefCallback = std::function<void(const T&)>;
  using Callback = std::variant<SharedCallback, UniqueCallback, RefCallback>;

  Subscription(std::shared_ptr<Context> context, std::string topic, QosProfile qos,
               Callback callback, std::shared_ptr<spdlog::logger> logger,
               const SubscriptionOptions& options = {})
      : context_(std::move(context)),
        topic_(std::move(topic)),
        qos_(qos),
        callback_(std::move(callback)),
        logger_(std::move(logger)),
        max_sample_bytes_(options.max_sample_bytes > 0 ? options.max_sample_bytes
                                                       : idl::default_max_sample_bytes<T>()),
        incompatible_(new IncompatibleQos{topic_, qos_, logger_}) {
    dds_qos_t* q = qos_.to_dds();
    dds_listener_t* listener = dds_create_listener(incompatible_.get());
    dds_lset_requested_incompatible_qos(listener, &Subscription::on_incompatible_qos);
    reader_ =
        dds_create_reader(context_->participant(),
                          context_->topic(dds_topic_name(topic_), TS::descriptor()), q, listener);
    dds_delete_listener(listener);
    dds_delete_qos(q);
    check_dds(reader_, "creating a DDS reader for '" + topic_ + "'");
    condition_ = dds_create_readcondition(reader_, DDS_ANY_STATE);
    check_dds(condition_, "creating a read condition for '" + topic_ + "'");
  }
  // Registration needs shared_from_this-like ownership: the node calls it once owned.
  void connect(const std::shared_ptr<Subscription>& self) {
    context_->add_local_subscription(topic_, typeid(T), self, qos_);
  }
  ~Subscription() override {
    context_->remove_local_subscription(topic_, this);
    dds_delete(reader_);
  }

  void deliver(const std::shared_ptr<const void>& message) override {
    {
      std::lock_guard lock(mutex_);
      queue_.push_back(std::static_pointer_cast<const T>(message));
      if (qos_.history == History::kKeepLast &&
          queue_.size() > static_cast<std::size_t>(qos_.depth)) {
        queue_.pop_front();
        ++dropped_;
      }
    }
    if (wake) wake();
  }

  bool ready(Clock::time_point) override {
    {
      std::lock_guard lock(mutex_);
      if (!queue_.empty()) return true;
    }
    return dds_triggered(condition_) > 0;
  }

  void execute() override {
    std::shared_ptr<const T> local;
    {
      std::lock_guard lock(mutex_);
      if (!queue_.empty()) {
        local = std::move(queue_.front());
        queue_.pop_front();
      }
    }
    if (local) {
      dispatch_local(std::move(local));
      return;
    }
    take_remote();
  }

  dds_entity_t condition() const override { return condition_; }
  const std::string& topic_name() const { return topic_; }
  const QosProfile& qos() const { return qos_; }
  // Writers in other processes matched by DDS.
  std::size_t remote_publisher_count() const {
    dds_subscription_matched_status_t st{};
    if (dds_get_subscription_matched_status(reader_, &st) < 0) return 0;
    return st.current_count;
  }
  // Samples from outside dropped as invalid, and refused as larger than max_sample_bytes().
  uint64_t rejected_count() const { return rejected_.load(); }
  uint64_t oversized_count() const { return oversized_.load(); }
  std::size_t max_sample_bytes() const { return max_sample_bytes_; }
  // Publishers in other processes whose QoS does not match this subscription's (each warned of).
  uint64_t incompatible_remote_count() const { return incompatible_->count.load(); }
  uint64_t dropped_count() const {
    std::lock_guard lock(mutex_);
    return dropped_;
  }

 private:
  void dispatch_local(std::shared_ptr<const T> m) {
    std::visit(
        [&](auto& cb) {
          using CB = std::decay_t<decltype(cb)>;
          if constexpr (std::is_same_v<CB, SharedCallback>) {
            cb(std::move(m));
          } else if constexpr (std::is_same_v<CB, UniqueCallback>) {
            cb(std::make_unique<T>(*m));
          } else {
            cb(*m);
          }
        },
        callback_);
  }

  // What Cyclone's listener thread needs to warn of a publisher in another process that does
  // not match: DDS does not deliver its samples, and without this nobody would say so.
  struct IncompatibleQos {
    std::string topic;
    QosProfile qos;
    std::shared_ptr<spdlog::logger> logger;
    std::atomic<uint64_t> count{0};
  };
  static void on_incompatible_qos(dds_entity_t, const dds_requested_incompatible_qos_status_t st,
                                  void* arg) {
    auto* s = static_cast<IncompatibleQos*>(arg);
    if (st.total_count_change <= 0) return;
    s->count.fetch_add(static_cast<uint64_t>(st.total_count_change));
    std::string offered;
    if (st.last_policy_id == DDS_RELIABILITY_QOS_POLICY_ID) {
      offered = "best_effort (reliability)";
    } else if (st.last_policy_id == DDS_DURABILITY_QOS_POLICY_ID) {
      offered = "volatile (durability)";
    } else {
      offered =
          "an incompatible QoS policy (DDS policy id " + std::to_string(st.last_policy_id) + ")";
    }
    s->logger->warn(
        "incompatible QoS on '{}': a subscription requesting {} gets nothing from a publisher "
        "in another process offering {} ({} such publisher(s) so far)",
        s->topic, s->qos.describe(), offered, st.total_count);
  }

  struct SerdataRef {
    ddsi_serdata* d = nullptr;
    ~SerdataRef() {
      if (d) ddsi_serdata_unref(d);
    }
  };

  void take_remote() {
    SerdataRef sd;
    dds_sample_info_t info[1];
    const dds_return_t n = dds_takecdr(reader_, &sd.d, 1, info, DDS_ANY_STATE);
    if (n <= 0) return;
    // Disposal or unregistration: nothing for the callback.
    if (!info[0].valid_data) return;
    const std::size_t size = ddsi_serdata_size(sd.d);
    if (size > max_sample_bytes_) {
      const uint64_t count = oversized_.fetch_add(1) + 1;
      oversize_log_.warn(*logger_,
                         "refused a {} sample on '{}' of {} bytes: the limit is {} bytes ({} "
                         "refused on this topic so far)",
                         TS::kRosName, topic_, size, max_sample_bytes_, count);
      return;
    }
    auto m = std::make_unique<T>();
    std::string problem = read_serdata(sd.d, size, *m);
    if (problem.empty()) problem = idl::validate(*m);
    if (!problem.empty()) {
      rejected_.fetch_add(1);
      reject_log_.warn(*logger_, "dropped an invalid {} sample on '{}': {}", TS::kRosName, topic_,
                       problem);
      return;
    }
    std::visit(
        [&](auto& cb) {
          using CB = std::decay_t<decltype(cb)>;
          if constexpr (std::is_same_v<CB, SharedCallback>) {
            cb(std::shared_ptr<const T>(std::move(m)));
          } else if constexpr (std::is_same_v<CB, UniqueCallback>) {
            cb(std::move(m));
          } else {
            cb(*m);
          }
        },
        callback_);
  }

  std::shared_ptr<Context> context_;
  std::string topic_;
  QosProfile qos_;
  Callback callback_;
  std::shared_ptr<spdlog::logger> logger_;
  dds_entity_t reader_ = 0;
  dds_entity_t condition_ = 0;
  mutable std::mutex mutex_;
  std::deque<std::shared_ptr<const T>> queue_;
  uint64_t dropped_ = 0;
  std::size_t max_sample_bytes_;
  // Used by the reader's listener; freed after the destructor has deleted the reader.
  std::unique_ptr<IncompatibleQos> incompatible_;
  std::atomic<uint64_t> rejected_{0};
  std::atomic<uint64_t> oversized_{0};
  RateLimitedLog reject_log_;
  // At most one line per topic every 5 s; each names how many were refused so far.
  RateLimitedLog oversize_log_{5.0};
};

}  // namespace lookout::runtime
