// What `lookout record` and `lookout play` share on the DDS side: the writers DDS has discovered
// (as `lookout topic list` sees them) and their QoS in rosbag2's `offered_qos_profiles` form.
#pragma once

#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "components/runtime/qos.hpp"
#include "idl/type_support.hpp"

namespace lookout::bag {

// One writer's QoS, in the terms of a ROS 2 QoS profile.
struct WriterQos {
  bool reliable = false;
  bool transient_local = false;
  bool keep_all = false;
  bool history_known = false;  // discovery does not always carry a writer's history
  int32_t depth = 0;
  dds_duration_t deadline = DDS_INFINITY;
  dds_duration_t lifespan = DDS_INFINITY;
  bool liveliness_manual = false;
  dds_duration_t lease = DDS_INFINITY;
};

struct DiscoveredTopic {
  std::string topic;      // ROS name: /camera/image_raw
  std::string type_name;  // DDS type name
  std::vector<WriterQos> writers;
};

// Every alive writer on a ROS topic (rt/...) that the built-in DCPSPublication reader has seen,
// by topic, leaving out writers of `own_participant` (0: none).
std::map<std::string, DiscoveredTopic> discover(dds_entity_t publication_reader,
                                                dds_entity_t own_participant = 0);

// rosbag2's offered_qos_profiles metadata: a YAML list with one profile per writer (Humble's
// numeric enums: reliability 1 reliable 2 best effort, durability 1 transient local 2
// volatile, history 1 keep last 2 keep all 3 unknown).
std::string offered_qos_profiles(const std::vector<WriterQos>& writers);

// Reads offered_qos_profiles (numeric or named enums); throws std::runtime_error naming the
// problem. An empty text gives no profiles.
std::vector<WriterQos> parse_offered_qos_profiles(const std::string& yaml);

// The reader QoS that matches every writer (best effort unless all are reliable, volatile unless
// all are transient local), with a history of `depth` samples.
dds_qos_t* matching_reader_qos(const std::vector<WriterQos>& writers, int32_t depth);
// The writer QoS that offers what the recorded writers offered (reliable if any was, transient
// local if any was, the deepest history).
dds_qos_t* replay_writer_qos(const std::vector<WriterQos>& writers);

// The sertype Cyclone serializes the type with (that of a zeroed sample written and taken back on
// a private topic of the participant; Cyclone keeps one sertype per type), for serialized
// samples of it (ddsi_serdata_from_ser_iov, ddsi_serdata_from_sample). The participant's topics
// of the type hold it. Throws std::runtime_error naming the type.
const ddsi_sertype* sertype_of(dds_entity_t participant, const dds_topic_descriptor_t* descriptor,
                               const std::string& ros_name);

// A message from a sample's CDR (encapsulation header included), through Cyclone's own
// deserializer for T (sertype_of on `participant`); nothing when Cyclone refuses the bytes.
template <class T>
std::optional<T> from_cdr(dds_entity_t participant, const uint8_t* data, std::size_t size) {
  using TS = idl::TypeSupport<T>;
  const ddsi_sertype* st = sertype_of(participant, TS::descriptor(), TS::kRosName);
  ddsrt_iovec_t iov;
  iov.iov_base = const_cast<uint8_t*>(data);
  iov.iov_len = static_cast<ddsrt_iov_len_t>(size);
  ddsi_serdata* sd = ddsi_serdata_from_ser_iov(st, SDK_DATA, 1, &iov, size);
  if (!sd) return std::nullopt;
  typename TS::CType c{};
  std::optional<T> out;
  if (ddsi_serdata_to_sample(sd, &c, nullptr, nullptr)) {
    T m;
    TS::from_c(c, m);
    out = std::move(m);
  }
  ddsi_serdata_unref(sd);
  dds_sample_free(&c, TS::descriptor(), DDS_FREE_CONTENTS);
  return out;
}

// A message's CDR (encapsulation header included) as Cyclone serializes it with `sertype`
// (sertype_of T); false, `out` empty, when it cannot.
template <class T>
bool to_cdr(const ddsi_sertype* sertype, const T& m, std::vector<uint8_t>& out) {
  using TS = idl::TypeSupport<T>;
  idl::BorrowArena arena;
  typename TS::CType c{};
  TS::to_c(m, c, arena);
  ddsi_serdata* sd = ddsi_serdata_from_sample(sertype, SDK_DATA, &c);
  if (!sd) {
    out.clear();
    return false;
  }
  out.resize(ddsi_serdata_size(sd));
  ddsi_serdata_to_ser(sd, 0, out.size(), out.data());
  ddsi_serdata_unref(sd);
  return true;
}

// The runtime QoS profile of matching_reader_qos.
runtime::QosProfile matching_profile(const std::vector<WriterQos>& writers, int32_t depth);

}  // namespace lookout::bag
