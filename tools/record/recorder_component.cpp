#include "tools/record/recorder_component.hpp"

#include <dds/ddsi/ddsi_serdata.h>

#include <time.h>

#include <chrono>
#include <filesystem>

#include "components/runtime/registry.hpp"
#include "idl/type_registry.hpp"
#include "msg/all_types.hpp"
#include "tools/record/bag_dds.hpp"

namespace lookout::record {

namespace {

uint64_t now_ns() {
  return static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                   std::chrono::system_clock::now().time_since_epoch())
                                   .count());
}

}  // namespace

Recorder::Recorder(const runtime::NodeOptions& options) : Node(options) {
  topics_ = declare_parameter<std::vector<std::string>>(
      "topics", {}, {"topics to record (empty: every topic with a Lookout type)"});
  for (auto& t : topics_) {
    if (t.empty() || t[0] != '/') t = "/" + t;
  }
  out_ = declare_parameter<std::string>("out", "", {"the MCAP file to write"});
  if (out_.empty()) reject_parameter("out", "the MCAP file to write is required");
  max_size_mb_ = declare_parameter<double>(
      "max_size", 0.0, {"megabytes at which recording stops (0: no limit)", 0.0, 1e9});
  const double chunk_kb =
      declare_parameter<double>("chunk_size", 4096.0, {"KiB a chunk holds", 1.0, 1048576.0});
  queue_limit_ = static_cast<std::size_t>(declare_parameter<double>(
      "queue", 256.0, {"messages waiting to be written before more are dropped", 1.0, 1e6}));
  // The file is created when the component runs, not here: `lookout_container --check`
  // constructs components, and must not truncate a recording.
  const std::filesystem::path parent = std::filesystem::path(out_).parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent)) {
    reject_parameter("out", "the folder " + parent.string() + " does not exist");
  }
  writer_options_ =
      mcap::WriterOptions{"ros2", "lookout Recorder", static_cast<std::size_t>(chunk_kb * 1024.0)};
  discovery_ = dds_create_reader(context()->participant(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION,
                                 nullptr, nullptr);
  runtime::check_dds(discovery_, "creating the discovery reader");
  thread_ = std::thread([this] { write_loop(); });
  timer_ = create_timer(std::chrono::milliseconds(250), [this] { discover(); });
  logger().info("recording {} to {}", topics_.empty() ? "every topic" : "its topics", out_);
}

Recorder::~Recorder() {
  timer_.reset();
  subscriptions_.clear();
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  dds_delete(discovery_);
  if (!writer_) return;  // it never ran: no file
  try {
    writer_->close();
    logger().info("wrote {} message(s) to {} ({} dropped; its thread used {:.2f} s of CPU)",
                  written_.load(), out_, dropped_.load(), thread_cpu_s_);
  } catch (const std::exception& e) {
    logger().error("{}", e.what());
  }
}

template <class T>
void Recorder::subscribe(const std::string& topic, uint16_t channel,
                         const runtime::QosProfile& qos) {
  using TS = idl::TypeSupport<T>;
  const ddsi_sertype* sertype =
      bag::sertype_of(context()->participant(), TS::descriptor(), TS::kRosName);
  auto sub =
      create_subscription<T>(topic, qos, [this, channel, sertype](std::shared_ptr<const T> m) {
        // Only the pointer is queued here; the writer thread serializes.
        enqueue({channel, now_ns(), [m = std::move(m), sertype](std::vector<uint8_t>& out) {
                   bag::to_cdr(sertype, *m, out);
                 }});
      });
  subscriptions_.push_back(sub);
}

