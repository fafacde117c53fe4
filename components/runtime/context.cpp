#include "components/runtime/context.hpp"

#include <dds/ddsi/ddsi_serdata.h>
#include <fcntl.h>
#include <malloc.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <thread>

#include "components/runtime/logging.hpp"
#include "components/runtime/serdata.hpp"
#include "components/runtime/sertype.hpp"

namespace lookout::runtime {

dds_return_t check_dds(dds_return_t rc, const std::string& what) {
  if (rc < 0) {
    throw std::runtime_error(what + " failed: " + dds_strretcode(rc));
  }
  return rc;
}

namespace {

int32_t default_domain_id() {
  for (const char* var : {"LOOKOUT_DOMAIN_ID", "ROS_DOMAIN_ID"}) {
    if (const char* v = std::getenv(var); v && *v) {
      char* end = nullptr;
      long id = std::strtol(v, &end, 10);
      if (*end != '\0' || id < 0 || id > 230) {
        throw std::invalid_argument(std::string("environment variable ") + var + "='" + v +
                                    "' is not a DDS domain id (0 to 230)");
      }
      return static_cast<int32_t>(id);
    }
  }
  return 0;
}

// The receive buffer the project's Cyclone configuration asks for (config/cyclonedds_loopback.xml,
// SocketReceiveBufferSize max): room for a burst of image fragments.
constexpr int kWantedReceiveBuffer = 4 * 1024 * 1024;

// Cyclone takes whatever receive buffer the kernel grants (the configuration sets no minimum), so a
// stock kernel (net.core.rmem_max = 212992) still runs; say once what that costs. The probe asks a
// socket of our own for the buffer Cyclone asks for, as the kernel would answer Cyclone.
void warn_if_receive_buffer_is_small() {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return;
  int size = kWantedReceiveBuffer;
  socklen_t len = sizeof(size);
  setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &size, sizeof(size));
  const bool read = getsockopt(fd, SOL_SOCKET, SO_RCVBUF, &size, &len) == 0;
  close(fd);
  // Linux doubles what it grants (for its bookkeeping) and reports the doubled size, as Cyclone's
  // own log does.
  if (!read || size >= 2 * kWantedReceiveBuffer) return;
  make_logger("dds")->warn(
      "the kernel grants DDS sockets a {} KiB receive buffer where {} KiB were asked for "
      "(net.core.rmem_max limits it): "
      "over DDS, reliable messages larger than that arrive slower and best-effort ones are lost "
      "(320x240 images fit; 1920x1080 ones do not); `sysctl -w net.core.rmem_max={}` raises it "
      "(launch_scripts/setup.sh does, as root)",
      size / 1024, kWantedReceiveBuffer / 1024, kWantedReceiveBuffer);
}

// Over DDS every image is a fresh buffer of megabytes at each hop (Cyclone's reassembled sample,
// the message). glibc maps a block that large anew for each malloc, or trims the heap under it
// once freed, and the first touch of every page then faults: on this project's machine 6 MB
// took 70-100 ms to copy into fresh memory against 0.4 ms into memory already mapped
// (docs/BENCHMARKS.md, "Transport (runtime)"), more than a 30 Hz frame period. So a process that
// uses DDS keeps freed blocks up to kRetainedBlockBytes in its heap for the next sample, and
// returns heap memory to the kernel only when more than kHeapTrimBytes sit unused at its top.
// This serves the processes on glibc's allocator (tools, dashboard, tests, benchmarks); the
// container links jemalloc, which ignores mallopt and keeps freed extents for a while itself.
// 32 MiB is the most glibc accepts (half its per-thread heap); a 4K rgb8 image is 25 MB.
constexpr int kRetainedBlockBytes = 32 * 1024 * 1024;
constexpr int kHeapTrimBytes = 256 * 1024 * 1024;

void keep_large_buffers_mapped() {
  if (mallopt(M_MMAP_THRESHOLD, kRetainedBlockBytes) != 1 ||
      mallopt(M_TRIM_THRESHOLD, kHeapTrimBytes) != 1) {
    // As under AddressSanitizer, whose allocator ignores mallopt.
    make_logger("dds")->debug(
        "could not keep large freed buffers mapped (mallopt): every image received over DDS "
        "pays its page faults anew");
  }
}

}  // namespace

