// Publisher<T>: local subscriptions get the very buffer published (std::shared_ptr<const T>,
// no copy, no serialization); DDS gets the message only when a reader in another process is
// matched (latched topics always write, so the DDS history can serve late joiners).
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <typeindex>

#include "components/runtime/context.hpp"
#include "components/runtime/names.hpp"
#include "components/runtime/qos.hpp"
#include "idl/type_support.hpp"

namespace lookout::runtime {

template <class T>
class Publisher {
  using TS = idl::TypeSupport<T>;

 public:
  Publisher(std::shared_ptr<Context> context, std::string topic, QosProfile qos)
      : context_(std::move(context)), topic_(std::move(topic)), qos_(qos) {
    dds_qos_t* q = qos_.to_dds();
    writer_ =
        dds_create_writer(context_->participant(),
                          context_->topic(dds_topic_name(topic_), TS::descriptor()), q, nullptr);
    dds_delete_qos(q);
    check_dds(writer_, "creating a DDS writer for '" + topic_ + "'");
    context_->add_local_publisher(topic_, typeid(T), this, qos_);
  }
  ~Publisher() {
    context_->remove_local_publisher(topic_, this);
    dds_delete(writer_);
  }
  Publisher(const Publisher&) = delete;
  Publisher& operator=(const Publisher&) = delete;

  void publish(std::shared_ptr<const T> message) {
    if (!message) return;
    // Local delivery first: it is the fast path, and must not wait for serialization.
    context_->publish_local(topic_, this, message);
    if (qos_.transient_local() || remote_subscription_count() > 0) write_dds(*message);
  }
  void publish(std::unique_ptr<T> message) {
    publish(std::shared_ptr<const T>(std::move(message)));
  }
  void publish(T&& message) { publish(std::make_shared<const T>(std::move(message))); }
  // Copies the message once; prefer the unique_ptr or shared_ptr overloads for large ones.
  void publish(const T& message) { publish(std::make_shared<const T>(message)); }

  // Readers in other processes matched by DDS (this process's own readers are ignored).
  std::size_t remote_subscription_count() const {
    dds_publication_matched_status_t st{};
    if (dds_get_publication_matched_status(writer_, &st) < 0) return 0;
    return st.current_count;
  }
  // Readers in other processes ever matched: it grows when one joins, or comes back.
  std::size_t remote_subscriptions_ever() const {
    dds_publication_matched_status_t st{};
    if (dds_get_publication_matched_status(writer_, &st) < 0) return 0;
    return st.total_count;
  }
  std::size_t local_subscription_count() const {
    return context_->local_subscription_count(topic_);
  }
  std::size_t subscription_count() const {
    return local_subscription_count() + remote_subscription_count();
  }
  // How many samples this publisher serialized onto DDS: tests prove "no reader, no copy".
  uint64_t dds_write_count() const { return dds_writes_.load(); }
  const std::string& topic_name() const { return topic_; }
  const QosProfile& qos() const { return qos_; }

 private:
  void write_dds(const T& message) {
    typename TS::CType c{};
    idl::BorrowArena arena;
    TS::to_c(message, c, arena);
    if (dds_write(writer_, &c) >= 0) dds_writes_.fetch_add(1);
  }

  std::shared_ptr<Context> context_;
  std::string topic_;
  QosProfile qos_;
  dds_entity_t writer_ = 0;
  std::atomic<uint64_t> dds_writes_{0};
};

}  // namespace lookout::runtime
