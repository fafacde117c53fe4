// bench_transport: publish-to-callback latency of images, intra-process and between two
// processes over loopback DDS, against a bare two-thread condition-variable handoff and against
// Cyclone's own ddsperf ping/pong (same configuration, same payload size) measured in the same
// run; 1080p at 30 Hz to another process, best effort (lost frames) and reliable (backlog); and
// the cost of a publish with no remote reader.
//
//   bench_transport [--count N] [--dds-only]   (parent: runs everything, prints a table)
//   bench_transport --role subscriber --width W --height H --count N   (the other process)
//   bench_transport --role rate --qos sensor_data|default --count N    (the 30 Hz receiver)
//
// Latency = time the callback starts - time just before publish(), on the steady clock, which
// on Linux is CLOCK_MONOTONIC and shared by every process of the machine.
#include <dds/ddsi/ddsi_serdata.h>
#include <fcntl.h>
#include <malloc.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <functional>
#include <iostream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "components/runtime/executor.hpp"
#include "components/runtime/node.hpp"
#include "components/runtime/sertype.hpp"
#include "msg/sensor_msgs.hpp"

extern char** environ;

namespace {

using namespace lookout::runtime;
using sensor_msgs::msg::Image;
using namespace std::chrono_literals;

int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
}

struct Stats {
  double median_us = 0, p99_us = 0;
  std::size_t n = 0;
};

Stats summarize(std::vector<int64_t> ns) {
  Stats s;
  s.n = ns.size();
  if (ns.empty()) return s;
  std::sort(ns.begin(), ns.end());
  s.median_us = ns[ns.size() / 2] / 1000.0;
  s.p99_us = ns[std::min(ns.size() - 1, (ns.size() * 99) / 100)] / 1000.0;
  return s;
}

std::shared_ptr<Image> make_image(uint32_t w, uint32_t h) {
  auto img = std::make_shared<Image>();
  img->width = w;
  img->height = h;
  img->encoding = "rgb8";
  img->step = w * 3;
  img->data.resize(static_cast<std::size_t>(img->step) * h);
  for (std::size_t i = 0; i < img->data.size(); ++i) img->data[i] = static_cast<uint8_t>(i * 31);
  return img;
}

void stamp(Image& m, int64_t ns) {
  m.header.stamp.sec = static_cast<int32_t>(ns / 1000000000);
  m.header.stamp.nanosec = static_cast<uint32_t>(ns % 1000000000);
}

int64_t stamp_ns(const Image& m) {
  return static_cast<int64_t>(m.header.stamp.sec) * 1000000000 + m.header.stamp.nanosec;
}

NodeOptions options(const std::shared_ptr<Context>& c, const std::string& name) {
  NodeOptions o;
  o.context = c;
  o.name = name;
  o.log_level = spdlog::level::warn;
  return o;
}

// The floor: hand a shared_ptr of the image to a waiting thread through a condition variable.
std::vector<int64_t> condvar_handoff(const std::shared_ptr<const Image>& image, int count) {
  std::mutex m;
  std::condition_variable cv;
  std::shared_ptr<const Image> slot;
  int64_t t0 = 0;
  std::atomic<bool> received{false};
  std::vector<int64_t> lat;
  lat.reserve(count);
  std::thread consumer([&] {
    for (int i = 0; i < count; ++i) {
      std::unique_lock lock(m);
      cv.wait(lock, [&] { return slot != nullptr; });
      lat.push_back(now_ns() - t0);
      slot.reset();
      received = true;
    }
  });
  for (int i = 0; i < count; ++i) {
    received = false;
    {
      std::lock_guard lock(m);
      t0 = now_ns();
      slot = image;
    }
    cv.notify_one();
    while (!received) std::this_thread::yield();
    std::this_thread::sleep_for(200us);
  }
  consumer.join();
  return lat;
}

// The same pre-built image is published every time (it is immutable once published), so the
// figure is the transport's alone: t0 is taken just before publish(), as in the handoff.
std::vector<int64_t> intra_process(const std::shared_ptr<const Image>& image, int count) {
  auto c = Context::create();
  auto pub_node = std::make_shared<Node>(options(c, "bench_pub"));
  auto sub_node = std::make_shared<Node>(options(c, "bench_sub"));
  std::vector<int64_t> lat;
  lat.reserve(count);
  std::atomic<int64_t> t0{0};
  std::atomic<bool> received{false};
  auto sub = sub_node->create_subscription<Image>("/bench/image", "sensor_data",
                                                  [&](std::shared_ptr<const Image>) {
                                                    lat.push_back(now_ns() - t0.load());
                                                    received = true;
                                                  });
  auto pub = pub_node->create_publisher<Image>("/bench/image", "sensor_data");
  Executor ex(c, 1);
  ex.add_node(pub_node);
  ex.add_node(sub_node);
  std::thread spinner([&] { ex.spin(); });
  std::this_thread::sleep_for(50ms);
  for (int i = 0; i < count; ++i) {
    received = false;
    t0 = now_ns();
    pub->publish(image);
    while (!received) std::this_thread::yield();
    std::this_thread::sleep_for(200us);
  }
  ex.cancel();
  spinner.join();
  return lat;
}

