// lookout_container: creates the components a launch file names and runs them.
//
//   lookout_container LAUNCH.yaml [--process NAME] [--only NAME] [--duration SECONDS]
//                                 [--domain N] [--check] [--set COMPONENT.KEY:=VALUE]...
//                                 [--resume RUN_DIR] [--log-level LEVEL]  (overrides the file's
//                                 levels)
//   lookout_container --run CLASS [--name NAME] [--namespace NS] [-p key:=value]...
//                                 [-r from:=to]... [--log-level LEVEL] [--duration SECONDS]
//   lookout_container --list
//
// A launch file whose components name several processes starts one child process per
// process (each `lookout_container LAUNCH --process NAME`) and supervises them: when one ends,
// the others are stopped, and the exit code is the first failure's; --process
// runs only that one, --only a single component (standalone mode). The whole launch file is
// validated before anything starts; a component that fails to start stops everything.
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "components/runtime/executor.hpp"
#include "components/runtime/launch.hpp"
#include "components/runtime/logging.hpp"
#include "components/runtime/registry.hpp"

namespace {

using namespace lookout::runtime;

struct Args {
  std::string launch;
  std::string process;
  bool process_given = false;
  std::string only;
  std::optional<double> duration;
  std::optional<int> domain;
  bool check = false;
  bool list = false;
  std::string run_class;
  std::string run_name;
  std::string run_namespace = "/";
  std::string log_level = "info";
  bool log_level_given = false;  // with a launch file: overrides every component's level
  std::vector<std::string> params;
  std::vector<std::string> remaps;
  std::vector<std::string> sets;
};

[[noreturn]] void usage_error(const std::string& what) {
  std::cerr << "lookout_container: " << what << "\n"
            << "usage: lookout_container LAUNCH.yaml [--process NAME] [--only NAME] "
               "[--duration SECONDS] [--domain N] [--check] [--set COMPONENT.KEY:=VALUE]... "
               "[--resume RUN_DIR] [--log-level LEVEL]\n"
            << "       lookout_container --run CLASS [--name NAME] [--namespace NS] "
               "[-p key:=value]... [-r from:=to]... [--log-level LEVEL] [--duration SECONDS]\n"
            << "       lookout_container --list\n";
  std::exit(2);
}

Args parse_args(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    std::string s = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage_error(s + " needs a value");
      return argv[++i];
    };
    auto number = [&](const std::string& v) {
      char* end = nullptr;
      double x = std::strtod(v.c_str(), &end);
      if (*end != '\0' || !(x >= 0)) usage_error(s + " needs a non-negative number, got " + v);
      return x;
    };
    if (s == "--process") {
      a.process = value();
      a.process_given = true;
    } else if (s == "--only") {
      a.only = value();
    } else if (s == "--duration") {
      a.duration = number(value());
    } else if (s == "--domain") {
      a.domain = static_cast<int>(number(value()));
    } else if (s == "--check") {
      a.check = true;
    } else if (s == "--list") {
      a.list = true;
    } else if (s == "--run") {
      a.run_class = value();
    } else if (s == "--name") {
      a.run_name = value();
    } else if (s == "--namespace") {
      a.run_namespace = value();
    } else if (s == "-p" || s == "--param") {
      a.params.push_back(value());
    } else if (s == "-r" || s == "--remap") {
      a.remaps.push_back(value());
    } else if (s == "--set") {
      a.sets.push_back(value());
    } else if (s == "--resume") {
      // The search whose results.json is in RUN_DIR goes on (the search manager is 'search').
      const std::string dir = value();
      a.sets.push_back("search.run_dir:=" + dir);
      a.sets.push_back("search.resume:=true");
    } else if (s == "--log-level") {
      a.log_level = value();
      a.log_level_given = true;
    } else if (s == "-h" || s == "--help") {
      usage_error("help");
    } else if (!s.empty() && s[0] == '-') {
      usage_error("unknown option " + s);
    } else if (a.launch.empty()) {
      a.launch = s;
    } else {
      usage_error("more than one launch file given");
    }
  }
  if (!a.list && a.launch.empty() && a.run_class.empty()) usage_error("no launch file given");
  return a;
}

