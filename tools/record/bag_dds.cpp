#include "tools/record/bag_dds.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "components/runtime/names.hpp"
#include "components/runtime/sertype.hpp"

namespace lookout::bag {

std::map<std::string, DiscoveredTopic> discover(dds_entity_t publication_reader,
                                                dds_entity_t own_participant) {
  dds_instance_handle_t own = 0;
  if (own_participant > 0) dds_get_instance_handle(own_participant, &own);
  std::map<std::string, DiscoveredTopic> out;
  // dds_read leaves the samples in the reader, so every call sees every known writer; a batch
  // that comes back full may not hold them all, so it is read again with room for more.
  std::vector<void*> samples;
  std::vector<dds_sample_info_t> infos;
  dds_return_t n = 0;
  for (std::size_t batch = 256;; batch *= 2) {
    samples.assign(batch, nullptr);
    infos.resize(batch);
    n = dds_read(publication_reader, samples.data(), infos.data(), batch,
                 static_cast<uint32_t>(batch));
    if (n < static_cast<dds_return_t>(batch)) break;
    dds_return_loan(publication_reader, samples.data(), n);
  }
  for (dds_return_t i = 0; i < n; ++i) {
    if (!infos[i].valid_data || infos[i].instance_state != DDS_IST_ALIVE) continue;
    const auto* ep = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
    if (own != 0 && ep->participant_instance_handle == own) continue;
    const std::string ros = runtime::ros_topic_name(ep->topic_name);
    if (ros.empty()) continue;
    WriterQos w;
    if (ep->qos) {
      dds_reliability_kind_t r;
      dds_duration_t blocking;
      if (dds_qget_reliability(ep->qos, &r, &blocking)) w.reliable = r == DDS_RELIABILITY_RELIABLE;
      dds_durability_kind_t d;
      if (dds_qget_durability(ep->qos, &d)) w.transient_local = d >= DDS_DURABILITY_TRANSIENT_LOCAL;
      dds_history_kind_t h;
      int32_t depth = 0;
      if (dds_qget_history(ep->qos, &h, &depth)) {
        w.history_known = true;
        w.keep_all = h == DDS_HISTORY_KEEP_ALL;
        w.depth = w.keep_all ? 0 : depth;
      }
      dds_qget_deadline(ep->qos, &w.deadline);
      dds_qget_lifespan(ep->qos, &w.lifespan);
      dds_liveliness_kind_t l;
      if (dds_qget_liveliness(ep->qos, &l, &w.lease))
        w.liveliness_manual = l != DDS_LIVELINESS_AUTOMATIC;
    }
    auto& t = out[ros];
    t.topic = ros;
    t.type_name = ep->type_name;
    t.writers.push_back(w);
  }
  if (n > 0) dds_return_loan(publication_reader, samples.data(), n);
  return out;
}

namespace {

// ROS 2's infinite duration as rosbag2 writes it (RMW_DURATION_INFINITE split in sec, nsec).
void put_duration(std::ostringstream& os, const char* name, dds_duration_t d) {
  const int64_t v = d == DDS_INFINITY ? INT64_MAX : d;
  os << "  " << name << ":\n    sec: " << v / 1000000000 << "\n    nsec: " << v % 1000000000
     << "\n";
}

dds_duration_t get_duration(const YAML::Node& n) {
  if (!n || !n.IsMap()) return DDS_INFINITY;
  const int64_t sec = n["sec"].as<int64_t>(0);
  const int64_t nsec = n["nsec"].as<int64_t>(0);
  if (sec >= INT64_MAX / 1000000000 || sec < 0) return DDS_INFINITY;
  return sec * 1000000000 + nsec;
}

// An enum as a number (Humble) or a name (Jazzy and later).
int get_enum(const YAML::Node& n, const char* key,
             const std::vector<std::pair<std::string, int>>& names) {
  const YAML::Node v = n[key];
  if (!v) return 0;
  const std::string s = v.as<std::string>();
  for (const auto& [name, value] : names) {
    if (s == name) return value;
  }
  try {
    return std::stoi(s);
  } catch (const std::exception&) {
    throw std::runtime_error(std::string("offered_qos_profiles: ") + key + " '" + s +
                             "' is not a known value");
  }
}

}  // namespace

std::string offered_qos_profiles(const std::vector<WriterQos>& writers) {
  std::ostringstream os;
  for (const auto& w : writers) {
    os << "- history: " << (!w.history_known ? 3 : w.keep_all ? 2 : 1) << "\n";
    os << "  depth: " << (w.history_known ? w.depth : 0) << "\n";
    os << "  reliability: " << (w.reliable ? 1 : 2) << "\n";
    os << "  durability: " << (w.transient_local ? 1 : 2) << "\n";
    put_duration(os, "deadline", w.deadline);
    put_duration(os, "lifespan", w.lifespan);
    os << "  liveliness: " << (w.liveliness_manual ? 3 : 1) << "\n";
    put_duration(os, "liveliness_lease_duration", w.lease);
    os << "  avoid_ros_namespace_conventions: false\n";
  }
  return writers.empty() ? "[]\n" : os.str();
}

std::vector<WriterQos> parse_offered_qos_profiles(const std::string& yaml) {
  std::vector<WriterQos> out;
  if (yaml.empty()) return out;
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(std::string("offered_qos_profiles is not YAML: ") + e.what());
  }
  if (!root.IsSequence()) throw std::runtime_error("offered_qos_profiles is not a YAML list");
  try {
    for (const auto& p : root) {
      if (!p.IsMap()) throw std::runtime_error("offered_qos_profiles: an entry is not a map");
      WriterQos w;
      const int history = get_enum(
          p, "history", {{"keep_last", 1}, {"keep_all", 2}, {"unknown", 3}, {"system_default", 0}});
      w.history_known = history == 1 || history == 2;
      w.keep_all = history == 2;
      w.depth = p["depth"].as<int32_t>(0);
      w.reliable = get_enum(p, "reliability", {{"reliable", 1}, {"best_effort", 2}}) == 1;
      w.transient_local = get_enum(p, "durability", {{"transient_local", 1}, {"volatile", 2}}) == 1;
      w.deadline = get_duration(p["deadline"]);
      w.lifespan = get_duration(p["lifespan"]);
      w.liveliness_manual =
          get_enum(p, "liveliness", {{"automatic", 1}, {"manual_by_topic", 3}}) == 3;
      w.lease = get_duration(p["liveliness_lease_duration"]);
      out.push_back(w);
    }
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(std::string("offered_qos_profiles: ") + e.what());
  }
  return out;
}