// Between processes the time travels in the message: a fresh copy is stamped just before each
// publish() (the copy is made before the stamp, so it is not counted).
Stats inter_process(const std::shared_ptr<Image>& base, int count, const char* self,
                    std::chrono::microseconds gap = {}) {
  const std::string w = std::to_string(base->width), h = std::to_string(base->height),
                    n = std::to_string(count);
  std::vector<std::string> args = {self,       "--role", "subscriber", "--width", w,
                                   "--height", h,        "--count",    n};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  int pipefd[2];
  if (pipe(pipefd) != 0) return {};
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, pipefd[1], 1);
  posix_spawn_file_actions_addclose(&fa, pipefd[0]);
  pid_t pid;
  posix_spawn(&pid, self, &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  close(pipefd[1]);

  auto c = Context::create();
  auto node = std::make_shared<Node>(options(c, "bench_remote_pub"));
  auto pub = node->create_publisher<Image>("/bench/remote_image", "default");
  const auto until = Clock::now() + 20s;
  while (pub->remote_subscription_count() == 0 && Clock::now() < until)
    std::this_thread::sleep_for(10ms);
  std::this_thread::sleep_for(500ms);  // discovery settles both ways
  if (gap.count() == 0) gap = base->data.size() > 1000000 ? 30ms : 2ms;
  // A few more than asked: the subscriber stops at `count` and a lost one must not hang it.
  for (int i = 0; i < count + count / 10 + 5; ++i) {
    auto m = std::make_unique<Image>(*base);
    stamp(*m, now_ns());
    pub->publish(std::move(m));
    std::this_thread::sleep_for(gap);
    int status;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      pid = -1;
      break;
    }
  }
  if (pid > 0) {
    int status;
    waitpid(pid, &status, 0);
  }
  char buf[256] = {0};
  const ssize_t r = read(pipefd[0], buf, sizeof(buf) - 1);
  close(pipefd[0]);
  Stats s;
  if (r > 0) std::sscanf(buf, "%lf %lf %zu", &s.median_us, &s.p99_us, &s.n);
  return s;
}

int subscriber_role(uint32_t w, uint32_t h, int count) {
  auto c = Context::create();
  auto node = std::make_shared<Node>(options(c, "bench_remote_sub"));
  std::vector<int64_t> lat;
  auto sub = node->create_subscription<Image>("/bench/remote_image", "default",
                                              [&](std::shared_ptr<const Image> m) {
                                                if (m->width == w && m->height == h) {
                                                  lat.push_back(now_ns() - stamp_ns(*m));
                                                }
                                              });
  Executor ex(c, 1);
  ex.add_node(node);
  ex.spin_until([&] { return static_cast<int>(lat.size()) >= count; }, 120s);
  const Stats s = summarize(lat);
  std::printf("%.3f %.3f %zu\n", s.median_us, s.p99_us, s.n);
  return 0;
}

// Where one sample's one-way time goes (`--trace`): a publisher and a receiver that make the very
// calls a Publisher and a Subscription make, timed between them. The publisher times
// idl::write_cdr + ddsi_serdata_from_ser_iov (serdata_of) and dds_writecdr; the receiver stamps
// the reader's data-available listener (Cyclone's receive thread, the sample in the reader's
// history), the waitset's wake-up (the thread that takes), dds_takecdr, read_serdata (the copy into
// the C++ message) and idl::validate, each as time since the stamp taken before serdata_of. The
// rest of a Subscription's path (the executor's scan and dispatch) is the loopback DDS row minus
// this total. Samples alternate between two writers of the topic: one of the project's sertype
// (what a Publisher writes with) and one of the idlc type's, the CDR copied into its sample (what
// a Publisher wrote before), so both are timed in one run.
// One call per sample (they come far apart); Cyclone may call it after the waitset's thread has
// already taken the sample, so the i-th call is matched with the i-th sample taken.
std::mutex g_listener_mutex;
std::vector<int64_t> g_listener_ns;

void on_trace_data(dds_entity_t, void*) {
  const int64_t t = now_ns();
  std::lock_guard lock(g_listener_mutex);
  g_listener_ns.push_back(t);
}

constexpr const char* kTraceTopic = "/bench/trace_image";

