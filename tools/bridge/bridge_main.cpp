// lookout bridge: the Foxglove WebSocket protocol over DDS, so Foxglove (or anything speaking
// foxglove.websocket.v1) sees a live search with its own panels: every topic of a Lookout type is
// advertised with its ros2msg schema and streamed as the CDR that came off DDS.
//
//   lookout bridge [--listen 127.0.0.1:8765] [--token T] [--topics A,B] [--domain N]
//
// A process of its own (not the dashboard's): it subscribes only to what a client watches, and
// the dashboard's page stays free of a second protocol. Topics are discovered as `lookout record`
// discovers them; a topic's DDS reader exists while some client subscribes to it, so an unwatched
// camera costs nothing. Samples are taken serialized (dds_takecdr) and never deserialized. Each
// client has a bounded queue and a thread of its own that sends it (bridge::SendQueue), so a
// client that reads slowly stalls neither the others nor the DDS readers.
#include <civetweb.h>
#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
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
  ~Bridge() {
    for (auto& [conn, c] : clients_) c->stop();
    dds_delete(waitset_);
  }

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
    std::shared_ptr<Client> c;
    {
      std::lock_guard lock(b->mu_);
      const auto it = b->clients_.find(const_cast<mg_connection*>(conn));
      if (it == b->clients_.end()) return;
      c = it->second;
      b->clients_.erase(it);
    }
    // civetweb frees the connection after this returns: its sender must be done with it.
    c->stop();
    b->log_->info("client {} left ({} message(s) dropped for it)", c->address, c->dropped.load());
  }

  // Advertises topics that appeared since the last call, and unadvertises those whose last
  // publisher is gone.
  void discover() {
    const auto found = bag::discover(discovery_, participant_);
    unadvertise_gone(found);
    for (const auto& [topic, t] : found) {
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
        send_text(*c, bridge::advertise_json({x.channel}));
        c->advertised.insert(x.channel.id);
      }
    }
  }

  // Creates the readers of topics a client newly watches, deletes those nobody watches.
  void reconcile_readers() {
    std::lock_guard lock(mu_);
    for (auto& [topic, x] : topics_) {
      bool watched = false;
      for (const auto& [conn, c] : clients_)
        watched |= !c->session.subscriptions_of(x.channel.id).empty();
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
            for (uint32_t id : c->session.subscriptions_of(x.channel.id)) send_sample(*c, x, id, s);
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
  // A client: its session under Bridge::mu_, its queue under its own lock, sent by its thread.
  struct Client {
    mg_connection* conn = nullptr;
    std::string address;
    bridge::ClientSession session;
    std::set<uint32_t> advertised;

    std::mutex mu;
    std::condition_variable cv;
    bridge::SendQueue queue;
    bool stopping = false;
    bool failed = false;  // a write failed or it was given up: nothing more is sent
    std::atomic<uint64_t> dropped{0};
    std::thread sender;

    void stop() {
      {
        std::lock_guard lock(mu);
        stopping = true;
      }
      cv.notify_all();
      if (sender.joinable()) sender.join();
    }
  };

  // Queues a frame for a client; never blocks on the network.
  void send(Client& c, bridge::SendQueue::Frame f) {
    {
      std::lock_guard lock(c.mu);
      if (c.stopping || c.failed) return;
      const uint64_t dropped = c.queue.dropped();
      if (!c.queue.push(std::move(f))) {
        c.failed = true;
        log_->warn("client {} reads nothing ({} MB waiting): given up", c.address,
                   bridge::SendQueue::Limits{}.max_bytes >> 20);
      }
      c.dropped += c.queue.dropped() - dropped;
    }
    c.cv.notify_one();
  }

  // The client's thread: sends what is queued, one frame at a time.
  void send_loop(Client& c) {
    std::unique_lock lock(c.mu);
    for (;;) {
      c.cv.wait(lock, [&] { return c.stopping || (!c.failed && !c.queue.empty()); });
      if (c.stopping) return;
      const bridge::SendQueue::Frame f = *c.queue.pop();
      lock.unlock();
      const int n = mg_websocket_write(
          c.conn, f.binary ? MG_WEBSOCKET_OPCODE_BINARY : MG_WEBSOCKET_OPCODE_TEXT,
          reinterpret_cast<const char*>(f.bytes.data()), f.bytes.size());
      lock.lock();
      if (n < static_cast<int>(f.bytes.size()) || n <= 0) {
        // A frame cut short leaves the stream unreadable: this client gets nothing more.
        log_->warn("client {}: a write failed; nothing more is sent to it", c.address);
        c.failed = true;
      }
    }
  }

  // Topics advertised whose publishers are all gone: unadvertised, their readers deleted (a
  // topic that comes back is advertised again as a new channel).
  void unadvertise_gone(const std::map<std::string, bag::DiscoveredTopic>& found) {
    std::lock_guard lock(mu_);
    std::vector<uint32_t> gone;
    for (auto it = topics_.begin(); it != topics_.end();) {
      if (found.count(it->first)) {
        ++it;
        continue;
      }
      Topic& x = it->second;
      log_->info("unadvertising {} (channel {}): its publishers are gone", it->first, x.channel.id);
      gone.push_back(x.channel.id);
      if (x.reader != 0) dds_delete(x.reader);
      by_channel_.erase(x.channel.id);
      it = topics_.erase(it);
    }
    if (gone.empty()) return;
    for (auto& [conn, c] : clients_) {
      for (uint32_t id : gone) {
        c->session.forget_channel(id);
        c->advertised.erase(id);
      }
      send_text(*c, bridge::unadvertise_json(gone));
    }
  }

  void add_client(mg_connection* conn) {
    std::lock_guard lock(mu_);
    const mg_request_info* ri = mg_get_request_info(conn);
    log_->info(
        "client {} connected ({})", ri->remote_addr,
        ri->acceptedWebSocketSubprotocol ? ri->acceptedWebSocketSubprotocol : "no subprotocol");
    auto c = std::make_shared<Client>();
    c->conn = conn;
    c->address = std::string(ri->remote_addr) + ":" + std::to_string(ri->remote_port);
    c->sender = std::thread([this, c = c.get()] { send_loop(*c); });
    clients_[conn] = c;
    send_text(*c, bridge::server_info_json("lookout bridge", session_id_));
    std::vector<bridge::Channel> channels;
    for (const auto& [topic, x] : topics_) {
      channels.push_back(x.channel);
      c->advertised.insert(x.channel.id);
    }
    send_text(*c, bridge::advertise_json(channels));
  }

  int client_data(mg_connection* conn, int bits, const uint8_t* data, size_t size) {
    const int opcode = bits & 0x0f;
    if (opcode == MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE) return 0;
    if (opcode != MG_WEBSOCKET_OPCODE_TEXT && opcode != MG_WEBSOCKET_OPCODE_BINARY) return 1;
    std::lock_guard lock(mu_);
    const auto it = clients_.find(conn);
    if (it == clients_.end()) return 1;
    Client& c = *it->second;
    const auto r =
        opcode == MG_WEBSOCKET_OPCODE_TEXT
            ? c.session.handle_text(std::string_view(reinterpret_cast<const char*>(data), size),
                                    c.advertised)
            : c.session.handle_binary(data, size);
    for (const auto& reply : r.replies) {
      log_->warn("client {}: {}", c.address, reply);
      send_text(c, reply);
    }
    // A latched topic already read: its kept samples first, as DDS gives them to a late reader.
    for (uint32_t channel : r.subscribed_channels) {
      const Topic& x = topics_.at(by_channel_.at(channel));
      for (uint32_t id : c.session.subscriptions_of(channel)) {
        for (const auto& s : x.kept) send_sample(c, x, id, s);
      }
    }
    return 1;
  }

  void send_text(Client& c, const std::string& text) {
    send(c, {false, 0, false, std::vector<uint8_t>(text.begin(), text.end())});
  }
  // Sensor data (a volatile topic) may be dropped for a slow client; a latched topic's not.
  void send_sample(Client& c, const Topic& x, uint32_t subscription, const Sample& s) {
    send(c, {true, x.channel.id, !x.latched,
             bridge::message_data(subscription, s.received, s.cdr.data(), s.cdr.size())});
  }

  const Options& o_;
  const std::string token_;
  dds_entity_t participant_;
  std::shared_ptr<spdlog::logger> log_;
  dds_entity_t discovery_ = 0;
  dds_entity_t waitset_ = 0;
  const std::string session_id_ = std::to_string(now_ns());
  // Topics and clients' sessions; held only to queue, never while writing to a socket.
  std::mutex mu_;
  std::map<std::string, Topic> topics_;
  std::map<uint32_t, std::string> by_channel_;
  std::set<std::string> skipped_;
  uint32_t next_channel_ = 1;
  std::map<mg_connection*, std::shared_ptr<Client>> clients_;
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
    // A write that cannot go on for 10 s fails (that client's thread gives it up); a client
    // that answers nothing, not even pings every 5 s, is closed after five of them.
    const char* config[] = {"listening_ports",
                            ports.c_str(),
                            "num_threads",
                            "8",
                            "request_timeout_ms",
                            "10000",
                            "enable_websocket_ping_pong",
                            "yes",
                            "websocket_timeout_ms",
                            "5000",
                            nullptr};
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
