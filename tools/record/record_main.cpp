// lookout record: subscribes over DDS to the topics it discovers and writes them to an MCAP file
// with the ros2 profile, as `ros2 bag record` does.
//
//   lookout record (--topics A,B | --all) --out FILE.mcap [--max-size MB] [--domain N]
//                  [--chunk-size KB]
//
// Samples are taken serialized (dds_takecdr) and written as they came: the MCAP `cdr` encoding
// is exactly the DDS payload with its 4-byte encapsulation header. SIGINT or SIGTERM ends the
// recording and writes the summary; --max-size ends it (not a split) once the file reaches MB.
#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "components/runtime/context.hpp"
#include "components/runtime/logging.hpp"
#include "components/runtime/names.hpp"
#include "idl/type_registry.hpp"
#include "tools/cli.hpp"
#include "tools/record/bag_dds.hpp"
#include "tools/record/mcap.hpp"

namespace {

using namespace lookout;
using Clock = std::chrono::steady_clock;

const char* const kUsage =
    "usage: lookout record (--topics A,B | --all) --out FILE.mcap [--max-size MB] [--domain N]\n"
    "                      [--chunk-size KB]\n"
    "  --topics A,B    record these topics (ROS names: /camera/image_raw)\n"
    "  --all           record every topic with a Lookout type\n"
    "  --max-size MB   stop (and write the summary) once the file reaches MB megabytes\n"
    "  --chunk-size KB write a chunk once it holds KB kilobytes (default 4096)\n"
    "  --domain N      DDS domain (default $LOOKOUT_DOMAIN_ID, else $ROS_DOMAIN_ID, else 0)\n";

struct Options {
  std::set<std::string> topics;  // empty with all
  bool all = false;
  std::string out;
  double max_size_mb = 0;  // 0: no limit
  std::size_t chunk_size = 4 << 20;
  int domain = -1;
};

Options parse(int argc, char** argv) {
  const tools::Usage usage("lookout record", kUsage);
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--topics") {
      for (std::string t : tools::split_list(usage.value(argc, argv, i))) {
        o.topics.insert(t[0] == '/' ? t : "/" + t);
      }
    } else if (a == "--all" || a == "-a") {
      o.all = true;
    } else if (a == "--out" || a == "-o") {
      o.out = usage.value(argc, argv, i);
    } else if (a == "--max-size") {
      o.max_size_mb = usage.number(a, usage.value(argc, argv, i));
      if (!(o.max_size_mb > 0)) usage.fail("--max-size needs a positive number of megabytes");
    } else if (a == "--chunk-size") {
      o.chunk_size =
          static_cast<std::size_t>(usage.integer(a, usage.value(argc, argv, i), 1, 1 << 20)) * 1024;
    } else if (a == "--domain") {
      o.domain = static_cast<int>(usage.integer(a, usage.value(argc, argv, i), 0, 230));
    } else if (a == "-h" || a == "--help") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    } else {
      usage.fail("unknown argument '" + a + "'");
    }
  }
  if (o.all == !o.topics.empty()) usage.fail("give either --topics A,B or --all");
  if (o.out.empty()) usage.fail("--out FILE.mcap is required");
  return o;
}

uint64_t now_ns() {
  return static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                   std::chrono::system_clock::now().time_since_epoch())
                                   .count());
}

struct Recorded {
  std::string topic;
  uint16_t channel = 0;
  dds_entity_t reader = 0;
  uint64_t count = 0;
  Clock::time_point since;
  bool warned = false;
};