int trace_receiver_role(uint32_t w, uint32_t h, int count) {
  using TS = lookout::idl::TypeSupport<Image>;
  auto c = Context::create();
  const dds_entity_t topic = c->topic(dds_topic_name(kTraceTopic), TS::descriptor());
  dds_qos_t* q = QosProfile::defaults().to_dds();
  dds_listener_t* l = dds_create_listener(nullptr);
  dds_lset_data_available(l, on_trace_data);
  const dds_entity_t rd = dds_create_reader(c->participant(), topic, q, l);
  dds_delete_listener(l);
  dds_delete_qos(q);
  const dds_entity_t cond = dds_create_readcondition(rd, DDS_ANY_STATE);
  const dds_entity_t ws = dds_create_waitset(c->participant());
  dds_waitset_attach(ws, cond, 0);
  // Per kind of sample (0: written with the project's sertype, 1: copied into the idlc type's) and
  // sample, ns since the publisher's stamp: listener, wake, take, read, validate.
  std::vector<int64_t> at[2][5], t0s[2];
  std::vector<std::size_t> taken[2];  // which listener call each sample kept was
  const auto until = Clock::now() + 120s;
  std::size_t taken_count = 0;
  while ((static_cast<int>(at[0][1].size()) < count || static_cast<int>(at[1][1].size()) < count) &&
         Clock::now() < until) {
    if (dds_waitset_wait(ws, nullptr, 0, DDS_SECS(1)) <= 0) continue;
    const int64_t wake = now_ns();
    ddsi_serdata* sd = nullptr;
    dds_sample_info_t info;
    if (dds_takecdr(rd, &sd, 1, &info, DDS_ANY_STATE) != 1) continue;
    const int64_t take = now_ns();
    const std::size_t index = taken_count++;
    if (!info.valid_data) {
      ddsi_serdata_unref(sd);
      continue;
    }
    auto m = std::make_unique<Image>();
    const std::string problem = read_serdata(sd, ddsi_serdata_size(sd), *m);
    const int64_t read = now_ns();
    const std::string invalid = lookout::idl::validate(*m);
    const int64_t valid = now_ns();
    ddsi_serdata_unref(sd);
    if (!problem.empty() || !invalid.empty() || m->width != w || m->height != h) continue;
    const int64_t t0 = stamp_ns(*m);
    const int kind = m->header.frame_id == "idlc" ? 1 : 0;
    t0s[kind].push_back(t0);
    taken[kind].push_back(index);
    for (auto [k, t] :
         {std::pair{1, wake}, std::pair{2, take}, std::pair{3, read}, std::pair{4, valid}}) {
      at[kind][k].push_back(t - t0);
    }
  }
  std::lock_guard lock(g_listener_mutex);
  for (int kind = 0; kind < 2; ++kind) {
    for (std::size_t i = 0; i < taken[kind].size(); ++i) {
      if (taken[kind][i] < g_listener_ns.size()) {
        at[kind][0].push_back(g_listener_ns[taken[kind][i]] - t0s[kind][i]);
      }
    }
    for (auto& v : at[kind]) std::printf("%.3f ", summarize(v).median_us);
    std::printf("%zu\n", at[kind][1].size());
  }
  return 0;
}

// Of each kind of sample: [0] the project's sertype (what a Publisher writes), [1] the CDR copied
// into a sample of the idlc type's sertype (what a Publisher wrote before it), alternating.
struct Trace {
  double serdata_us[2] = {}, writecdr_us[2] = {};  // publisher, medians of each call
  double at_us[2][5] = {};                         // receiver, medians since the stamp
  std::size_t n[2] = {};
};

Trace trace_one_way(const std::shared_ptr<Image>& base, int count, std::chrono::microseconds gap,
                    const char* self) {
  using TS = lookout::idl::TypeSupport<Image>;
  const std::string w = std::to_string(base->width), h = std::to_string(base->height),
                    n = std::to_string(count);
  std::vector<std::string> args = {self,       "--role", "trace",   "--width", w,
                                   "--height", h,        "--count", n};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  int pipefd[2];
  if (pipe(pipefd) != 0) return {};
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, pipefd[1], 1);
  posix_spawn_file_actions_addclose(&fa, pipefd[0]);
  pid_t pid;
  posix_spawn(&pid, self, &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  close(pipefd[1]);

  auto c = Context::create();
  const ddsi_sertype* sertype[2] = {};
  const dds_entity_t topic[2] = {
      c->writer_topic(dds_topic_name(kTraceTopic), TS::descriptor(), &sertype[0]),
      c->topic(dds_topic_name(kTraceTopic), TS::descriptor())};
  sertype[1] = probe_sertype(c->participant(), topic[1], TS::descriptor());
  dds_qos_t* q = QosProfile::defaults().to_dds();
  const dds_entity_t wrs[2] = {dds_create_writer(c->participant(), topic[0], q, nullptr),
                               dds_create_writer(c->participant(), topic[1], q, nullptr)};
  dds_delete_qos(q);
  auto matched = [](dds_entity_t wr) {
    dds_publication_matched_status_t st{};
    return dds_get_publication_matched_status(wr, &st) >= 0 && st.current_count > 0;
  };
  const auto until = Clock::now() + 20s;
  while (!(matched(wrs[0]) && matched(wrs[1])) && Clock::now() < until)
    std::this_thread::sleep_for(10ms);
  std::this_thread::sleep_for(500ms);
  std::vector<int64_t> ser[2], write[2];
  for (int i = 0; i < 2 * (count + count / 10 + 5); ++i) {
    const int kind = i % 2;
    auto m = std::make_shared<Image>(*base);
    m->header.frame_id = kind == 0 ? "own" : "idlc";
    const int64_t t0 = now_ns();
    stamp(*m, t0);
    ddsi_serdata* sd = serdata_of(sertype[kind], *m, m);
    const int64_t t1 = now_ns();
    dds_writecdr(wrs[kind], sd);
    const int64_t t2 = now_ns();
    ser[kind].push_back(t1 - t0);
    write[kind].push_back(t2 - t1);
    std::this_thread::sleep_for(gap);
    int status;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      pid = -1;
      break;
    }
  }
  if (pid > 0) {
    int status;
    waitpid(pid, &status, 0);
  }
  char buf[1024] = {0};
  const ssize_t r = read(pipefd[0], buf, sizeof(buf) - 1);
  close(pipefd[0]);
  Trace t;
  for (int k = 0; k < 2; ++k) {
    t.serdata_us[k] = summarize(ser[k]).median_us;
    t.writecdr_us[k] = summarize(write[k]).median_us;
  }
  if (r > 0) {
    std::sscanf(buf, "%lf %lf %lf %lf %lf %zu %lf %lf %lf %lf %lf %zu", &t.at_us[0][0],
                &t.at_us[0][1], &t.at_us[0][2], &t.at_us[0][3], &t.at_us[0][4], &t.n[0],
                &t.at_us[1][0], &t.at_us[1][1], &t.at_us[1][2], &t.at_us[1][3], &t.at_us[1][4],
                &t.n[1]);
  }
  return t;
}