dds_qos_t* matching_reader_qos(const std::vector<WriterQos>& writers, int32_t depth) {
  const bool reliable = !writers.empty() && std::all_of(writers.begin(), writers.end(),
                                                        [](const auto& w) { return w.reliable; });
  const bool latched =
      !writers.empty() &&
      std::all_of(writers.begin(), writers.end(), [](const auto& w) { return w.transient_local; });
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_SECS(1));
  dds_qset_durability(q, latched ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
  return q;
}

dds_qos_t* replay_writer_qos(const std::vector<WriterQos>& writers) {
  bool reliable = false, latched = false, keep_all = false;
  int32_t depth = 1;
  for (const auto& w : writers) {
    reliable = reliable || w.reliable;
    latched = latched || w.transient_local;
    keep_all = keep_all || (w.history_known && w.keep_all);
    if (w.history_known) depth = std::max(depth, w.depth);
  }
  if (writers.empty()) reliable = true;
  // Discovery rarely carries the history: a latched topic then keeps a generous depth.
  if (latched && depth < 10) depth = 10;
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_SECS(1));
  dds_qset_durability(q, latched ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  if (keep_all) {
    dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  } else {
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, std::max(depth, 10));
  }
  return q;
}

const ddsi_sertype* sertype_of(dds_entity_t participant, const dds_topic_descriptor_t* descriptor,
                               const std::string& ros_name) {
  std::string name = "lookout_bag_sertype_" + ros_name;
  for (char& c : name) c = c == '/' ? '_' : c;
  const dds_entity_t topic =
      dds_create_topic(participant, descriptor, name.c_str(), nullptr, nullptr);
  if (topic < 0) throw std::runtime_error("cannot create a private topic for " + ros_name);
  const ddsi_sertype* out = runtime::probe_sertype(participant, topic, descriptor);
  if (!out) throw std::runtime_error("cannot learn how Cyclone serializes " + ros_name);
  return out;
}

runtime::QosProfile matching_profile(const std::vector<WriterQos>& writers, int32_t depth) {
  runtime::QosProfile p;
  const bool reliable = !writers.empty() && std::all_of(writers.begin(), writers.end(),
                                                        [](const auto& w) { return w.reliable; });
  const bool latched =
      !writers.empty() &&
      std::all_of(writers.begin(), writers.end(), [](const auto& w) { return w.transient_local; });
  p.reliability = reliable ? runtime::Reliability::kReliable : runtime::Reliability::kBestEffort;
  p.durability = latched ? runtime::Durability::kTransientLocal : runtime::Durability::kVolatile;
  p.history = runtime::History::kKeepLast;
  p.depth = depth;
  return p;
}

}  // namespace lookout::bag
