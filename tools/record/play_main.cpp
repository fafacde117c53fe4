// lookout play: publishes an MCAP recording back onto DDS with its timing, as `ros2 bag play`
// does; subscribers (the dashboard, `lookout topic`) see it as live.
//
//   lookout play FILE.mcap [--rate R] [--topics A,B] [--loop] [--domain N]
//                [--wait-for-subscribers]
//
// Each message's CDR goes out as recorded (dds_writecdr), at its log time scaled by 1/R. Topics
// recorded from transient local writers are published transient local (latched). A file without
// a summary (a killed recorder) is read by a scan of its records, up to its last whole chunk.
#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <thread>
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
    "usage: lookout play FILE.mcap [--rate R] [--topics A,B] [--loop] [--domain N]\n"
    "                    [--wait-for-subscribers]\n"
    "  --rate R                 play R times as fast (default 1)\n"
    "  --topics A,B             play only these topics\n"
    "  --loop                   start again at the end, until Ctrl-C\n"
    "  --wait-for-subscribers   start once every played topic has a subscriber\n"
    "  --domain N               DDS domain (default $LOOKOUT_DOMAIN_ID, else $ROS_DOMAIN_ID, "
    "else 0)\n";

struct Options {
  std::string file;
  double rate = 1.0;
  std::set<std::string> topics;  // empty: all
  bool loop = false;
  bool wait_for_subscribers = false;
  int domain = -1;
};

Options parse(int argc, char** argv) {
  const tools::Usage usage("lookout play", kUsage);
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--rate" || a == "-r") {
      o.rate = usage.number(a, usage.value(argc, argv, i));
      if (!(o.rate > 0)) usage.fail("--rate needs a positive number");
    } else if (a == "--topics") {
      for (std::string t : tools::split_list(usage.value(argc, argv, i))) {
        o.topics.insert(t[0] == '/' ? t : "/" + t);
      }
    } else if (a == "--loop" || a == "-l") {
      o.loop = true;
    } else if (a == "--wait-for-subscribers") {
      o.wait_for_subscribers = true;
    } else if (a == "--domain") {
      o.domain = static_cast<int>(usage.integer(a, usage.value(argc, argv, i), 0, 230));
    } else if (a == "-h" || a == "--help") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    } else if (!a.empty() && a[0] == '-') {
      usage.fail("unknown option '" + a + "'");
    } else if (o.file.empty()) {
      o.file = a;
    } else {
      usage.fail("one file only ('" + a + "' is a second)");
    }
  }
  if (o.file.empty()) usage.fail("no FILE.mcap given");
  return o;
}

struct Played {
  std::string topic;
  dds_entity_t writer = 0;
  const ddsi_sertype* sertype = nullptr;
  bool latched = false;
  uint64_t count = 0;
};

