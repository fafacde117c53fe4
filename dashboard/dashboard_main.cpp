// lookout_dashboard: watches a search over DDS and serves a live web page of it.
//
//   lookout_dashboard [--domain N] [--listen 127.0.0.1:8080] [--token T] [--frame-rate HZ]
//
// It subscribes to the search's topics (any process layout: they are found by DDS discovery)
// and, for several robots, to /fleet/report, /fleet/share and each reported robot's
// /<robot>/base/state; it publishes only a request for the whole plan when it missed a change,
// so the search never waits for it.
#include <signal.h>

#include <atomic>
#include <cstdlib>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>

#include "components/runtime/context.hpp"
#include "components/runtime/executor.hpp"
#include "components/runtime/logging.hpp"
#include "components/runtime/node.hpp"
#include "dashboard/auth.hpp"
#include "dashboard/dashboard_state.hpp"
#include "dashboard/images.hpp"
#include "dashboard/server.hpp"
#include "msg/all_types.hpp"
#include "tools/cli.hpp"

namespace {

using namespace lookout;
using namespace lookout::dashboard;

struct Args {
  int domain = -1;
  std::string listen = "127.0.0.1:8080";
  std::optional<std::string> token;
  double frame_rate = 5.0;
  double event_rate = 5.0;
  std::string log_level = "info";
};

constexpr const char* kUsage =
    "usage: lookout_dashboard [--domain N] [--listen HOST:PORT] [--token T] [--frame-rate HZ]\n"
    "                         [--event-rate HZ] [--log-level LEVEL]\n"
    "  --domain N        DDS domain (default: $LOOKOUT_DOMAIN_ID, else $ROS_DOMAIN_ID, else 0)\n"
    "  --listen H:P      address to serve the page on (default 127.0.0.1:8080; port 0: any)\n"
    "  --token T         token every request must carry (?token=T or 'Authorization: Bearer T');\n"
    "                    default $LOOKOUT_DASHBOARD_TOKEN; required off loopback\n"
    "  --frame-rate HZ   camera frames re-encoded per second at most (default 5)\n"
    "  --event-rate HZ   live updates pushed to each page per second at most (default 5)\n"
    "  --log-level L     trace, debug, info, warn, error (default info)\n";

[[noreturn]] void usage_error(const std::string& what) {
  std::cerr << "lookout_dashboard: " << what << "\n" << kUsage;
  std::exit(2);
}

double positive(const std::string& flag, const std::string& text, double max) {
  double v = 0;
  try {
    v = lookout::tools::parse_number(flag, text);
  } catch (const std::invalid_argument& e) {
    usage_error(e.what());
  }
  if (!(v > 0) || v > max) {
    usage_error(flag + " '" + text + "': expected a number above 0 and at most " +
                std::to_string(static_cast<int>(max)));
  }
  return v;
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage_error(flag + " needs a value");
      return argv[++i];
    };
    if (flag == "-h" || flag == "--help") {
      std::cout << kUsage;
      std::exit(0);
    } else if (flag == "--domain") {
      try {
        a.domain = static_cast<int>(lookout::tools::parse_integer(flag, value(), 0, 230));
      } catch (const std::invalid_argument& e) {
        usage_error(e.what());
      }
    } else if (flag == "--listen") {
      a.listen = value();
    } else if (flag == "--token") {
      a.token = value();
    } else if (flag == "--frame-rate") {
      a.frame_rate = positive(flag, value(), 60);
    } else if (flag == "--event-rate") {
      a.event_rate = positive(flag, value(), 60);
    } else if (flag == "--log-level") {
      a.log_level = value();
    } else {
      usage_error("unknown argument '" + flag + "'");
    }
  }
  return a;
}

// Drops a rejected sample with a warning, at most once a second per topic.
class Rejections {
 public:
  explicit Rejections(spdlog::logger& log) : log_(log) {}
  void operator()(const std::string& topic, const std::string& why) {
    if (why.empty()) return;
    std::lock_guard lock(mutex_);
    limits_[topic].warn(log_, "dropped a sample of {}: {}", topic, why);
  }