std::shared_ptr<Context> Context::create(const ContextOptions& options) {
  const int32_t id = options.domain_id >= 0 ? options.domain_id : default_domain_id();
  if (id > 230) throw std::invalid_argument("DDS domain id " + std::to_string(id) + " > 230");
  return std::shared_ptr<Context>(new Context(id));
}

Context::Context(int32_t domain_id) : domain_id_(domain_id), logger_(make_logger("runtime")) {}

Context::~Context() {
  std::lock_guard lock(dds_mutex_);
  if (participant_ > 0) dds_delete(participant_);
  // The shutdown guard belongs to the participant when there is one.
  if (shutdown_guard_ > 0 && participant_ <= 0) dds_delete(shutdown_guard_);
}

dds_entity_t Context::participant() {
  std::lock_guard lock(dds_mutex_);
  if (participant_ <= 0) {
    participant_ =
        dds_create_participant(static_cast<dds_domainid_t>(domain_id_), nullptr, nullptr);
    check_dds(participant_, "creating the DDS participant on domain " + std::to_string(domain_id_));
    static std::once_flag warned;
    std::call_once(warned, [] {
      warn_if_receive_buffer_is_small();
      keep_large_buffers_mapped();
    });
  }
  return participant_;
}

dds_entity_t Context::topic(const std::string& dds_name, const dds_topic_descriptor_t* descriptor) {
  const dds_entity_t pp = participant();
  std::lock_guard lock(dds_mutex_);
  auto key = std::make_pair(dds_name, std::string(descriptor->m_typename));
  auto it = topics_.find(key);
  if (it != topics_.end()) return it->second;
  dds_entity_t t = dds_create_topic(pp, descriptor, dds_name.c_str(), nullptr, nullptr);
  check_dds(t, "creating DDS topic '" + dds_name + "' of type " + descriptor->m_typename);
  topics_[key] = t;
  return t;
}

const ddsi_sertype* probe_sertype(dds_entity_t participant, dds_entity_t topic,
                                  const dds_topic_descriptor_t* descriptor) {
  // A writer and a reader that see only each other: nothing reaches this topic's subscribers.
  const std::string partition = "lookout_sertype_probe_" + std::to_string(::getpid());
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_partition1(q, partition.c_str());
  const dds_entity_t w = dds_create_writer(participant, topic, q, nullptr);
  const dds_entity_t r = dds_create_reader(participant, topic, q, nullptr);
  dds_delete_qos(q);
  void* sample = dds_alloc(descriptor->m_size);  // zeroed: empty strings and sequences
  const ddsi_sertype* found = nullptr;
  ddsi_serdata* sd = nullptr;
  dds_sample_info_t info;
  if (w > 0 && r > 0 && dds_write(w, sample) >= 0 &&
      dds_takecdr(r, &sd, 1, &info, DDS_ANY_STATE) == 1) {
    found = sd->type;  // the topic keeps it
    ddsi_serdata_unref(sd);
  }
  dds_free(sample);
  if (r > 0) dds_delete(r);
  if (w > 0) dds_delete(w);
  return found;
}

dds_entity_t Context::writer_topic(const std::string& dds_name,
                                   const dds_topic_descriptor_t* descriptor,
                                   const ddsi_sertype** sertype) {
  const dds_entity_t pp = participant();
  std::lock_guard lock(dds_mutex_);
  auto key = std::make_pair(dds_name, std::string(descriptor->m_typename));
  auto it = writer_topics_.find(key);
  if (it == writer_topics_.end()) {
    ddsi_sertype* st = new_cdr_sertype(descriptor->m_typename);
    // Cyclone takes the sertype over, and answers with the one of the domain equal to it.
    const dds_entity_t t =
        dds_create_topic_sertype(pp, dds_name.c_str(), &st, nullptr, nullptr, nullptr);
    if (t < 0) ddsi_sertype_free(st);
    check_dds(t, "creating DDS topic '" + dds_name + "' of type " + descriptor->m_typename +
                     " for writing");
    it = writer_topics_.emplace(key, WriterTopic{t, st}).first;
  }
  *sertype = it->second.sertype;
  return it->second.topic;
}