bool sleep_until(const runtime::Context& context, Clock::time_point t) {
  while (context.ok()) {
    const auto now = Clock::now();
    if (now >= t) return true;
    std::this_thread::sleep_for(std::min<Clock::duration>(t - now, std::chrono::milliseconds(100)));
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  auto log = runtime::make_logger("play");
  try {
    mcap::Reader reader(o.file);
    if (!reader.has_summary()) {
      log->warn("{} has no summary (its recorder did not finish): reading it record by record",
                o.file);
    }
    if (!reader.truncation().empty()) {
      log->warn("{} is cut short ({}): playing what comes before", o.file, reader.truncation());
    }
    runtime::ContextOptions co;
    co.domain_id = o.domain;
    auto context = runtime::Context::create(co);
    runtime::install_signal_handlers(context);
    const dds_entity_t pp = context->participant();

    std::map<uint16_t, Played> played;
    std::map<std::string, const ddsi_sertype*> sertypes;
    for (const auto& [id, channel] : reader.channels()) {
      if (!o.topics.empty() && !o.topics.count(channel.topic)) continue;
      const auto schema = reader.schemas().find(channel.schema_id);
      const std::string type_name =
          schema == reader.schemas().end() ? std::string("(no schema)") : schema->second.name;
      const idl::TypeInfo* type = idl::find_ros_type(type_name);
      if (!type || channel.message_encoding != "cdr") {
        log->warn("not playing {}: {} in {} encoding is not a Lookout type in CDR", channel.topic,
                  type_name, channel.message_encoding);
        continue;
      }
      std::vector<bag::WriterQos> profiles;
      try {
        profiles = bag::parse_offered_qos_profiles(channel.metadata_value("offered_qos_profiles"));
      } catch (const std::exception& e) {
        throw std::runtime_error(o.file + ": channel " + std::to_string(id) + " (" + channel.topic +
                                 "): " + e.what());
      }
      Played p;
      p.topic = channel.topic;
      if (!sertypes.count(type->ros_name))
        sertypes[type->ros_name] = bag::sertype_of(pp, type->descriptor, type->ros_name);
      p.sertype = sertypes[type->ros_name];
      const dds_entity_t topic =
          context->topic(runtime::dds_topic_name(channel.topic), type->descriptor);
      dds_qos_t* q = bag::replay_writer_qos(profiles);
      dds_durability_kind_t durability;
      dds_qget_durability(q, &durability);
      p.latched = durability == DDS_DURABILITY_TRANSIENT_LOCAL;
      p.writer = dds_create_writer(pp, topic, q, nullptr);
      dds_delete_qos(q);
      runtime::check_dds(p.writer, "publishing " + channel.topic);
      log->info("playing {} [{}]{}", channel.topic, type->ros_name, p.latched ? ", latched" : "");
      played.emplace(id, p);
    }
    if (played.empty()) {
      log->error("{}: nothing to play", o.file);
      return 1;
    }
    if (o.wait_for_subscribers) {
      log->info("waiting for a subscriber on each of {} topic(s)", played.size());
      for (const auto& [id, p] : played) {
        dds_publication_matched_status_t st{};
        while (context->ok() &&
               (dds_get_publication_matched_status(p.writer, &st) < 0 || st.current_count == 0)) {
          std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
      }
    }

    uint64_t total = 0;
    do {
      bool first = true;
      uint64_t t0 = 0;
      Clock::time_point start;
      reader.read_messages([&](const mcap::Message& m) {
        const auto it = played.find(m.channel_id);
        if (it == played.end()) return context->ok();
        if (first) {
          t0 = m.log_time;
          start = Clock::now();
          first = false;
        }
        const double offset_s = static_cast<double>(m.log_time - std::min(m.log_time, t0)) * 1e-9;
        if (!sleep_until(*context, start + std::chrono::duration_cast<Clock::duration>(
                                               std::chrono::duration<double>(offset_s / o.rate)))) {
          return false;
        }
        ddsrt_iovec_t iov;
        iov.iov_base = const_cast<uint8_t*>(m.data);
        iov.iov_len = static_cast<ddsrt_iov_len_t>(m.size);
        ddsi_serdata* sd = ddsi_serdata_from_ser_iov(it->second.sertype, SDK_DATA, 1, &iov, m.size);
        if (!sd) {
          log->warn("{}: a message of {} at log time {} is not valid CDR: skipped", o.file,
                    it->second.topic, m.log_time);
          return true;
        }
        const dds_return_t rc = dds_writecdr(it->second.writer, sd);  // takes the reference
        if (rc < 0) {
          log->warn("publishing on {} failed: {}", it->second.topic, dds_strretcode(rc));
        } else {
          ++it->second.count;
          ++total;
        }
        return context->ok();
      });
      // A pause between passes, so a recording of a single instant does not spin.
      if (o.loop) sleep_until(*context, Clock::now() + std::chrono::milliseconds(100));
    } while (o.loop && context->ok());
    for (const auto& [id, p] : played) log->info("{}: {} message(s)", p.topic, p.count);
    log->info("played {} message(s) from {}", total, o.file);
    // Reliable and latched samples reach the subscribers before the writers go.
    // (Not when stopped by a signal: then it ends at once.)
    if (context->ok()) {
      for (const auto& [id, p] : played) dds_wait_for_acks(p.writer, DDS_SECS(10));
    }
    return 0;
  } catch (const mcap::McapError& e) {
    log->error("{}", e.what());
    return 1;
  } catch (const std::exception& e) {
    log->error("lookout play: {}", e.what());
    return 1;
  }
}