class Recorder {
 public:
  Recorder(const Options& o, dds_entity_t participant, dds_entity_t shutdown_guard)
      : o_(o),
        participant_(participant),
        log_(runtime::make_logger("record")),
        writer_(o.out, mcap::WriterOptions{"ros2", "lookout record", o.chunk_size}) {
    discovery_ =
        dds_create_reader(participant_, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
    runtime::check_dds(discovery_, "creating the discovery reader");
    waitset_ = dds_create_waitset(participant_);
    dds_waitset_attach(waitset_, shutdown_guard, 0);
  }
  ~Recorder() { dds_delete(waitset_); }

  // Subscribes to topics that appeared since the last call.
  void discover() {
    for (const auto& [topic, t] : bag::discover(discovery_, participant_)) {
      if (auto it = recorded_.find(topic); it != recorded_.end()) {
        warn_unmatched(it->second, t);
        continue;
      }
      if (skipped_.count(topic)) continue;
      if (!o_.all && !o_.topics.count(topic)) continue;
      const idl::TypeInfo* type = idl::find_type(t.type_name);
      if (!type) {
        log_->warn("not recording {}: its type {} is not a Lookout type", topic, t.type_name);
        skipped_.insert(topic);
        continue;
      }
      auto schema = schemas_.find(type->ros_name);
      if (schema == schemas_.end()) {
        schema = schemas_
                     .emplace(type->ros_name,
                              writer_.add_schema(type->ros_name, "ros2msg", type->msg_definition))
                     .first;
      }
      const dds_entity_t dds_topic = dds_create_topic(
          participant_, type->descriptor, runtime::dds_topic_name(topic).c_str(), nullptr, nullptr);
      runtime::check_dds(dds_topic, "creating topic " + topic);
      dds_qos_t* q = bag::matching_reader_qos(t.writers, 100);
      const dds_entity_t reader = dds_create_reader(participant_, dds_topic, q, nullptr);
      dds_delete_qos(q);
      runtime::check_dds(reader, "subscribing to " + topic);
      Recorded r;
      r.topic = topic;
      r.reader = reader;
      r.since = Clock::now();
      r.channel =
          writer_.add_channel(schema->second, topic, "cdr",
                              {{"offered_qos_profiles", bag::offered_qos_profiles(t.writers)}});
      const dds_entity_t rc = dds_create_readcondition(reader, DDS_ANY_STATE);
      dds_waitset_attach(waitset_, rc, 0);
      log_->info("recording {} [{}] from {} publisher(s)", topic, type->ros_name, t.writers.size());
      recorded_.emplace(topic, r);
    }
  }

  // A topic with publishers none of which matches the recorder's reader gets nothing: say so
  // (a publisher built from other IDL has another type; or its QoS changed).
  void warn_unmatched(Recorded& r, const bag::DiscoveredTopic& t) {
    if (r.warned || t.writers.empty() || Clock::now() - r.since < std::chrono::seconds(3)) return;
    dds_subscription_matched_status_t st{};
    if (dds_get_subscription_matched_status(r.reader, &st) < 0 || st.current_count > 0) return;
    log_->warn(
        "{}: none of its {} publisher(s) matches the recorder (a different type "
        "definition, or QoS): nothing of it is recorded",
        r.topic, t.writers.size());
    r.warned = true;
  }

  // Waits up to `timeout` for samples and writes what arrived.
  void take(dds_duration_t timeout) {
    dds_waitset_wait(waitset_, nullptr, 0, timeout);
    std::vector<uint8_t> buffer;
    for (auto& [topic, r] : recorded_) {
      for (;;) {
        ddsi_serdata* sd = nullptr;
        dds_sample_info_t info;
        const dds_return_t n = dds_takecdr(r.reader, &sd, 1, &info, DDS_ANY_STATE);
        if (n <= 0) break;
        if (info.valid_data) {
          const uint64_t received = now_ns();
          buffer.resize(ddsi_serdata_size(sd));
          ddsi_serdata_to_ser(sd, 0, buffer.size(), buffer.data());
          const uint64_t published =
              info.source_timestamp > 0 ? static_cast<uint64_t>(info.source_timestamp) : received;
          if (!writer_.chunk_open()) chunk_opened_ = Clock::now();
          writer_.write(r.channel, received, published, buffer.data(), buffer.size());
          ++r.count;
        }
        ddsi_serdata_unref(sd);
      }
    }
    // A chunk reaches the file within a second, so a killed recorder loses at most that.
    if (writer_.chunk_open() && Clock::now() - chunk_opened_ > std::chrono::seconds(1)) {
      writer_.flush_chunk();
    }
  }

  bool full() const {
    return o_.max_size_mb > 0 &&
           static_cast<double>(writer_.size()) >= o_.max_size_mb * 1024.0 * 1024.0;
  }

  void finish() {
    writer_.close();
    uint64_t total = 0;
    for (const auto& [topic, r] : recorded_) {
      log_->info("{}: {} message(s)", topic, r.count);
      total += r.count;
    }
    log_->info("wrote {} message(s) on {} topic(s) to {}", total, recorded_.size(), o_.out);
  }

  const std::shared_ptr<spdlog::logger>& log() const { return log_; }

 private:
  const Options& o_;
  dds_entity_t participant_;
  std::shared_ptr<spdlog::logger> log_;
  mcap::Writer writer_;
  dds_entity_t discovery_ = 0;
  dds_entity_t waitset_ = 0;
  std::map<std::string, uint16_t> schemas_;
  std::map<std::string, Recorded> recorded_;
  std::set<std::string> skipped_;
  Clock::time_point chunk_opened_;
};

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  try {
    runtime::ContextOptions co;
    co.domain_id = o.domain;
    auto context = runtime::Context::create(co);
    runtime::install_signal_handlers(context);
    Recorder recorder(o, context->participant(), context->shutdown_guard());
    recorder.log()->info("recording to {} on DDS domain {} (Ctrl-C stops)", o.out,
                         context->domain_id());
    auto last_discovery = Clock::now() - std::chrono::seconds(1);
    while (context->ok()) {
      if (Clock::now() - last_discovery > std::chrono::milliseconds(250)) {
        recorder.discover();
        last_discovery = Clock::now();
      }
      recorder.take(DDS_MSECS(100));
      if (recorder.full()) {
        recorder.log()->info("{} reached --max-size {} MB: stopping", o.out, o.max_size_mb);
        break;
      }
    }
    recorder.finish();
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("lookout record: {}", e.what());
    return 1;
  }
}