dds_entity_t Context::shutdown_guard() {
  // A participant-less guard would outlive nothing; tie it to the participant.
  const dds_entity_t pp = participant();
  std::lock_guard lock(dds_mutex_);
  if (shutdown_guard_ <= 0) {
    shutdown_guard_ = dds_create_guardcondition(pp);
    check_dds(shutdown_guard_, "creating the shutdown guard condition");
    if (shutdown_) dds_set_guardcondition(shutdown_guard_, true);
  }
  return shutdown_guard_;
}

void Context::on_shutdown(std::function<void()> callback) {
  std::lock_guard lock(shutdown_mutex_);
  shutdown_callbacks_.push_back(std::move(callback));
}

void Context::shutdown() {
  if (shutdown_.exchange(true)) return;
  {
    std::lock_guard lock(dds_mutex_);
    if (shutdown_guard_ > 0) dds_set_guardcondition(shutdown_guard_, true);
  }
  std::vector<std::function<void()>> callbacks;
  {
    std::lock_guard lock(shutdown_mutex_);
    callbacks.swap(shutdown_callbacks_);
  }
  for (auto& cb : callbacks) cb();
}

Context::LocalTopic& Context::local_topic(const std::string& topic, std::type_index type) {
  LocalTopic& t = local_topics_[topic];
  if (t.type == typeid(void)) {
    t.type = type;
  } else if (t.type != type) {
    throw std::invalid_argument("topic '" + topic + "' is used with two message types in this " +
                                "process (" + t.type.name() + " and " + type.name() + ")");
  }
  return t;
}

void Context::refresh_snapshot(LocalTopic& t) {
  std::erase_if(t.sinks, [](const LocalSink& s) { return s.sink.expired(); });
  t.snapshot = std::make_shared<const std::vector<LocalSink>>(t.sinks);
}

bool Context::check_match(const std::string& topic, const QosProfile& offered,
                          const QosProfile& requested, std::vector<std::string>& warnings) {
  const std::string policies = incompatible_policies(offered, requested);
  if (policies.empty()) return true;
  incompatible_qos_.fetch_add(1);
  warnings.push_back("incompatible QoS on '" + topic + "': a subscription requesting " +
                     requested.describe() + " gets nothing from a publisher offering " +
                     offered.describe() + " in this process (" + policies +
                     "; over DDS they would not match either)");
  return false;
}

void Context::add_local_publisher(const std::string& topic, std::type_index type,
                                  const void* publisher, const QosProfile& qos) {
  std::vector<std::string> warnings;
  {
    std::lock_guard lock(local_mutex_);
    LocalTopic& t = local_topic(topic, type);
    const std::size_t depth =
        qos.history == History::kKeepAll ? SIZE_MAX : static_cast<std::size_t>(qos.depth);
    t.publishers.push_back(LocalPublisher{publisher, qos, depth, {}});
    for (const auto& s : t.sinks) {
      if (!s.sink.expired()) check_match(topic, qos, s.qos, warnings);
    }
  }
  for (const auto& w : warnings) logger_->warn("{}", w);
}

void Context::remove_local_publisher(const std::string& topic, const void* publisher) {
  std::lock_guard lock(local_mutex_);
  auto it = local_topics_.find(topic);
  if (it == local_topics_.end()) return;
  std::erase_if(it->second.publishers, [&](const LocalPublisher& p) { return p.id == publisher; });
}