// Cyclone's own figure on the same configuration: ddsperf ping/pong round trip for a payload of
// `bytes` (its KS topic: a sequence of octets), median of its per-second medians after the first
// second. 0 when ddsperf is missing or prints nothing.
// `rate` ("500Hz") pings at that rate instead of upon each pong; `pong_mode` "waitset" has the
// pong take on a thread woken by a waitset, as a Subscription does (ddsperf's default: a listener,
// on Cyclone's receive thread).
double ddsperf_round_trip_us(std::size_t bytes, int seconds, const std::string& rate = "",
                             const std::string& pong_mode = "") {
  const char* domain = std::getenv("LOOKOUT_DOMAIN_ID");
  const std::string d = domain && *domain ? domain : "0";
  const std::string secs = std::to_string(seconds + 2), size = std::to_string(bytes);
  std::vector<std::string> pong_args = {"ddsperf", "-i", d, "-D", secs, "pong"};
  if (!pong_mode.empty()) pong_args.push_back(pong_mode);
  std::vector<char*> pong_argv;
  for (auto& a : pong_args) pong_argv.push_back(a.data());
  pong_argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  pid_t pong;
  if (posix_spawnp(&pong, "ddsperf", &fa, nullptr, pong_argv.data(), environ) != 0) {
    posix_spawn_file_actions_destroy(&fa);
    return 0;
  }
  posix_spawn_file_actions_destroy(&fa);
  const std::string cmd = "ddsperf -i " + d + " -D " + std::to_string(seconds) + " ping " + rate +
                          " size " + size + " waitset 2>/dev/null";
  std::vector<double> medians;
  if (FILE* f = popen(cmd.c_str(), "r")) {
    char line[1024];
    while (std::fgets(line, sizeof(line), f)) {
      // "... size 230400 mean 95.1us min 80.2us 50% 91.0us 90% ..."
      const char* p = std::strstr(line, " 50% ");
      if (p && std::strstr(line, " size ")) medians.push_back(std::atof(p + 5));
    }
    pclose(f);
  }
  kill(pong, SIGTERM);
  int status;
  waitpid(pong, &status, 0);
  if (medians.empty()) return 0;
  // The first second holds the start-up (discovery, first allocations).
  if (medians.size() > 2) medians.erase(medians.begin());
  std::sort(medians.begin(), medians.end());
  return medians[medians.size() / 2];
}

// ddsperf's own 30 Hz stream of `bytes` for `seconds` (pub and sub processes): what its
// subscriber counts received and lost, from its last report. {0, 0} when ddsperf is missing.
std::pair<std::size_t, std::size_t> ddsperf_30hz(std::size_t bytes, bool best_effort, int seconds) {
  const char* domain = std::getenv("LOOKOUT_DOMAIN_ID");
  const std::string d = domain && *domain ? domain : "0";
  const std::string mode = best_effort ? " -u" : "";
  const std::string sub =
      "ddsperf" + mode + " -i " + d + " -D " + std::to_string(seconds + 3) + " sub 2>/dev/null";
  const std::string pub = "ddsperf" + mode + " -i " + d + " -D " + std::to_string(seconds) +
                          " pub 30Hz size " + std::to_string(bytes) + " >/dev/null 2>&1 &";
  std::size_t received = 0, lost = 0;
  if (FILE* f = popen(sub.c_str(), "r")) {
    std::this_thread::sleep_for(300ms);
    if (std::system(pub.c_str()) != 0) {
      pclose(f);
      return {0, 0};
    }
    char line[1024];
    while (std::fgets(line, sizeof(line), f)) {
      // "... size 6220800 total 147 lost 0 delta 11 lost 0 rate ..."
      if (const char* p = std::strstr(line, " total ")) {
        std::sscanf(p, " total %zu lost %zu", &received, &lost);
      }
    }
    pclose(f);
  }
  return {received, lost};
}

// 1080p at 30 Hz to another process for `frames` frames: how many arrive, and the latency of
// the first and the last third (a growing backlog shows as the last third's being larger).
struct RateResult {
  std::size_t sent = 0, received = 0;
  double first_us = 0, last_us = 0;
};

