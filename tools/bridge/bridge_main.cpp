// lookout bridge: the Foxglove WebSocket protocol over DDS, so Foxglove (or anything speaking
// foxglove.websocket.v1) sees a live search with its own panels: every topic of a Lookout type is
// advertised with its ros2msg schema and streamed as the CDR that came off DDS.
//
//   lookout bridge [--listen 127.0.0.1:8765] [--token T] [--topics A,B] [--domain N]
//
// A process of its own (not the dashboard's): it subscribes only to what a client watches, and
// the dashboard's page stays free of a second protocol. Topics are discovered as `lookout record`
// discovers them; a topic's DDS reader exists while some client subscribes to it, so an unwatched
// camera costs nothing. Samples are taken serialized (dds_takecdr) and never deserialized.
#include <civetweb.h>
#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "components/runtime/context.hpp"
#include "components/runtime/logging.hpp"
#include "components/runtime/names.hpp"
#include "dashboard/auth.hpp"
#include "dashboard/server.hpp"
#include "idl/type_registry.hpp"
#include "tools/bridge/foxglove_ws.hpp"
#include "tools/cli.hpp"
#include "tools/record/bag_dds.hpp"

namespace {

using namespace lookout;
using Clock = std::chrono::steady_clock;

const char* const kUsage =
    "usage: lookout bridge [--listen HOST:PORT] [--token T] [--topics A,B] [--domain N]\n"
    "  --listen H:P   address of the WebSocket (default 127.0.0.1:8765; port 0: any)\n"
    "  --token T      token a client must give (ws://H:P/?token=T or 'Authorization: Bearer T');\n"
    "                 default $LOOKOUT_DASHBOARD_TOKEN; required on an address that is not\n"
    "                 loopback\n"
    "  --topics A,B   advertise only these topics (default: every topic of a Lookout type)\n"
    "  --domain N     DDS domain (default $LOOKOUT_DOMAIN_ID, else $ROS_DOMAIN_ID, else 0)\n";

struct Options {
  std::string listen = "127.0.0.1:8765";
  std::optional<std::string> token;
  std::set<std::string> topics;  // empty: all
  int domain = -1;
};

Options parse(int argc, char** argv) {
  const tools::Usage usage("lookout bridge", kUsage);
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--listen") {
      o.listen = usage.value(argc, argv, i);
    } else if (a == "--token") {
      o.token = usage.value(argc, argv, i);
    } else if (a == "--topics") {
      for (std::string t : tools::split_list(usage.value(argc, argv, i))) {
        o.topics.insert(t[0] == '/' ? t : "/" + t);
      }
    } else if (a == "--domain") {
      o.domain = static_cast<int>(usage.integer(a, usage.value(argc, argv, i), 0, 230));
    } else if (a == "-h" || a == "--help") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    } else {
      usage.fail("unknown argument '" + a + "'");
    }
  }
  return o;
}

uint64_t now_ns() {
  return static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                   std::chrono::system_clock::now().time_since_epoch())
                                   .count());
}

// Latched samples kept per topic for clients that subscribe after they were published.
constexpr std::size_t kLatchedKept = 100;

