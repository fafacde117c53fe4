// lookout search: asks a running system for a search over DDS (/search/request) and follows it
// to the end: the status as it changes, each object as it is found, and the outcome.
//
//   lookout search [--objects A,B] [--rooms 0,2] [--planner grid|octomap|exhaustive]
//                  [--id N] [--domain N] [--timeout SECONDS]
//
// Exit status: 0 when the search ends (found or not), 1 when it is refused or fails, 2 on bad
// arguments, 3 when nothing answers or it does not end within the timeout.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "components/runtime/executor.hpp"
#include "components/runtime/node.hpp"
#include "idl/names.hpp"
#include "msg/lookout_msgs.hpp"
#include "tools/cli.hpp"

namespace {

using namespace lookout;
using lookout_msgs::msg::SearchStatus;

struct Options {
  lookout_msgs::msg::SearchRequest request;
  int domain = -1;
  double timeout = 3600.0;
};

const tools::Usage cli("lookout search",
                       "usage: lookout search [--objects A,B] [--rooms 0,2] "
                       "[--planner grid|octomap|exhaustive]\n"
                       "                      [--id N] [--domain N] [--timeout SECONDS]\n");

[[noreturn]] void usage(const std::string& what) {
  cli.fail(what);
}

Options parse(int argc, char** argv) {
  Options o;
  // Unique enough to differ from the container's automatic search (1) and earlier requests.
  o.request.request_id = static_cast<uint32_t>(std::chrono::system_clock::now().time_since_epoch() /
                                               std::chrono::milliseconds(1));
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") usage("asks for a search and follows it");
    const std::string v = cli.value(argc, argv, i);
    if (a == "--objects") {
      o.request.objects = tools::split_list(v);
    } else if (a == "--rooms") {
      for (const auto& r : tools::split_list(v))
        o.request.rooms.push_back(static_cast<int32_t>(cli.integer(a, r, 0, 1 << 30)));
    } else if (a == "--planner") {
      if (v != "grid" && v != "octomap" && v != "exhaustive") {
        usage("--planner: '" + v + "' is not grid, octomap or exhaustive");
      }
      o.request.planner = v;
    } else if (a == "--id") {
      o.request.request_id = static_cast<uint32_t>(cli.integer(a, v, 2, 0xffffffffLL));
    } else if (a == "--domain") {
      o.domain = static_cast<int>(cli.integer(a, v, 0, 232));
    } else if (a == "--timeout") {
      o.timeout = cli.number(a, v);
      if (!(o.timeout > 0)) usage("--timeout must be positive");
    } else {
      usage("unknown option " + a);
    }
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  const Options opt = parse(argc, argv);
  runtime::ContextOptions co;
  co.domain_id = opt.domain;
  auto context = runtime::Context::create(co);
  runtime::NodeOptions no;
  no.context = context;
  no.name = "lookout_search";
  auto node = std::make_shared<runtime::Node>(no);
  const uint32_t id = opt.request.request_id;
  std::optional<SearchStatus> last;
  bool heard = false;
  std::size_t found = 0;
  auto status_sub = node->create_subscription<SearchStatus>(
      "/search/status", runtime::QosProfile::latched(), [&](const SearchStatus& s) {
        if (s.request_id != id) return;
        heard = true;
        if (!last || last->state != s.state || last->node_id != s.node_id ||
            last->objects_left.size() != s.objects_left.size() || s.state >= SearchStatus::DONE) {
          std::printf(
              "[%s] room %d, node %d, %u of %u views, %zu object(s) left, %u images, "
              "robot time %.0f s: %s\n",
              idl::search_state_name(s.state), s.room_id, s.node_id, s.views_done, s.views_total,
              s.objects_left.size(), s.images_taken, s.robot_time, s.message.c_str());
          std::fflush(stdout);
        }
        last = s;
      });
  runtime::QosProfile keep_all = runtime::QosProfile::latched();
  keep_all.history = runtime::History::kKeepAll;
  auto found_sub = node->create_subscription<lookout_msgs::msg::ObjectFound>(
      "/search/found", keep_all, [&](const lookout_msgs::msg::ObjectFound& f) {
        if (f.request_id != id) return;
        ++found;
        std::printf("found %s at (%.2f, %.2f, %.2f) m, %.2f m away by %s\n", f.object.c_str(),
                    f.position.x, f.position.y, f.position.z, f.distance,
                    idl::distance_method_name(f.distance_method));
        std::fflush(stdout);
      });
  auto pub = node->create_publisher<lookout_msgs::msg::SearchRequest>("/search/request");
  runtime::Executor ex(context);
  ex.add_node(node);
  std::printf("request %u on domain %d\n", id, context->domain_id());
  const auto ended = [&] { return last && last->state >= SearchStatus::DONE; };
  // Sent until the search manager answers: over DDS it may not be matched yet.
  for (int i = 0; i < 30 && !heard; ++i) {
    if (pub->remote_subscription_count() > 0) pub->publish(opt.request);
    ex.spin_until([&] { return heard; }, std::chrono::seconds(1));
  }
  if (!heard) {
    std::cerr << "lookout search: no search manager answered on domain " << context->domain_id()
              << " within 30 s\n";
    return 3;
  }
  if (!ex.spin_until(ended, std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                std::chrono::duration<double>(opt.timeout)))) {
    std::cerr << "lookout search: the search did not end within " << opt.timeout << " s\n";
    return 3;
  }
  ex.spin_until([] { return false; }, std::chrono::milliseconds(200));  // the last finds
  std::printf("%zu object(s) found\n", found);
  return last->state == SearchStatus::DONE ? 0 : 1;
}