RateResult at_30hz(const std::shared_ptr<Image>& base, const std::string& qos, int frames,
                   const char* self) {
  const std::string n = std::to_string(frames);
  std::vector<std::string> args = {self, "--role", "rate", "--qos", qos, "--count", n};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  int pipefd[2];
  if (pipe(pipefd) != 0) return {};
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, pipefd[1], 1);
  posix_spawn_file_actions_addclose(&fa, pipefd[0]);
  pid_t pid;
  posix_spawn(&pid, self, &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  close(pipefd[1]);

  auto c = Context::create();
  auto node = std::make_shared<Node>(options(c, "bench_rate_pub"));
  auto pub = node->create_publisher<Image>("/bench/rate_image", qos);
  const auto until = Clock::now() + 20s;
  while (pub->remote_subscription_count() == 0 && Clock::now() < until)
    std::this_thread::sleep_for(10ms);
  std::this_thread::sleep_for(500ms);
  RateResult r;
  auto next = Clock::now();
  for (int i = 0; i < frames; ++i) {
    std::this_thread::sleep_until(next);
    next += std::chrono::microseconds(33333);
    auto m = std::make_unique<Image>(*base);
    m->header.frame_id = std::to_string(i);
    stamp(*m, now_ns());
    pub->publish(std::move(m));
    ++r.sent;
  }
  int status;
  waitpid(pid, &status, 0);
  char buf[256] = {0};
  const ssize_t got = read(pipefd[0], buf, sizeof(buf) - 1);
  close(pipefd[0]);
  if (got > 0) std::sscanf(buf, "%zu %lf %lf", &r.received, &r.first_us, &r.last_us);
  return r;
}

int rate_role(const std::string& qos, int frames) {
  auto c = Context::create();
  auto node = std::make_shared<Node>(options(c, "bench_rate_sub"));
  std::vector<std::pair<int, int64_t>> got;  // frame number, latency
  auto last = Clock::now();
  auto sub = node->create_subscription<Image>(
      "/bench/rate_image", qos, [&](std::shared_ptr<const Image> m) {
        got.emplace_back(std::atoi(m->header.frame_id.c_str()), now_ns() - stamp_ns(*m));
        last = Clock::now();
      });
  Executor ex(c, 1);
  ex.add_node(node);
  // Until every frame came, or none for 2 s once the first did (the rest are lost).
  ex.spin_until(
      [&] {
        return static_cast<int>(got.size()) >= frames || (!got.empty() && Clock::now() - last > 2s);
      },
      std::chrono::seconds(30 + frames / 10));
  std::vector<int64_t> first, tail;
  for (auto [i, ns] : got) {
    if (i < frames / 3) first.push_back(ns);
    if (i >= frames - frames / 3) tail.push_back(ns);
  }
  std::printf("%zu %.3f %.3f\n", got.size(), summarize(first).median_us, summarize(tail).median_us);
  return 0;
}

// Where a received 1080p image's time goes once Cyclone has it: the serialized sample (taken
// once from a writer and reader of one raw participant) deserialized into a fresh message again
// and again, through Cyclone's C sample then from_c (the path before issue 25) and straight
// from the CDR (idl::read_cdr, the subscriptions' path); each with glibc mapping large blocks
// anew (its default) and with freed blocks kept (what the runtime sets, Context), in alternating
// rounds. Medians in microseconds: {C sample, direct} x {fresh, kept}. The other way too, with
// freed blocks kept: the message into a Cyclone sample through the C sample and Cyclone's
// serializer (what dds_write did before issue 25's write path) and as CDR straight from the
// message (idl::write_cdr, ddsi_serdata_from_ser_iov: what a Publisher hands dds_writecdr now).
struct DeserializeCost {
  double c_fresh_us = 0, direct_fresh_us = 0, c_kept_us = 0, direct_kept_us = 0;
  double serialize_c_us = 0, serialize_direct_us = 0, serialize_referenced_us = 0;
};

