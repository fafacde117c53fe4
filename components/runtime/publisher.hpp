// Publisher<T>: local subscriptions get the very buffer published (std::shared_ptr<const T>,
// no copy, no serialization); DDS gets the message only when a reader in another process is
// matched (latched topics always write, so the DDS history can serve late joiners). To DDS the
// message is written as CDR straight from the C++ message (idl/cdr.hpp), with no C sample and no
// pass of Cyclone's serializer, in a sample of the project's own sertype (serdata.hpp) that
// references the message's image data and keeps the message alive: the data is sent from where
// the message holds it, never copied into a sample.
#pragma once

#include <dds/ddsi/ddsi_serdata.h>

#include <atomic>
#include <memory>
#include <string>
#include <typeindex>
#include <vector>

#include "components/runtime/context.hpp"
#include "components/runtime/logging.hpp"
#include "components/runtime/names.hpp"
#include "components/runtime/qos.hpp"
#include "components/runtime/serdata.hpp"
#include "idl/cdr.hpp"
#include "idl/type_support.hpp"

namespace lookout::runtime {

// A Cyclone sample of `sertype` holding `m` as CDR written straight from the message
// (idl::write_cdr). Of the project's sertype (Context::writer_topic), it references `m`'s image
// data and keeps `owner` (which holds `m`; a copy of `m` when null) alive; of any other (the idlc
// type's, as tests and tools have it), the pieces are copied into it, and Cyclone checks them as it
// checks what arrives (null when it refuses them). The caller owns the reference (dds_writecdr
// takes it).
template <idl::Message T>
ddsi_serdata* serdata_of(const ddsi_sertype* sertype, const T& m,
                         std::shared_ptr<const void> owner = nullptr) {
  if (is_cdr_sertype(sertype)) {
    if (!owner) {
      auto copy = std::make_shared<const T>(m);
      return serdata_of(sertype, *copy, copy);
    }
    idl::CdrWriter w;
    idl::write_cdr(m, w);
    return new_cdr_serdata(sertype, std::move(w), std::move(owner));
  }
  idl::CdrWriter w;
  idl::write_cdr(m, w);
  std::vector<ddsrt_iovec_t> pieces;
  w.for_each_piece([&](const uint8_t* p, std::size_t n) {
    ddsrt_iovec_t v;
    v.iov_base = const_cast<uint8_t*>(p);
    v.iov_len = static_cast<ddsrt_iov_len_t>(n);
    pieces.push_back(v);
  });
  return ddsi_serdata_from_ser_iov(
      sertype, SDK_DATA, static_cast<ddsrt_msg_iovlen_t>(pieces.size()), pieces.data(), w.size());
}

template <class T>
class Publisher {
  using TS = idl::TypeSupport<T>;

 public:
  Publisher(std::shared_ptr<Context> context, std::string topic, QosProfile qos)
      : context_(std::move(context)), topic_(std::move(topic)), qos_(qos) {
    dds_qos_t* q = qos_.to_dds();
    topic_entity_ = context_->writer_topic(dds_topic_name(topic_), TS::descriptor(), &sertype_);
    writer_ = dds_create_writer(context_->participant(), topic_entity_, q, nullptr);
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
    if (qos_.transient_local() || remote_subscription_count() > 0) write_dds(std::move(message));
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
  void write_dds(std::shared_ptr<const T> message) {
    ddsi_serdata* sd = serdata_of(sertype_, *message, message);
    if (sd == nullptr) {
      refused_log_.warn(*context_->logger(),
                        "Cyclone refused a {} sample written for '{}': not sent", TS::kRosName,
                        topic_);
      return;
    }
    if (dds_writecdr(writer_, sd) >= 0) dds_writes_.fetch_add(1);  // takes the reference
  }

  std::shared_ptr<Context> context_;
  std::string topic_;
  QosProfile qos_;
  dds_entity_t topic_entity_ = 0;
  dds_entity_t writer_ = 0;
  const ddsi_sertype* sertype_ = nullptr;  // the topic's, which keeps it
  std::atomic<uint64_t> dds_writes_{0};
  RateLimitedLog refused_log_;
};

}  // namespace lookout::runtime
