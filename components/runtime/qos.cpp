#include "components/runtime/qos.hpp"

#include <stdexcept>

namespace lookout::runtime {

QosProfile QosProfile::sensor_data() {
  return {Reliability::kBestEffort, Durability::kVolatile, History::kKeepLast, 5};
}

QosProfile QosProfile::defaults() {
  return {};
}

QosProfile QosProfile::latched(int32_t depth) {
  return {Reliability::kReliable, Durability::kTransientLocal, History::kKeepLast, depth};
}

QosProfile QosProfile::by_name(const std::string& name) {
  if (name == "sensor_data") return sensor_data();
  if (name == "default") return defaults();
  if (name == "latched") return latched();
  throw std::invalid_argument("unknown QoS profile '" + name +
                              "' (known: sensor_data, default, latched)");
}

dds_qos_t* QosProfile::to_dds() const {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q,
                       reliability == Reliability::kReliable ? DDS_RELIABILITY_RELIABLE
                                                             : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_SECS(1));
  dds_qset_durability(q, durability == Durability::kTransientLocal ? DDS_DURABILITY_TRANSIENT_LOCAL
                                                                   : DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, history == History::kKeepAll ? DDS_HISTORY_KEEP_ALL : DDS_HISTORY_KEEP_LAST,
                   history == History::kKeepAll ? 1 : depth);
  if (durability == Durability::kTransientLocal) {
    dds_qset_durability_service(
        q, 0, history == History::kKeepAll ? DDS_HISTORY_KEEP_ALL : DDS_HISTORY_KEEP_LAST,
        history == History::kKeepAll ? 1 : depth, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED,
        DDS_LENGTH_UNLIMITED);
  }
  dds_qset_ignorelocal(q, DDS_IGNORELOCAL_PROCESS);
  return q;
}

std::string incompatible_policies(const QosProfile& offered, const QosProfile& requested) {
  const bool reliability = requested.reliability == Reliability::kReliable &&
                           offered.reliability == Reliability::kBestEffort;
  const bool durability = requested.durability == Durability::kTransientLocal &&
                          offered.durability == Durability::kVolatile;
  if (reliability && durability) return "reliability and durability";
  if (reliability) return "reliability";
  if (durability) return "durability";
  return {};
}

std::string QosProfile::describe() const {
  std::string s = reliability == Reliability::kReliable ? "reliable" : "best_effort";
  s += durability == Durability::kTransientLocal ? ", transient_local" : ", volatile";
  s += history == History::kKeepAll ? ", keep_all" : ", keep_last " + std::to_string(depth);
  return s;
}

}  // namespace lookout::runtime