DeserializeCost deserialize_cost(const std::shared_ptr<const Image>& image, int count) {
  using TS = lookout::idl::TypeSupport<Image>;
  DeserializeCost cost;
  const char* id = std::getenv("LOOKOUT_DOMAIN_ID");
  const dds_entity_t pp =
      dds_create_participant(id ? static_cast<dds_domainid_t>(std::atoi(id)) : 0, nullptr, nullptr);
  const dds_entity_t topic =
      dds_create_topic(pp, TS::descriptor(), "bench_deserialize", nullptr, nullptr);
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  const dds_entity_t wr = dds_create_writer(pp, topic, q, nullptr);
  const dds_entity_t rd = dds_create_reader(pp, topic, q, nullptr);
  dds_delete_qos(q);
  TS::CType c{};
  lookout::idl::BorrowArena arena;
  TS::to_c(*image, c, arena);
  ddsi_serdata* sd = nullptr;
  dds_sample_info_t info;
  if (dds_write(wr, &c) < 0 || dds_takecdr(rd, &sd, 1, &info, 0) != 1) {
    dds_delete(pp);
    return cost;
  }
  auto through_c = [&] {
    auto m = std::make_unique<Image>();
    TS::CType cs{};
    ddsi_serdata_to_sample(sd, &cs, nullptr, nullptr);
    TS::from_c(cs, *m);
    dds_sample_free(&cs, TS::descriptor(), DDS_FREE_CONTENTS);
  };
  auto direct = [&] {
    auto m = std::make_unique<Image>();
    ddsrt_iovec_t ref{};
    ddsi_serdata* held = ddsi_serdata_to_ser_ref(sd, 0, ddsi_serdata_size(sd), &ref);
    lookout::idl::read_cdr(static_cast<const uint8_t*>(ref.iov_base), ref.iov_len, *m);
    ddsi_serdata_to_ser_unref(held, &ref);
  };
  auto serialize_c = [&] {
    TS::CType cs{};
    lookout::idl::BorrowArena a;
    TS::to_c(*image, cs, a);
    ddsi_serdata_unref(ddsi_serdata_from_sample(sd->type, SDK_DATA, &cs));
  };
  auto serialize_direct = [&] {
    ddsi_serdata_unref(lookout::runtime::serdata_of(sd->type, *image, image));
  };
  // What a Publisher hands dds_writecdr since the project's own sertype: the image referenced.
  ddsi_sertype* own = lookout::runtime::new_cdr_sertype(TS::descriptor()->m_typename);
  auto serialize_referenced = [&] {
    ddsi_serdata_unref(lookout::runtime::serdata_of(own, *image, image));
  };
  std::vector<int64_t> c_fresh, direct_fresh, c_kept, direct_kept, ser_c, ser_direct,
      ser_referenced;
  auto time = [](const std::function<void()>& f, std::vector<int64_t>& out) {
    const int64_t t0 = now_ns();
    f();
    out.push_back(now_ns() - t0);
  };
  const int rounds = 5, n = std::max(2, count / rounds);
  for (int round = 0; round < rounds; ++round) {
    // glibc's defaults: blocks above 128 KiB mapped on malloc, the heap trimmed above 128 KiB.
    mallopt(M_MMAP_THRESHOLD, 128 * 1024);
    mallopt(M_TRIM_THRESHOLD, 128 * 1024);
    for (int i = 0; i < n; ++i) time(through_c, c_fresh);
    for (int i = 0; i < n; ++i) time(direct, direct_fresh);
    mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
    mallopt(M_TRIM_THRESHOLD, 256 * 1024 * 1024);
    for (int i = 0; i < n; ++i) time(through_c, c_kept);
    for (int i = 0; i < n; ++i) time(direct, direct_kept);
    for (int i = 0; i < n; ++i) time(serialize_c, ser_c);
    for (int i = 0; i < n; ++i) time(serialize_direct, ser_direct);
    for (int i = 0; i < n; ++i) time(serialize_referenced, ser_referenced);
  }
  ddsi_serdata_unref(sd);
  ddsi_sertype_free(own);
  dds_delete(pp);
  return {summarize(c_fresh).median_us,       summarize(direct_fresh).median_us,
          summarize(c_kept).median_us,        summarize(direct_kept).median_us,
          summarize(ser_c).median_us,         summarize(ser_direct).median_us,
          summarize(ser_referenced).median_us};
}

// Median cost of one publish() call of a 1080p image.
struct PublishCost {
  double no_remote_us, intra_only_us, with_remote_us;
};

double median_call_us(const std::function<void()>& f, int count) {
  std::vector<int64_t> ns;
  for (int i = 0; i < count; ++i) {
    const int64_t t0 = now_ns();
    f();
    ns.push_back(now_ns() - t0);
  }
  return summarize(ns).median_us;
}

PublishCost publish_cost(int count, const char* self) {
  auto base = make_image(1920, 1080);
  std::shared_ptr<const Image> image = base;
  auto c = Context::create();
  auto node = std::make_shared<Node>(options(c, "bench_cost"));
  QosProfile q = QosProfile::sensor_data();
  q.depth = 1;
  auto local_sub =
      node->create_subscription<Image>("/bench/cost", q, [](std::shared_ptr<const Image>) {});
  auto pub = node->create_publisher<Image>("/bench/cost", q);
  PublishCost cost{};
  // Full publish(): local delivery, then the matched-reader check finds no remote reader.
  cost.no_remote_us = median_call_us([&] { pub->publish(image); }, count);
  // The intra-process delivery alone, with no DDS writer involved at all.
  cost.intra_only_us =
      median_call_us([&] { c->publish_local("/bench/cost", pub.get(), image); }, count);
  // For contrast: a remote reader exists, so publish() serializes the image.
  {
    pid_t pid;
    std::string topic_arg = "--cost-reader";
    std::vector<char*> argv = {const_cast<char*>(self), topic_arg.data(), nullptr};
    posix_spawn(&pid, self, nullptr, nullptr, argv.data(), environ);
    const auto until = Clock::now() + 20s;
    while (pub->remote_subscription_count() == 0 && Clock::now() < until)
      std::this_thread::sleep_for(10ms);
    if (pub->remote_subscription_count() > 0) {
      cost.with_remote_us = median_call_us([&] { pub->publish(image); }, std::min(count, 200));
    }
    kill(pid, SIGTERM);
    int status;
    waitpid(pid, &status, 0);
  }
  return cost;
}