 private:
  spdlog::logger& log_;
  std::mutex mutex_;
  std::map<std::string, runtime::RateLimitedLog> limits_;
};

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse(argc, argv);
  spdlog::level::level_enum level{};
  ListenAddress listen;
  std::string token;
  try {
    level = runtime::parse_log_level(args.log_level);
    listen = parse_listen_address(args.listen);
    token = resolve_token(listen, args.token, std::getenv("LOOKOUT_DASHBOARD_TOKEN"));
  } catch (const std::exception& e) {
    std::cerr << "lookout_dashboard: " << e.what() << "\n";
    return 2;
  }

  // Signals are taken by one thread (sigwait) that shuts the context down; every other
  // thread, started below, inherits the blocked mask.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  signal(SIGPIPE, SIG_IGN);  // a browser that goes away is a failed write, not a crash

  try {
    runtime::ContextOptions co;
    co.domain_id = args.domain;
    auto context = runtime::Context::create(co);
    runtime::NodeOptions no;
    no.context = context;
    no.name = "dashboard";
    no.log_level = level;
    auto node = std::make_shared<runtime::Node>(no);
    auto& log = node->logger();
    auto state = std::make_shared<DashboardState>();
    Rejections reject(log);

    ServerOptions so;
    so.listen = listen;
    so.token = token;
    so.event_rate_hz = args.event_rate;
    DashboardServer server(so, state, node->logger_ptr());
    FrameEncoder encoder(
        args.frame_rate, [state](EncodedFrame f) { state->on_frame(std::move(f)); },
        node->logger_ptr());

    using namespace lookout_msgs::msg;
    namespace rt = lookout::runtime;
    auto keep_all = rt::QosProfile::latched();
    keep_all.history = rt::History::kKeepAll;
    std::vector<std::shared_ptr<void>> subs;
    subs.push_back(node->create_subscription<nav_msgs::msg::OccupancyGrid>(
        "/map", rt::QosProfile::latched(), [&](const nav_msgs::msg::OccupancyGrid& m) {
          try {
            reject("/map", state->on_map(m, encode_map_png(m)));
          } catch (const std::exception& e) {
            reject("/map", e.what());
          }
        }));
    subs.push_back(node->create_subscription<NavGraph>(
        "/nav_graph", rt::QosProfile::latched(),
        [&](const NavGraph& g) { reject("/nav_graph", state->on_graph(g)); }));
    subs.push_back(node->create_subscription<ViewPlan>(
        "/search/plan", rt::QosProfile::latched(),
        [&](const ViewPlan& p) { reject("/search/plan", state->on_plan(p)); }));
    // A change missed (or changes since the whole plan went by before it joined): ask the
    // planner for the whole plan, at most once a second.
    auto plan_request = node->create_publisher<PlanRequest>("/search/plan_request");
    auto asked = std::chrono::steady_clock::time_point{};
    subs.push_back(node->create_subscription<ViewPlanChanges>(
        "/search/plan_changes", rt::QosProfile::latched(64), [&](const ViewPlanChanges& c) {
          reject("/search/plan_changes", state->on_plan_changes(c));
          const auto now = std::chrono::steady_clock::now();
          if (const auto r = state->plan_request(); r && now - asked > std::chrono::seconds(1)) {
            asked = now;
            plan_request->publish(*r);
          }
        }));
    subs.push_back(node->create_subscription<BaseState>(
        "/base/state", "default",
        [&](const BaseState& b) { reject("/base/state", state->on_base(b)); }));
    subs.push_back(node->create_subscription<PtzState>(
        "/ptz/state", "default",
        [&](const PtzState& p) { reject("/ptz/state", state->on_ptz(p)); }));
    subs.push_back(node->create_subscription<SearchStatus>(
        "/search/status", rt::QosProfile::latched(),
        [&](const SearchStatus& s) { reject("/search/status", state->on_status(s)); }));
    subs.push_back(node->create_subscription<ObjectFound>(
        "/search/found", keep_all, [&](const ObjectFound& f) {
          const std::string why = state->on_found(f);
          reject("/search/found", why);
          if (why.empty()) {
            log.info("found '{}' at ({:.2f}, {:.2f}, {:.2f}) m", f.object, f.position.x,
                     f.position.y, f.position.z);
          }
        }));
    // Several robots (issue 27): each robot that reports on /fleet/report, and its own base
    // under its namespace, subscribed to when it first reports.
    std::set<std::string> robots_followed;
    subs.push_back(node->create_subscription<FleetReport>(
        "/fleet/report", "default", [&](const FleetReport& r) {
          const std::string why = state->on_fleet_report(r);
          reject("/fleet/report", why);
          if (!why.empty() || !robots_followed.insert(r.robot).second) return;
          log.info("robot '{}' of a fleet: following /{}/base/state", r.robot, r.robot);
          const std::string robot = r.robot;
          subs.push_back(node->create_subscription<BaseState>(
              "/" + robot + "/base/state", "default", [&, robot](const BaseState& b) {
                reject("/" + robot + "/base/state", state->on_robot_base(robot, b));
              }));
        }));
    subs.push_back(node->create_subscription<FleetShare>(
        "/fleet/share", rt::QosProfile::latched(),
        [&](const FleetShare& f) { reject("/fleet/share", state->on_fleet_share(f)); }));
    subs.push_back(node->create_subscription<Detections>(
        "/search/detections", "sensor_data",
        [&](const Detections& d) { reject("/search/detections", state->on_detections(d)); }));
    subs.push_back(node->create_subscription<sensor_msgs::msg::Image>(
        "/camera/image_raw", "sensor_data",
        [&](std::shared_ptr<const sensor_msgs::msg::Image> image) {
          encoder.submit(std::move(image));
        }));

    std::atomic<bool> signalled{false};
    std::thread signal_waiter([&] {
      int sig = 0;
      sigwait(&signals, &sig);
      signalled = true;
      context->shutdown();
    });
    log.info("serving {} (DDS domain {}){}", server.url(), context->domain_id(),
             token.empty() ? "" : ", token required");
    runtime::Executor executor(context);
    executor.add_node(node);
    executor.spin();
    log.info("stopping: {} camera frame(s) received, {} shown, {} dropped", encoder.submitted(),
             encoder.encoded(), encoder.dropped());
    executor.remove_node(node);
    // The waiter may still be in sigwait: wake it with a signal it is waiting for.
    if (!signalled) pthread_kill(signal_waiter.native_handle(), SIGTERM);
    signal_waiter.join();
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "lookout_dashboard: " << e.what() << "\n";
    return 1;
  }
}
