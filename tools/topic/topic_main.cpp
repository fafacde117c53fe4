// lookout topic: look at a running system from another process, over DDS, like `ros2 topic`.
//
//   lookout topic list [-v] [--wait SECONDS]
//   lookout topic echo TOPIC [--count N] [--timeout SECONDS]
//   lookout topic hz TOPIC [--count N] [--timeout SECONDS]
//
// Topics and their types are discovered from DDS (the DCPSPublication built-in topic). The
// domain is $LOOKOUT_DOMAIN_ID (else $ROS_DOMAIN_ID, else 0) or --domain N.
#include <dds/dds.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "components/runtime/context.hpp"
#include "components/runtime/names.hpp"
#include "idl/type_registry.hpp"
#include "tools/record/bag_dds.hpp"

namespace {

using namespace lookout;
using Clock = std::chrono::steady_clock;

struct Publication {
  std::string topic;  // ROS name: /camera/image_raw
  std::string type_name;
  dds_reliability_kind_t reliability = DDS_RELIABILITY_BEST_EFFORT;
  dds_durability_kind_t durability = DDS_DURABILITY_VOLATILE;
};

struct Options {
  std::string command;
  std::string topic;
  bool verbose = false;
  double wait = 2.0;
  std::optional<long> count;
  std::optional<double> timeout;
  int domain = -1;
};

[[noreturn]] void usage(const std::string& what) {
  std::cerr << "lookout topic: " << what << "\n"
            << "usage: lookout topic list [-v] [--wait SECONDS] [--domain N]\n"
            << "       lookout topic echo TOPIC [--count N] [--timeout SECONDS] [--domain N]\n"
            << "       lookout topic hz TOPIC [--count N] [--timeout SECONDS] [--domain N]\n";
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto number = [&]() {
      if (i + 1 >= argc) usage(a + " needs a value");
      char* end = nullptr;
      double v = std::strtod(argv[++i], &end);
      if (*end != '\0' || !(v >= 0)) usage(a + " needs a non-negative number");
      return v;
    };
    if (a == "-v" || a == "--verbose") {
      o.verbose = true;
    } else if (a == "--wait") {
      o.wait = number();
    } else if (a == "--count") {
      o.count = static_cast<long>(number());
    } else if (a == "--timeout") {
      o.timeout = number();
    } else if (a == "--domain") {
      o.domain = static_cast<int>(number());
    } else if (a == "-h" || a == "--help") {
      usage("help");
    } else if (!a.empty() && a[0] == '-') {
      usage("unknown option " + a);
    } else {
      positional.push_back(a);
    }
  }
  if (positional.empty()) usage("no command");
  o.command = positional[0];
  if (o.command == "list") {
    if (positional.size() != 1) usage("list takes no topic");
  } else if (o.command == "echo" || o.command == "hz") {
    if (positional.size() != 2) usage(o.command + " takes one topic");
    o.topic = positional[1];
    if (o.topic.empty() || o.topic[0] != '/') o.topic = "/" + o.topic;
  } else {
    usage("unknown command '" + o.command + "'");
  }
  return o;
}

// Reads what DDS has discovered so far (as lookout record does): per topic, the QoS of its most
// demanding writer, and how many writers it has.
void collect_publications(dds_entity_t reader, std::map<std::string, Publication>& out,
                          std::map<std::string, int>& writers) {
  for (const auto& [topic, t] : bag::discover(reader)) {
    writers[topic] = static_cast<int>(t.writers.size());
    for (const auto& w : t.writers) {
      Publication p;
      p.topic = topic;
      p.type_name = t.type_name;
      p.reliability = w.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT;
      p.durability = w.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE;
      // Prefer the most demanding QoS seen, so the reader matches every writer it can.
      auto it = out.find(topic);
      if (it == out.end() || p.durability > it->second.durability) out[topic] = p;
    }
  }
}

std::string describe_type(const std::string& type_name) {
  const idl::TypeInfo* t = idl::find_type(type_name);
  return t ? t->ros_name : type_name + " (not a Lookout type)";
}

int list(dds_entity_t participant, const Options& o) {
  dds_entity_t reader =
      dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
  std::this_thread::sleep_for(std::chrono::duration<double>(o.wait));
  std::map<std::string, Publication> pubs;
  std::map<std::string, int> writers;
  collect_publications(reader, pubs, writers);
  for (const auto& [topic, p] : pubs) {
    std::cout << topic;
    if (o.verbose) {
      std::cout << " [" << describe_type(p.type_name) << "] " << writers[topic] << " publisher"
                << (writers[topic] == 1 ? "" : "s") << ", "
                << (p.reliability == DDS_RELIABILITY_RELIABLE ? "reliable" : "best_effort")
                << (p.durability == DDS_DURABILITY_TRANSIENT_LOCAL ? ", transient_local" : "");
    }
    std::cout << "\n";
  }
  return 0;
}