int cost_reader_role() {
  auto c = Context::create();
  install_signal_handlers(c);
  auto node = std::make_shared<Node>(options(c, "bench_cost_reader"));
  QosProfile q = QosProfile::sensor_data();
  q.depth = 1;
  auto sub =
      node->create_subscription<Image>("/bench/cost", q, [](std::shared_ptr<const Image>) {});
  Executor ex(c, 1);
  ex.add_node(node);
  ex.spin();
  return 0;
}

// `--trace`: the stage breakdown of one sample's one way, each size with the usual gap between
// samples and with 200 us, beside ddsperf's round trip (its default, a waitset-woken pong, and
// pings at the rate the gap gives) and the real Publisher/Subscription path, in one run.
int trace_main(int count, const char* self) {
  std::printf("bench_transport --trace: %d messages per case; medians in microseconds\n", count);
  for (auto [width, height] : {std::pair{320u, 240u}, std::pair{1920u, 1080u}}) {
    const auto image = make_image(width, height);
    const std::size_t bytes = image->data.size();
    const auto usual = bytes > 1000000 ? std::chrono::microseconds(30000) : 2000us;
    // 1080p cannot come faster than every 30 ms without a backlog: only 320x240 is also sent
    // every 200 us.
    std::vector<std::chrono::microseconds> gaps = {usual};
    if (bytes < 1000000) gaps.push_back(200us);
    for (auto gap : gaps) {
      const std::string hz = std::to_string(1000000 / (gap.count() + 1)) + "Hz";
      const double rtt = ddsperf_round_trip_us(bytes, 5);
      const double rtt_ws = ddsperf_round_trip_us(bytes, 5, "", "waitset");
      const double rtt_rate = ddsperf_round_trip_us(bytes, 5, hz, "waitset");
      const Stats real = inter_process(image, count, self, gap);
      const Trace t = trace_one_way(image, count, gap, self);
      std::printf("%ux%u, %lld us between samples (n %zu + %zu):\n", width, height,
                  static_cast<long long>(gap.count()), t.n[0], t.n[1]);
      std::printf(
          "  ddsperf round trip: %.1f (pong listener), %.1f (pong waitset), %.1f (%s, "
          "pong waitset)\n",
          rtt, rtt_ws, rtt_rate, hz.c_str());
      std::printf("  Publisher/Subscription one way: %.1f\n", real.median_us);
      for (int k = 0; k < 2; ++k) {
        std::printf("  %s: publisher: serdata_of %.1f, dds_writecdr %.1f\n",
                    k == 0 ? "project's sertype" : "idlc sertype (copied)", t.serdata_us[k],
                    t.writecdr_us[k]);
        std::printf(
            "    receiver, since the stamp: listener %.1f, waitset wake %.1f, dds_takecdr "
            "%.1f, read_serdata %.1f, validate %.1f\n",
            t.at_us[k][0], t.at_us[k][1], t.at_us[k][2], t.at_us[k][3], t.at_us[k][4]);
      }
      std::fflush(stdout);
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int count = 1000;
  std::string role;
  bool dds_only = false, trace = false;
  uint32_t w = 0, h = 0;
  std::string qos = "default";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&] { return i + 1 < argc ? std::string(argv[++i]) : std::string("0"); };
    if (a == "--count")
      count = std::stoi(next());
    else if (a == "--role")
      role = next();
    else if (a == "--width")
      w = static_cast<uint32_t>(std::stoul(next()));
    else if (a == "--height")
      h = static_cast<uint32_t>(std::stoul(next()));
    else if (a == "--qos")
      qos = next();
    else if (a == "--cost-reader")
      role = "cost-reader";
    else if (a == "--dds-only")
      dds_only = true;
    else if (a == "--trace")
      trace = true;
    else {
      std::cerr << "usage: bench_transport [--count N] [--dds-only]\n";
      return 2;
    }
  }
  if (role == "subscriber") return subscriber_role(w, h, count);
  if (role == "cost-reader") return cost_reader_role();
  if (role == "rate") return rate_role(qos, count);
  if (role == "trace") return trace_receiver_role(w, h, count);
  spdlog::set_level(spdlog::level::warn);
  const char* self = "/proc/self/exe";

  if (trace) return trace_main(count, self);
  std::printf("bench_transport: %d messages per case; latencies in microseconds\n", count);
  std::printf("%-10s %-22s %10s %10s %8s\n", "image", "path", "median", "p99", "n");
  struct Row {
    std::string size;
    std::shared_ptr<Image> image;
    std::vector<int64_t> cv, intra;
    Stats dds;
    double ddsperf_rtt_us = 0;
  };
  std::vector<Row> rows;
  for (auto [width, height] : {std::pair{320u, 240u}, std::pair{1920u, 1080u}}) {
    rows.push_back({std::to_string(width) + "x" + std::to_string(height),
                    make_image(width, height),
                    {},
                    {},
                    {},
                    0});
  }
  // The in-process cases alternate in rounds, so drift in the machine's load hits all alike.
  const int rounds = 5;
  for (int round = 0; round < rounds && !dds_only; ++round) {
    for (auto& r : rows) {
      const int n = count / rounds;
      auto cv = condvar_handoff(r.image, n);
      r.cv.insert(r.cv.end(), cv.begin(), cv.end());
      auto intra = intra_process(r.image, n);
      r.intra.insert(r.intra.end(), intra.begin(), intra.end());
    }
  }
  // Lookout's DDS path and ddsperf alternate, so both see the same load.
  const int ddsperf_seconds = count >= 200 ? 8 : 5;
  for (auto& r : rows) {
    r.ddsperf_rtt_us = ddsperf_round_trip_us(r.image->data.size(), ddsperf_seconds);
    r.dds = inter_process(r.image, count, self);
  }
  for (const auto& r : rows) {
    for (auto [name, s] :
         {std::pair{"condvar handoff", summarize(r.cv)},
          std::pair{"intra-process", summarize(r.intra)}, std::pair{"loopback DDS", r.dds}}) {
      std::printf("%-10s %-22s %10.1f %10.1f %8zu\n", r.size.c_str(), name, s.median_us, s.p99_us,
                  s.n);
    }
    std::printf("%-10s %-22s %10.1f\n", r.size.c_str(), "ddsperf round trip", r.ddsperf_rtt_us);
  }
  // 30 Hz for 10 s (fewer in a smoke run).
  const int frames = std::min(300, std::max(30, count / 3));
  const auto full_hd = rows[1].image;
  const RateResult best_effort = at_30hz(full_hd, "sensor_data", frames, self);
  const RateResult reliable = at_30hz(full_hd, "default", frames, self);
  const int stream_seconds = frames / 30;
  const auto ddsperf_be = ddsperf_30hz(full_hd->data.size(), true, stream_seconds);
  const auto ddsperf_rel = ddsperf_30hz(full_hd->data.size(), false, stream_seconds);
  std::printf("\n1920x1080 at 30 Hz, %d frames:\n", frames);
  for (auto [name, r] : {std::pair{"best effort", best_effort}, std::pair{"reliable", reliable}}) {
    std::printf(
        "  %-12s received %zu of %zu (%zu lost); latency median, first third %.1f us, last third "
        "%.1f us\n",
        name, r.received, r.sent, r.sent - std::min(r.sent, r.received), r.first_us, r.last_us);
  }
  std::printf(
      "  ddsperf pub/sub 30 Hz, %d s: best effort received %zu, lost %zu; reliable received "
      "%zu, lost %zu\n",
      stream_seconds, ddsperf_be.first, ddsperf_be.second, ddsperf_rel.first, ddsperf_rel.second);
  const DeserializeCost des = deserialize_cost(rows[1].image, std::min(count, 200));
  std::printf(
      "\n1920x1080 received sample into a fresh message, median: C sample + from_c %.0f us, "
      "direct %.0f us (memory mapped anew); C sample + from_c %.0f us, direct %.0f us (freed "
      "blocks kept)\n",
      des.c_fresh_us, des.direct_fresh_us, des.c_kept_us, des.direct_kept_us);
  std::printf(
      "1920x1080 message into a Cyclone sample, median: C sample + Cyclone's serializer %.0f us, "
      "CDR straight from the message %.0f us (freed blocks kept); the project's sertype, the data "
      "referenced %.1f us\n",
      des.serialize_c_us, des.serialize_direct_us, des.serialize_referenced_us);
  const PublishCost cost = publish_cost(count, self);
  std::printf(
      "\n1920x1080 publish() call, median: no remote reader %.2f us, intra-process "
      "delivery alone %.2f us, with a remote reader %.1f us\n",
      cost.no_remote_us, cost.intra_only_us, cost.with_remote_us);
  std::printf("\nratios (goal):\n");
  for (const auto& r : rows) {
    std::printf("  %s intra / condvar median: %.2f (<= 2)\n", r.size.c_str(),
                summarize(r.intra).median_us / summarize(r.cv).median_us);
    std::printf("  %s DDS / intra median: %.1f (>= %s)\n", r.size.c_str(),
                r.dds.median_us / summarize(r.intra).median_us, r.size == "320x240" ? "5" : "100");
  }
  for (const auto& r : rows) {
    // The goal: one way at most twice half of ddsperf's round trip, i.e. at most its round trip.
    std::printf("  %s DDS one way / (ddsperf round trip / 2): %.2f (<= 2)\n", r.size.c_str(),
                r.ddsperf_rtt_us > 0 ? r.dds.median_us / (r.ddsperf_rtt_us / 2) : 0.0);
  }
  std::printf("  1080p 30 Hz best effort lost: %zu (0)\n",
              best_effort.sent - std::min(best_effort.sent, best_effort.received));
  std::printf("  1080p 30 Hz reliable lost: %zu (0), last / first third latency %.2f (<= 2)\n",
              reliable.sent - std::min(reliable.sent, reliable.received),
              reliable.first_us > 0 ? reliable.last_us / reliable.first_us : 0.0);
  std::printf("  1080p / 320x240 intra median: %.2f (<= 1.5)\n",
              summarize(rows[1].intra).median_us / summarize(rows[0].intra).median_us);
  std::printf("  1080p publish, no remote reader / intra-only: %.2f (<= 2)\n",
              cost.no_remote_us / cost.intra_only_us);
  return 0;
}
