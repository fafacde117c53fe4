// bench_transport: publish-to-callback latency of images, intra-process and between two
// processes over loopback DDS, against a bare two-thread condition-variable handoff measured in
// the same run; and the cost of a publish with no remote reader.
//
//   bench_transport [--count N]          (parent: runs everything, prints a table)
//   bench_transport --role subscriber --width W --height H --count N   (the other process)
//
// Latency = time the callback starts - time just before publish(), on the steady clock, which
// on Linux is CLOCK_MONOTONIC and shared by every process of the machine.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "components/runtime/executor.hpp"
#include "components/runtime/node.hpp"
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
Stats inter_process(const std::shared_ptr<Image>& base, int count, const char* self) {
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
  const auto gap = base->data.size() > 1000000 ? 30ms : 2ms;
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

}  // namespace

int main(int argc, char** argv) {
  int count = 1000;
  std::string role;
  bool dds_only = false;
  uint32_t w = 0, h = 0;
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
    else if (a == "--cost-reader")
      role = "cost-reader";
    else if (a == "--dds-only")
      dds_only = true;
    else {
      std::cerr << "usage: bench_transport [--count N]\n";
      return 2;
    }
  }
  if (role == "subscriber") return subscriber_role(w, h, count);
  if (role == "cost-reader") return cost_reader_role();
  spdlog::set_level(spdlog::level::warn);
  const char* self = "/proc/self/exe";

  std::printf("bench_transport: %d messages per case; latencies in microseconds\n", count);
  std::printf("%-10s %-22s %10s %10s %8s\n", "image", "path", "median", "p99", "n");
  struct Row {
    std::string size;
    std::shared_ptr<Image> image;
    std::vector<int64_t> cv, intra;
    Stats dds;
  };
  std::vector<Row> rows;
  for (auto [width, height] : {std::pair{320u, 240u}, std::pair{1920u, 1080u}}) {
    rows.push_back({std::to_string(width) + "x" + std::to_string(height),
                    make_image(width, height),
                    {},
                    {},
                    {}});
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
  for (auto& r : rows) r.dds = inter_process(r.image, count, self);
  for (const auto& r : rows) {
    for (auto [name, s] :
         {std::pair{"condvar handoff", summarize(r.cv)},
          std::pair{"intra-process", summarize(r.intra)}, std::pair{"loopback DDS", r.dds}}) {
      std::printf("%-10s %-22s %10.1f %10.1f %8zu\n", r.size.c_str(), name, s.median_us, s.p99_us,
                  s.n);
    }
  }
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
  std::printf("  1080p / 320x240 intra median: %.2f (<= 1.5)\n",
              summarize(rows[1].intra).median_us / summarize(rows[0].intra).median_us);
  std::printf("  1080p publish, no remote reader / intra-only: %.2f (<= 2)\n",
              cost.no_remote_us / cost.intra_only_us);
  return 0;
}