// Waits until the topic has a publisher and creates a reader whose QoS matches it.
dds_entity_t open_reader(dds_entity_t participant, const Options& o, const idl::TypeInfo** type,
                         Clock::time_point deadline) {
  dds_entity_t discovery =
      dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
  std::map<std::string, Publication> pubs;
  std::map<std::string, int> writers;
  bool said = false;
  const auto start = Clock::now();
  while (Clock::now() < deadline) {
    writers.clear();
    collect_publications(discovery, pubs, writers);
    if (pubs.count(o.topic)) break;
    if (!said && Clock::now() - start > std::chrono::seconds(2)) {
      std::cerr << "waiting for a publisher on " << o.topic << "...\n";
      said = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  dds_delete(discovery);
  auto it = pubs.find(o.topic);
  if (it == pubs.end()) {
    std::cerr << "lookout topic: no publisher on " << o.topic << " was found\n";
    return 0;
  }
  *type = idl::find_type(it->second.type_name);
  if (!*type) {
    std::cerr << "lookout topic: " << o.topic << " has type " << it->second.type_name
              << ", which is not a Lookout type\n";
    return 0;
  }
  dds_entity_t topic = dds_create_topic(participant, (*type)->descriptor,
                                        runtime::dds_topic_name(o.topic).c_str(), nullptr, nullptr);
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, it->second.reliability, DDS_SECS(1));
  dds_qset_durability(q, it->second.durability);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 100);
  dds_entity_t reader = dds_create_reader(participant, topic, q, nullptr);
  dds_delete_qos(q);
  if (reader < 0) {
    std::cerr << "lookout topic: cannot read " << o.topic << ": " << dds_strretcode(reader) << "\n";
    return 0;
  }
  return reader;
}

// Calls on_sample for every valid sample until it returns false, `count` samples or deadline.
template <class F>
int read_loop(dds_entity_t participant, dds_entity_t reader, const idl::TypeInfo* type,
              Clock::time_point deadline, const std::shared_ptr<runtime::Context>& context,
              F&& on_sample) {
  dds_entity_t ws = dds_create_waitset(participant);
  dds_entity_t rc = dds_create_readcondition(reader, DDS_ANY_STATE);
  dds_waitset_attach(ws, rc, 0);
  dds_waitset_attach(ws, context->shutdown_guard(), 0);
  while (context->ok() && Clock::now() < deadline) {
    const auto left = deadline - Clock::now();
    const auto wait = std::min<Clock::duration>(left, std::chrono::milliseconds(200));
    dds_waitset_wait(ws, nullptr, 0,
                     std::chrono::duration_cast<std::chrono::nanoseconds>(wait).count());
    void* samples[16] = {nullptr};
    dds_sample_info_t infos[16];
    const dds_return_t n = dds_take(reader, samples, infos, 16, 16);
    bool go_on = true;
    for (dds_return_t i = 0; i < n && go_on; ++i) {
      if (!infos[i].valid_data) continue;
      std::string text, error;
      if (!type->to_text(samples[i], &text, &error)) {
        std::cerr << "lookout topic: dropped an invalid sample: " << error << "\n";
        continue;
      }
      go_on = on_sample(text);
    }
    if (n > 0) dds_return_loan(reader, samples, n);
    if (!go_on) break;
    if (!on_sample(std::nullopt)) break;
  }
  dds_delete(ws);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  try {
    runtime::ContextOptions co;
    co.domain_id = o.domain;
    auto context = runtime::Context::create(co);
    runtime::install_signal_handlers(context);
    const dds_entity_t pp = context->participant();
    if (o.command == "list") return list(pp, o);

    const auto deadline = o.timeout ? Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                         std::chrono::duration<double>(*o.timeout))
                                    : Clock::time_point::max();
    const idl::TypeInfo* type = nullptr;
    const dds_entity_t reader = open_reader(pp, o, &type, deadline);
    if (reader <= 0) return 1;
    long received = 0;
    if (o.command == "echo") {
      read_loop(pp, reader, type, deadline, context, [&](const std::optional<std::string>& text) {
        if (!text) return !o.count || received < *o.count;
        std::cout << *text << "---\n" << std::flush;
        ++received;
        return !o.count || received < *o.count;
      });
      return o.count && received < *o.count ? 1 : 0;
    }
    // hz: rate over a sliding window of arrival times, reported once a second.
    std::deque<Clock::time_point> arrivals;
    auto last_report = Clock::now();
    auto report = [&] {
      if (arrivals.size() < 2) {
        std::cout << "no new messages\n" << std::flush;
        return;
      }
      std::vector<double> gaps;
      for (std::size_t i = 1; i < arrivals.size(); ++i) {
        gaps.push_back(std::chrono::duration<double>(arrivals[i] - arrivals[i - 1]).count());
      }
      double mean = 0;
      for (double g : gaps) mean += g;
      mean /= gaps.size();
      double var = 0;
      for (double g : gaps) var += (g - mean) * (g - mean);
      const double sd = std::sqrt(var / gaps.size());
      std::printf("average rate: %.3f\n\tmin: %.3fs max: %.3fs std dev: %.5fs window: %zu\n",
                  1.0 / mean, *std::min_element(gaps.begin(), gaps.end()),
                  *std::max_element(gaps.begin(), gaps.end()), sd, arrivals.size());
      std::fflush(stdout);
    };
    read_loop(pp, reader, type, deadline, context, [&](const std::optional<std::string>& text) {
      const auto now = Clock::now();
      if (text) {
        arrivals.push_back(now);
        if (arrivals.size() > 1000) arrivals.pop_front();
        ++received;
      }
      if (now - last_report >= std::chrono::seconds(1)) {
        report();
        last_report = now;
      }
      if (o.count && received >= *o.count) {
        report();
        return false;
      }
      return true;
    });
    return o.count && received < *o.count ? 1 : 0;
  } catch (const std::exception& e) {
    std::cerr << "lookout topic: " << e.what() << "\n";
    return 2;
  }
}
