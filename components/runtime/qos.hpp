// Quality of service, as named profiles (ROS 2's): chosen by name in code, overridable per
// topic in the launch file, mapped to Cyclone DDS QoS in one place.
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <string>

namespace lookout::runtime {

enum class Reliability { kReliable, kBestEffort };
enum class Durability { kVolatile, kTransientLocal };
enum class History { kKeepLast, kKeepAll };

struct QosProfile {
  Reliability reliability = Reliability::kReliable;
  Durability durability = Durability::kVolatile;
  History history = History::kKeepLast;
  int32_t depth = 10;

  // Sensor data: best effort, keep last 5; a late or lost frame is replaced by the next one.
  static QosProfile sensor_data();
  // Default: reliable, keep last 10.
  static QosProfile defaults();
  // Latched: reliable, transient local, keep last `depth`; late joiners get the last samples.
  static QosProfile latched(int32_t depth = 1);

  // "sensor_data", "default", "latched"; throws std::invalid_argument listing the names.
  static QosProfile by_name(const std::string& name);

  bool transient_local() const { return durability == Durability::kTransientLocal; }
  // Readers and writers of this process ignore each other: local delivery is intra-process.
  dds_qos_t* to_dds() const;
  std::string describe() const;
  bool operator==(const QosProfile&) const = default;
};

// DDS's request/offer rule: a reader requesting reliable does not match a best-effort writer, one
// requesting transient local does not match a volatile writer. Returns the policies that keep a
// subscription requesting `requested` from a publisher offering `offered` ("reliability",
// "durability", "reliability and durability"); empty when they match. Intra-process delivery
// follows it as DDS does between processes.
std::string incompatible_policies(const QosProfile& offered, const QosProfile& requested);

}  // namespace lookout::runtime