class Bridge {
 public:
  Bridge(const Options& o, std::string token, dds_entity_t participant)
      : o_(o),
        token_(std::move(token)),
        participant_(participant),
        log_(runtime::make_logger("bridge")) {
    discovery_ =
        dds_create_reader(participant_, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
    runtime::check_dds(discovery_, "creating the discovery reader");
    waitset_ = dds_create_waitset(participant_);
  }
  ~Bridge() { dds_delete(waitset_); }

  const std::shared_ptr<spdlog::logger>& log() const { return log_; }
  dds_entity_t waitset() const { return waitset_; }

  // civetweb's handlers (its own threads).
  static int on_connect(const mg_connection* conn, void* self) {
    auto* b = static_cast<Bridge*>(self);
    const dashboard::AuthResult auth = dashboard::check_request_token(conn, b->token_);
    if (auth == dashboard::AuthResult::kAllowed) return 0;
    b->log_->warn("refused a WebSocket client from {}: {} token",
                  mg_get_request_info(conn)->remote_addr,
                  auth == dashboard::AuthResult::kMissing ? "no" : "wrong");
    return 1;  // civetweb closes the connection
  }
  static void on_ready(mg_connection* conn, void* self) {
    static_cast<Bridge*>(self)->add_client(conn);
  }
  static int on_data(mg_connection* conn, int bits, char* data, size_t size, void* self) {
    return static_cast<Bridge*>(self)->client_data(conn, bits, reinterpret_cast<uint8_t*>(data),
                                                   size);
  }
  static void on_close(const mg_connection* conn, void* self) {
    auto* b = static_cast<Bridge*>(self);
    std::lock_guard lock(b->mu_);
    if (b->clients_.erase(const_cast<mg_connection*>(conn))) {
      b->log_->info("client {} left", mg_get_request_info(conn)->remote_addr);
    }
  }

  // Advertises topics that appeared since the last call.
  void discover() {
    for (const auto& [topic, t] : bag::discover(discovery_, participant_)) {
      std::lock_guard lock(mu_);
      if (topics_.count(topic) || skipped_.count(topic)) continue;
      if (!o_.topics.empty() && !o_.topics.count(topic)) continue;
      const idl::TypeInfo* type = idl::find_type(t.type_name);
      if (!type) {
        log_->warn("not advertising {}: its type {} is not a Lookout type", topic, t.type_name);
        skipped_.insert(topic);
        continue;
      }
      Topic& x = topics_[topic];
      x.type = type;
      x.writers = t.writers;
      x.latched =
          !t.writers.empty() && std::all_of(t.writers.begin(), t.writers.end(),
                                            [](const auto& w) { return w.transient_local; });
      x.channel = {next_channel_++, topic, type->ros_name, type->msg_definition};
      by_channel_[x.channel.id] = topic;
      log_->info("advertising {} [{}] as channel {}", topic, type->ros_name, x.channel.id);
      for (auto& [conn, c] : clients_) {
        send_text(conn, bridge::advertise_json({x.channel}));
        c.advertised.insert(x.channel.id);
      }
    }
  }

  // Creates the readers of topics a client newly watches, deletes those nobody watches.
  void reconcile_readers() {
    std::lock_guard lock(mu_);
    for (auto& [topic, x] : topics_) {
      bool watched = false;
      for (const auto& [conn, c] : clients_)
        watched |= !c.session.subscriptions_of(x.channel.id).empty();
      if (watched && x.reader == 0) {
        const dds_entity_t dds_topic =
            dds_create_topic(participant_, x.type->descriptor,
                             runtime::dds_topic_name(topic).c_str(), nullptr, nullptr);
        if (dds_topic < 0) {
          log_->error("cannot create topic {}: {}", topic, dds_strretcode(dds_topic));
          continue;
        }
        dds_qos_t* q = bag::matching_reader_qos(x.writers, 100);
        x.reader = dds_create_reader(participant_, dds_topic, q, nullptr);
        dds_delete_qos(q);
        if (x.reader < 0) {
          log_->error("cannot subscribe to {}: {}", topic, dds_strretcode(x.reader));
          x.reader = 0;
          continue;
        }
        dds_waitset_attach(waitset_, dds_create_readcondition(x.reader, DDS_ANY_STATE), 0);
        log_->info("subscribed to {}", topic);
      } else if (!watched && x.reader != 0) {
        dds_delete(x.reader);  // its read condition with it, detached from the wait set
        x.reader = 0;
        x.kept.clear();
        log_->info("unsubscribed from {} (no client watches it)", topic);
      }
    }
  }

  // Sends what arrived to the clients subscribed to it.
  void forward() {
    std::lock_guard lock(mu_);
    for (auto& [topic, x] : topics_) {
      if (x.reader == 0) continue;
      for (;;) {
        ddsi_serdata* sd = nullptr;
        dds_sample_info_t info;
        const dds_return_t n = dds_takecdr(x.reader, &sd, 1, &info, DDS_ANY_STATE);
        if (n <= 0) break;
        if (info.valid_data) {
          Sample s{now_ns(), std::vector<uint8_t>(ddsi_serdata_size(sd))};
          ddsi_serdata_to_ser(sd, 0, s.cdr.size(), s.cdr.data());
          for (auto& [conn, c] : clients_) {
            for (uint32_t id : c.session.subscriptions_of(x.channel.id)) send_sample(conn, id, s);
          }
          if (x.latched) {
            x.kept.push_back(std::move(s));
            if (x.kept.size() > kLatchedKept) x.kept.pop_front();
          }
        }
        ddsi_serdata_unref(sd);
      }
    }
  }

 private:
  struct Sample {
    uint64_t received = 0;
    std::vector<uint8_t> cdr;
  };
  struct Topic {
    const idl::TypeInfo* type = nullptr;
    std::vector<bag::WriterQos> writers;
    bool latched = false;
    bridge::Channel channel;
    dds_entity_t reader = 0;
    std::deque<Sample> kept;  // latched topics: what a later subscriber is sent first
  };
  struct Client {
    bridge::ClientSession session;
    std::set<uint32_t> advertised;
  };

  void add_client(mg_connection* conn) {
    std::lock_guard lock(mu_);
    const mg_request_info* ri = mg_get_request_info(conn);
    log_->info(
        "client {} connected ({})", ri->remote_addr,
        ri->acceptedWebSocketSubprotocol ? ri->acceptedWebSocketSubprotocol : "no subprotocol");
    Client& c = clients_[conn];
    send_text(conn, bridge::server_info_json("lookout bridge", session_id_));
    std::vector<bridge::Channel> channels;
    for (const auto& [topic, x] : topics_) {
      channels.push_back(x.channel);
      c.advertised.insert(x.channel.id);
    }
    send_text(conn, bridge::advertise_json(channels));
  }

  int client_data(mg_connection* conn, int bits, const uint8_t* data, size_t size) {
    const int opcode = bits & 0x0f;
    if (opcode == MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE) return 0;
    if (opcode != MG_WEBSOCKET_OPCODE_TEXT && opcode != MG_WEBSOCKET_OPCODE_BINARY) return 1;
    std::lock_guard lock(mu_);
    const auto it = clients_.find(conn);
    if (it == clients_.end()) return 1;
    Client& c = it->second;
    const auto r =
        opcode == MG_WEBSOCKET_OPCODE_TEXT
            ? c.session.handle_text(std::string_view(reinterpret_cast<const char*>(data), size),
                                    c.advertised)
            : c.session.handle_binary(data, size);
    for (const auto& reply : r.replies) {
      log_->warn("client {}: {}", mg_get_request_info(conn)->remote_addr, reply);
      send_text(conn, reply);
    }
    // A latched topic already read: its kept samples first, as DDS gives them to a late reader.
    for (uint32_t channel : r.subscribed_channels) {
      const Topic& x = topics_.at(by_channel_.at(channel));
      for (uint32_t id : c.session.subscriptions_of(channel)) {
        for (const auto& s : x.kept) send_sample(conn, id, s);
      }
    }
    return 1;
  }

  void send_text(mg_connection* conn, const std::string& text) {
    mg_websocket_write(conn, MG_WEBSOCKET_OPCODE_TEXT, text.data(), text.size());
  }
  void send_sample(mg_connection* conn, uint32_t subscription, const Sample& s) {
    const auto frame = bridge::message_data(subscription, s.received, s.cdr.data(), s.cdr.size());
    mg_websocket_write(conn, MG_WEBSOCKET_OPCODE_BINARY,
                       reinterpret_cast<const char*>(frame.data()), frame.size());
  }

  const Options& o_;
  const std::string token_;
  dds_entity_t participant_;
  std::shared_ptr<spdlog::logger> log_;
  dds_entity_t discovery_ = 0;
  dds_entity_t waitset_ = 0;
  const std::string session_id_ = std::to_string(now_ns());
  // Every write to a client happens under it, so one connection never gets two frames at once
  // and a client that closed is never written to.
  std::mutex mu_;
  std::map<std::string, Topic> topics_;
  std::map<uint32_t, std::string> by_channel_;
  std::set<std::string> skipped_;
  uint32_t next_channel_ = 1;
  std::map<mg_connection*, Client> clients_;
};

int on_log(const mg_connection*, const char* message) {
  spdlog::debug("civetweb: {}", message);
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  dashboard::ListenAddress listen;
  std::string token;
  try {
    listen = dashboard::parse_listen_address(o.listen);
    token = dashboard::resolve_token(listen, o.token, std::getenv("LOOKOUT_DASHBOARD_TOKEN"));
  } catch (const std::invalid_argument& e) {
    tools::Usage("lookout bridge", kUsage).fail(e.what());
  }
  try {
    runtime::ContextOptions co;
    co.domain_id = o.domain;
    auto context = runtime::Context::create(co);
    runtime::install_signal_handlers(context);
    Bridge bridge(o, token, context->participant());
    dds_waitset_attach(bridge.waitset(), context->shutdown_guard(), 0);

    mg_init_library(0);
    if (!mg_check_feature(16)) throw std::runtime_error("this civetweb has no WebSocket support");
    const std::string ports = listen.civetweb_port();
    const char* config[] = {"listening_ports", ports.c_str(), "num_threads", "8", nullptr};
    mg_callbacks callbacks{};
    callbacks.log_message = &on_log;
    mg_init_data init{};
    init.callbacks = &callbacks;
    init.configuration_options = config;
    char error_text[256] = {0};
    unsigned error_code = 0;
    mg_error_data error{};
    error.code = &error_code;
    error.text = error_text;
    error.text_buffer_size = sizeof error_text;
    mg_context* ctx = mg_start2(&init, &error);
    if (ctx == nullptr) {
      throw std::runtime_error("cannot listen on " + ports + ": " +
                               (error_text[0] ? std::string(error_text) : "civetweb failed"));
    }
    std::vector<const char*> protocols(std::begin(bridge::kSubprotocols),
                                       std::end(bridge::kSubprotocols));
    mg_websocket_subprotocols subprotocols{static_cast<int>(protocols.size()), protocols.data()};
    mg_set_websocket_handler_with_subprotocols(ctx, "/", &subprotocols, &Bridge::on_connect,
                                               &Bridge::on_ready, &Bridge::on_data,
                                               &Bridge::on_close, &bridge);
    mg_server_port bound[4] = {};
    const int n = mg_get_server_ports(ctx, 4, bound);
    dashboard::ListenAddress shown = listen;
    if (n > 0) shown.port = bound[0].port;
    bridge.log()->info("Foxglove WebSocket on ws://{}/ (DDS domain {}{}); Ctrl-C stops",
                       shown.civetweb_port(), context->domain_id(),
                       token.empty() ? "" : ", token required");

    auto last_discovery = Clock::now() - std::chrono::seconds(1);
    while (context->ok()) {
      if (Clock::now() - last_discovery > std::chrono::milliseconds(250)) {
        bridge.discover();
        last_discovery = Clock::now();
      }
      bridge.reconcile_readers();
      dds_waitset_wait(bridge.waitset(), nullptr, 0, DDS_MSECS(50));
      bridge.forward();
    }
    mg_stop(ctx);
    mg_exit_library();
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("lookout bridge: {}", e.what());
    return 1;
  }
}