void Recorder::discover() {
  {
    std::lock_guard lock(mutex_);
    if (full_) return;
    if (!writer_) {
      try {
        writer_ = std::make_unique<mcap::Writer>(out_, writer_options_);
      } catch (const mcap::McapError& e) {
        logger().error("not recording: {}", e.what());
        full_ = true;
        return;
      }
    }
  }
  const std::set<std::string> wanted(topics_.begin(), topics_.end());
  // Its own process's publishers too: they are where the zero-copy messages come from.
  for (const auto& [topic, t] : bag::discover(discovery_)) {
    if (recorded_.count(topic) || skipped_.count(topic)) continue;
    if (!wanted.empty() && !wanted.count(topic)) continue;
    const idl::TypeInfo* type = idl::find_type(t.type_name);
    if (!type) {
      logger().warn("not recording {}: its type {} is not a Lookout type", topic, t.type_name);
      skipped_.insert(topic);
      continue;
    }
    uint16_t channel = 0;
    {
      std::lock_guard lock(mutex_);
      auto schema = schemas_.find(type->ros_name);
      if (schema == schemas_.end()) {
        schema = schemas_
                     .emplace(type->ros_name,
                              writer_->add_schema(type->ros_name, "ros2msg", type->msg_definition))
                     .first;
      }
      channel =
          writer_->add_channel(schema->second, topic, "cdr",
                               {{"offered_qos_profiles", bag::offered_qos_profiles(t.writers)}});
    }
    const runtime::QosProfile qos = bag::matching_profile(t.writers, 100);
    idl::for_each_message_type([&]<class T>() {
      if (idl::TypeSupport<T>::kTypeName == t.type_name) subscribe<T>(topic, channel, qos);
    });
    recorded_.insert(topic);
    logger().info("recording {} [{}] ({})", topic, type->ros_name, qos.describe());
  }
}

void Recorder::enqueue(Pending p) {
  {
    std::lock_guard lock(mutex_);
    if (full_ || stopping_) return;
    if (queue_.size() >= queue_limit_) {
      dropped_.fetch_add(1);
      return;
    }
    queue_.push_back(std::move(p));
  }
  cv_.notify_one();
}

void Recorder::write_loop() {
  using Clock = std::chrono::steady_clock;
  std::vector<uint8_t> bytes;
  Clock::time_point chunk_opened;
  std::unique_lock lock(mutex_);
  for (;;) {
    cv_.wait_for(lock, std::chrono::milliseconds(200),
                 [&] { return stopping_ || !queue_.empty(); });
    while (!queue_.empty()) {
      Pending p = std::move(queue_.front());
      queue_.pop_front();
      lock.unlock();
      p.serialize(bytes);  // outside the lock: the executors keep queueing
      p.serialize = nullptr;
      lock.lock();
      if (bytes.empty() || full_) continue;
      try {
        if (!writer_->chunk_open()) chunk_opened = Clock::now();
        writer_->write(p.channel, p.log_time, p.log_time, bytes.data(), bytes.size());
        written_.fetch_add(1);
        if (max_size_mb_ > 0 &&
            static_cast<double>(writer_->size()) >= max_size_mb_ * 1024.0 * 1024.0) {
          logger().info("{} reached max_size {} MB: recording stops", out_, max_size_mb_);
          full_ = true;
          queue_.clear();
        }
      } catch (const std::exception& e) {
        logger().error("recording stops: {}", e.what());
        full_ = true;
        queue_.clear();
      }
    }
    try {
      if (writer_ && writer_->chunk_open() &&
          Clock::now() - chunk_opened > std::chrono::seconds(1)) {
        writer_->flush_chunk();
      }
    } catch (const std::exception& e) {
      logger().error("recording stops: {}", e.what());
      full_ = true;
    }
    if (stopping_) {
      // What recording cost (serializing and writing; the executors only queue), for the log.
      timespec cpu{};
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu);
      thread_cpu_s_ = static_cast<double>(cpu.tv_sec) + static_cast<double>(cpu.tv_nsec) * 1e-9;
      return;
    }
  }
}

}  // namespace lookout::record

LOOKOUT_REGISTER_COMPONENT(lookout::record::Recorder, "lookout::record::Recorder",
                           "records topics to an MCAP file (ros2 profile), zero-copy in-process")