void Context::add_local_subscription(const std::string& topic, std::type_index type,
                                     const std::shared_ptr<IntraProcessSink>& sink,
                                     const QosProfile& qos) {
  std::vector<std::shared_ptr<const void>> backlog;
  std::vector<std::string> warnings;
  {
    std::lock_guard lock(local_mutex_);
    LocalTopic& t = local_topic(topic, type);
    t.sinks.push_back(LocalSink{sink, sink.get(), qos});
    refresh_snapshot(t);
    for (const auto& p : t.publishers) {
      if (check_match(topic, p.qos, qos, warnings) && qos.transient_local() &&
          p.qos.transient_local()) {
        backlog.insert(backlog.end(), p.last.begin(), p.last.end());
      }
    }
  }
  for (const auto& w : warnings) logger_->warn("{}", w);
  for (const auto& m : backlog) sink->deliver(m);
}

void Context::remove_local_subscription(const std::string& topic, const IntraProcessSink* sink) {
  std::lock_guard lock(local_mutex_);
  auto it = local_topics_.find(topic);
  if (it == local_topics_.end()) return;
  std::erase_if(it->second.sinks,
                [&](const LocalSink& s) { return s.id == sink || s.sink.expired(); });
  refresh_snapshot(it->second);
}

std::size_t Context::publish_local(const std::string& topic, const void* publisher,
                                   const std::shared_ptr<const void>& message) {
  std::shared_ptr<const std::vector<LocalSink>> sinks;
  std::optional<QosProfile> offered;
  {
    std::lock_guard lock(local_mutex_);
    auto it = local_topics_.find(topic);
    if (it == local_topics_.end()) return 0;
    for (auto& p : it->second.publishers) {
      if (p.id != publisher) continue;
      offered = p.qos;
      if (p.qos.transient_local()) {
        if (p.last.size() >= p.depth && !p.last.empty()) p.last.erase(p.last.begin());
        p.last.push_back(message);
      }
    }
    sinks = it->second.snapshot;
  }
  if (!sinks) return 0;
  std::size_t delivered = 0;
  for (const auto& s : *sinks) {
    // A publisher the table does not know (none in the runtime) delivers to every sink.
    if (offered && !incompatible_policies(*offered, s.qos).empty()) continue;
    if (auto sink = s.sink.lock()) {
      sink->deliver(message);
      ++delivered;
    }
  }
  return delivered;
}

std::size_t Context::local_subscription_count(const std::string& topic) const {
  std::lock_guard lock(local_mutex_);
  auto it = local_topics_.find(topic);
  if (it == local_topics_.end()) return 0;
  return static_cast<std::size_t>(
      std::count_if(it->second.sinks.begin(), it->second.sinks.end(),
                    [](const LocalSink& s) { return !s.sink.expired(); }));
}

namespace {

int g_signal_pipe[2] = {-1, -1};
std::atomic<int> g_signal_count{0};

extern "C" void on_signal(int) {
  if (g_signal_count.fetch_add(1) > 0) _exit(130);
  const char byte = 1;
  [[maybe_unused]] ssize_t n = write(g_signal_pipe[1], &byte, 1);
}

}  // namespace

void install_signal_handlers(const std::shared_ptr<Context>& context) {
  static std::once_flag once;
  static std::vector<std::weak_ptr<Context>>* contexts = new std::vector<std::weak_ptr<Context>>();
  static std::mutex contexts_mutex;
  {
    std::lock_guard lock(contexts_mutex);
    contexts->push_back(context);
  }
  std::call_once(once, [] {
    if (pipe(g_signal_pipe) != 0) throw std::runtime_error("pipe() for signal handling failed");
    fcntl(g_signal_pipe[1], F_SETFL, O_NONBLOCK);
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    // A watcher thread turns the signal into a shutdown: nothing unsafe runs in the handler.
    std::thread([] {
      char byte;
      while (read(g_signal_pipe[0], &byte, 1) != 1) {
      }
      std::lock_guard lock(contexts_mutex);
      for (auto& w : *contexts) {
        if (auto c = w.lock()) c->shutdown();
      }
    }).detach();
  });
}

}  // namespace lookout::runtime