// Creates every node first; only when all exist does anything run.
int run_nodes(const std::shared_ptr<Context>& context,
              const std::vector<std::pair<std::string, NodeOptions>>& specs, unsigned threads,
              std::optional<double> duration, bool check_only) {
  auto log = make_logger("container");
  std::vector<std::shared_ptr<Node>> nodes;
  try {
    for (const auto& [cls, options] : specs) {
      nodes.push_back(ComponentRegistry::instance().create(cls, options));
      log->debug("created {} ({})", nodes.back()->fully_qualified_name(), cls);
    }
  } catch (const std::exception& e) {
    std::cerr << "lookout_container: " << e.what() << "\n";
    return 1;
  }
  if (check_only) {
    std::cout << "launch file is valid: " << nodes.size() << " component(s)\n";
    return 0;
  }
  Executor executor(context, threads);
  for (const auto& n : nodes) executor.add_node(n);
  std::thread stopper;
  if (duration) {
    stopper = std::thread([context, d = *duration] {
      const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(d);
      while (context->ok() && std::chrono::steady_clock::now() < until) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      context->shutdown();
    });
  }
  log->info("running {} component(s) on DDS domain {} with {} thread(s)", nodes.size(),
            context->domain_id(), threads);
  executor.spin();
  log->info("shutting down");
  if (stopper.joinable()) stopper.join();
  for (const auto& n : nodes) executor.remove_node(n);
  return 0;
}

std::vector<pid_t> g_children;
volatile sig_atomic_t g_stopping = 0;  // a stop signal was forwarded

extern "C" void forward_signal(int sig) {
  g_stopping = 1;
  for (pid_t pid : g_children) kill(pid, sig);
}

// "exit code 3", or "signal 9 (137)": how a child ended, and its status as a shell gives it.
std::string describe_status(int status) {
  if (WIFSIGNALED(status)) {
    return "signal " + std::to_string(WTERMSIG(status)) + " (" +
           std::to_string(128 + WTERMSIG(status)) + ")";
  }
  return "exit code " + std::to_string(WEXITSTATUS(status));
}

// One child per process of the launch file, each in its own process group (a terminal's Ctrl-C
// reaches the supervisor only, which forwards it once); any child ending stops the others, and a
// child that has not stopped `stop_timeout` later is killed.
int supervise(const Args& a, const LaunchDescription& d, const char* self) {
  constexpr auto kStopTimeout = std::chrono::seconds(10);
  auto log = make_logger("launch");
  struct sigaction sa {};
  sa.sa_handler = forward_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  // No signal is handled while a child is being started: the child must not run the supervisor's
  // handler (it would swallow the SIGTERM its parent's death sends), and g_children must be whole
  // when the handler reads it.
  sigset_t stop_signals, before;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  const pid_t supervisor = getpid();
  std::map<pid_t, std::string> names;
  // Starts `process` as a child; false when fork fails.
  auto start = [&](const std::string& process) {
    std::vector<std::string> args = {self, a.launch, "--process", process};
    if (a.duration) args.insert(args.end(), {"--duration", std::to_string(*a.duration)});
    for (const auto& set : a.sets) args.insert(args.end(), {"--set", set});
    if (a.domain) args.insert(args.end(), {"--domain", std::to_string(*a.domain)});
    if (a.log_level_given) args.insert(args.end(), {"--log-level", a.log_level});
    sigprocmask(SIG_BLOCK, &stop_signals, &before);
    pid_t pid = fork();
    if (pid < 0) {
      std::perror("fork");
      sigprocmask(SIG_SETMASK, &before, nullptr);
      return false;
    }
    if (pid == 0) {
      setpgid(0, 0);
      signal(SIGINT, SIG_DFL);
      signal(SIGTERM, SIG_DFL);
      // The children end with the supervisor even when it is killed outright (SIGKILL), so no
      // orphan goes on publishing on the domain. A signal pending from now on ends the child at
      // once when unblocked (default action), or reaches its own handlers after exec.
      prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (getppid() != supervisor) _exit(1);
      sigprocmask(SIG_SETMASK, &before, nullptr);
      std::vector<char*> argv;
      for (auto& arg : args) argv.push_back(arg.data());
      argv.push_back(nullptr);
      execv(self, argv.data());
      std::perror("execv");
      _exit(127);
    }
    setpgid(pid, pid);  // also here: whichever runs first, the group exists before a signal
    g_children.push_back(pid);
    names[pid] = process;
    sigprocmask(SIG_SETMASK, &before, nullptr);
    log->info("started process '{}' (pid {})", process, pid);
    return true;
  };
  for (const auto& process : d.processes()) {
    if (!start(process)) {
      forward_signal(SIGTERM);
      return 1;
    }
  }
  int result = 0;
  // Processes to start again (respawn: true), and when.
  std::vector<std::pair<std::string, std::chrono::steady_clock::time_point>> respawn_at;
  std::optional<std::chrono::steady_clock::time_point> kill_at;
  while (!g_children.empty() || (!respawn_at.empty() && !g_stopping)) {
    for (auto it = respawn_at.begin(); it != respawn_at.end();) {
      if (g_stopping || std::chrono::steady_clock::now() < it->second) {
        ++it;
        continue;
      }
      if (!start(it->first)) {
        forward_signal(SIGTERM);
        result = 1;
      }
      it = respawn_at.erase(it);
    }
    int status = 0;
    const pid_t pid = g_children.empty() ? 0 : waitpid(-1, &status, WNOHANG);
    if (pid < 0 && errno != EINTR) break;
    if (pid <= 0) {
      if (g_stopping && !kill_at) kill_at = std::chrono::steady_clock::now() + kStopTimeout;
      if (kill_at && std::chrono::steady_clock::now() >= *kill_at) {
        for (pid_t c : g_children) {
          log->warn("process '{}' (pid {}) has not stopped {} s after SIGTERM: sending SIGKILL",
                    names[c], c, kStopTimeout.count());
          kill(c, SIGKILL);
        }
        kill_at = std::chrono::steady_clock::now() + std::chrono::hours(1);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      continue;
    }
    sigprocmask(SIG_BLOCK, &stop_signals, &before);
    std::erase(g_children, pid);
    sigprocmask(SIG_SETMASK, &before, nullptr);
    if (d.respawns(names[pid]) && !g_stopping && !kill_at) {
      const double delay = d.respawn_delay(names[pid]);
      log->warn("process '{}' (pid {}) ended: {}; respawning it in {:.1f} s", names[pid], pid,
                describe_status(status), delay);
      respawn_at.emplace_back(names[pid],
                              std::chrono::steady_clock::now() +
                                  std::chrono::milliseconds(static_cast<long>(delay * 1000.0)));
      continue;
    }
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (!ok && result == 0)
      result = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    if (g_children.empty()) {
      log->info("process '{}' (pid {}) ended: {}", names[pid], pid, describe_status(status));
      respawn_at.clear();
      break;
    }
    // One process ending ends the launch (a finished search, or a failure): stop the others,
    // once (a second signal makes a process quit at once, without its shutdown).
    log->info("process '{}' (pid {}) ended: {}; {} the other {}", names[pid], pid,
              describe_status(status), g_stopping ? "waiting for" : "stopping", g_children.size());
    if (!g_stopping) forward_signal(SIGTERM);
    if (!kill_at) kill_at = std::chrono::steady_clock::now() + kStopTimeout;
  }
  return result;
}

}  // namespace

int main(int argc, char** argv) {
  const Args a = parse_args(argc, argv);
  auto& registry = ComponentRegistry::instance();
  if (a.list) {
    for (const auto& name : registry.class_names()) {
      std::cout << name << "\n    " << registry.description(name) << "\n";
    }
    return 0;
  }
  try {
    if (!a.run_class.empty()) {
      NodeOptions o;
      o.name = a.run_name.empty() ? "component" : a.run_name;
      o.namespace_ = a.run_namespace;
      o.log_level = parse_log_level(a.log_level);
      for (const auto& p : a.params) o.parameters.insert(parse_parameter_argument(p));
      for (const auto& r : a.remaps) {
        auto [key, value] = parse_parameter_argument(r);
        o.remappings[key] = value.value.Scalar();
      }
      o.where = SourceLocation{"command line", 0};
      ContextOptions co;
      if (a.domain) co.domain_id = *a.domain;
      auto context = Context::create(co);
      o.context = context;
      install_signal_handlers(context);
      return run_nodes(context, {{a.run_class, o}}, 2, a.duration, a.check);
    }

    LaunchDescription d =
        load_launch_file(a.launch, [&](const std::string& c) { return registry.contains(c); });
    // Command-line overrides of launch-file parameters: --set camera.rate:=10.
    for (const auto& set : a.sets) d.set_parameter(set);
    if (a.log_level_given) {
      const auto level = parse_log_level(a.log_level);
      for (auto& c : d.components) c.log_level = level;
    }
    const auto processes = d.processes();
    if (!a.process_given && a.only.empty() && processes.size() > 1 && !a.check) {
      return supervise(a, d, "/proc/self/exe");
    }
    ContextOptions co;
    co.domain_id = a.domain ? *a.domain : d.domain_id.value_or(-1);
    auto context = Context::create(co);
    install_signal_handlers(context);
    std::vector<std::pair<std::string, NodeOptions>> specs;
    for (const auto& c : d.components) {
      if (!a.only.empty() ? c.name != a.only : (a.process_given && c.process != a.process)) {
        continue;
      }
      specs.emplace_back(c.class_name, d.node_options(c, context));
    }
    if (specs.empty()) {
      std::cerr << "lookout_container: " << a.launch << ": no component matches "
                << (a.only.empty() ? "process '" + a.process + "'" : "'" + a.only + "'") << "\n";
      return 2;
    }
    return run_nodes(context, specs, d.threads, a.duration, a.check);
  } catch (const std::exception& e) {
    std::cerr << "lookout_container: " << e.what() << "\n";
    return 2;
  }
}
