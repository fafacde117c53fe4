#include "dashboard/server.hpp"

#include <civetweb.h>

#include <chrono>
#include <cstring>
#include <stdexcept>
#include <thread>

namespace lookout::dashboard {

namespace {

using Clock = std::chrono::steady_clock;

// Whatever is served: no caching (it is live), no sniffing, nothing from elsewhere.
constexpr const char* kCommonHeaders =
    "Cache-Control: no-store\r\n"
    "X-Content-Type-Options: nosniff\r\n"
    "Content-Security-Policy: default-src 'none'; script-src 'unsafe-inline'; "
    "style-src 'unsafe-inline'; img-src 'self' data:; connect-src 'self'\r\n"
    "Connection: close\r\n";

void send(mg_connection* conn, int code, const char* reason, const char* type,
          std::string_view body, const char* extra_headers = "") {
  mg_printf(conn, "HTTP/1.1 %d %s\r\nContent-Type: %s\r\nContent-Length: %zu\r\n%s%s\r\n", code,
            reason, type, body.size(), kCommonHeaders, extra_headers);
  const auto* ri = mg_get_request_info(conn);
  if (ri != nullptr && ri->request_method != nullptr &&
      std::strcmp(ri->request_method, "HEAD") == 0) {
    return;
  }
  if (!body.empty()) mg_write(conn, body.data(), body.size());
}

bool write_all(mg_connection* conn, const std::string& s) {
  return mg_write(conn, s.data(), s.size()) == static_cast<int>(s.size());
}

}  // namespace

AuthResult check_request_token(const mg_connection* conn, std::string_view token) {
  const mg_request_info* ri = mg_get_request_info(conn);
  std::optional<std::string_view> authorization;
  if (const char* h = mg_get_header(conn, "Authorization")) authorization = h;
  std::optional<std::string> query_token;
  if (ri != nullptr && ri->query_string != nullptr) {
    char buffer[256];
    const int n =
        mg_get_var(ri->query_string, std::strlen(ri->query_string), "token", buffer, sizeof buffer);
    if (n >= 0) {
      query_token = std::string(buffer, static_cast<std::size_t>(n));
    } else if (n == -2) {
      query_token = std::string(sizeof buffer, '?');  // too long to be the token
    }
  }
  return check_token(token, authorization,
                     query_token ? std::optional<std::string_view>(*query_token) : std::nullopt);
}

int DashboardServer::on_log(const mg_connection* conn, const char* message) {
  const mg_context* ctx = conn != nullptr ? mg_get_context(conn) : nullptr;
  auto* self = ctx != nullptr ? static_cast<DashboardServer*>(mg_get_user_data(ctx)) : nullptr;
  if (self != nullptr && self->log_) self->log_->debug("civetweb: {}", message);
  return 1;  // handled: civetweb prints nothing itself
}

DashboardServer::DashboardServer(ServerOptions options, std::shared_ptr<DashboardState> state,
                                 std::shared_ptr<spdlog::logger> log)
    : options_(std::move(options)), state_(std::move(state)), log_(std::move(log)) {
  if (!state_) throw std::invalid_argument("DashboardServer needs a state");
  if (!(options_.event_rate_hz > 0)) throw std::invalid_argument("the event rate must be positive");
  mg_init_library(0);
  const std::string ports = options_.listen.civetweb_port();
  const std::string threads = std::to_string(std::max(4, options_.threads));
  const char* config[] = {
      "listening_ports", ports.c_str(),       "num_threads", threads.c_str(), "request_timeout_ms",
      "10000",           "enable_keep_alive", "no",          nullptr};
  mg_callbacks callbacks{};
  callbacks.log_message = &DashboardServer::on_log;
  mg_init_data init{};
  init.callbacks = &callbacks;
  init.user_data = this;
  init.configuration_options = config;
  char error_text[256] = {0};
  unsigned error_code = 0;
  mg_error_data error{};
  error.code = &error_code;
  error.text = error_text;
  error.text_buffer_size = sizeof error_text;
  ctx_ = mg_start2(&init, &error);
  if (ctx_ == nullptr) {
    mg_exit_library();
    throw std::runtime_error("cannot listen on " + ports + ": " +
                             (error_text[0] ? std::string(error_text) : "civetweb failed") +
                             " (is the port in use, or the address not this machine's?)");
  }
  mg_server_port bound[4] = {};
  const int n = mg_get_server_ports(ctx_, 4, bound);
  port_ = n > 0 ? bound[0].port : options_.listen.port;
  mg_set_request_handler(ctx_, "/", &DashboardServer::on_request, this);
}

DashboardServer::~DashboardServer() {
  stopping_ = true;
  mg_stop(ctx_);  // waits for every request, event streams included, to end
  mg_exit_library();
}

std::string DashboardServer::url() const {
  ListenAddress a = options_.listen;
  a.port = port_;
  return "http://" + a.civetweb_port() + "/";
}

int DashboardServer::on_request(mg_connection* conn, void* self) {
  try {
    return static_cast<DashboardServer*>(self)->handle(conn);
  } catch (const std::exception& e) {
    send(conn, 500, "Internal Server Error", "text/plain", std::string("error: ") + e.what());
    return 500;
  }
}

int DashboardServer::handle(mg_connection* conn) {
  const mg_request_info* ri = mg_get_request_info(conn);
  const std::string method = ri->request_method != nullptr ? ri->request_method : "";
  const std::string uri = ri->local_uri != nullptr ? ri->local_uri : "";

  const AuthResult auth = check_request_token(conn, options_.token);
  if (auth != AuthResult::kAllowed) {
    ++refused_;
    log_->warn("refused {} {} from {}: {} token", method, uri, ri->remote_addr,
               auth == AuthResult::kMissing ? "no" : "wrong");
    if (auth == AuthResult::kMissing) {
      send(conn, 401, "Unauthorized", "text/plain",
           "a token is needed: add ?token=TOKEN to the address, or send "
           "'Authorization: Bearer TOKEN'\n",
           "WWW-Authenticate: Bearer\r\n");
      return 401;
    }
    send(conn, 403, "Forbidden", "text/plain", "wrong token\n");
    return 403;
  }
  if (method != "GET" && method != "HEAD") {
    send(conn, 405, "Method Not Allowed", "text/plain", "the dashboard is read-only\n",
         "Allow: GET, HEAD\r\n");
    return 405;
  }
  if (uri == "/" || uri == "/index.html") {
    send(conn, 200, "OK", "text/html; charset=utf-8", page_html());
    return 200;
  }
  if (uri == "/api/state") {
    send(conn, 200, "OK", "application/json",
         state_->to_json().dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
    return 200;
  }
  if (uri == "/api/map.png") {
    const auto png = state_->map_png();
    if (!png) {
      send(conn, 404, "Not Found", "text/plain", "no map received yet\n");
      return 404;
    }
    send(conn, 200, "OK", "image/png", *png);
    return 200;
  }
  if (uri == "/api/frame.jpg") {
    const auto frame = state_->frame();
    if (!frame.jpeg) {
      send(conn, 404, "Not Found", "text/plain", "no camera frame received yet\n");
      return 404;
    }
    send(conn, 200, "OK", "image/jpeg", *frame.jpeg);
    return 200;
  }
  if (uri == "/events") return stream_events(conn);
  send(conn, 404, "Not Found", "text/plain", "not found: " + uri + "\n");
  return 404;
}

int DashboardServer::stream_events(mg_connection* conn) {
  if (streams_.fetch_add(1) >= options_.max_event_streams) {
    --streams_;
    send(conn, 503, "Service Unavailable", "text/plain", "too many live pages open\n",
         "Retry-After: 5\r\n");
    return 503;
  }
  struct Release {
    std::atomic<int>& n;
    ~Release() { --n; }
  } release{streams_};
  mg_printf(conn, "HTTP/1.1 200 OK\r\nContent-Type: text/event-stream\r\n%s\r\n", kCommonHeaders);
  const auto min_period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(1.0 / options_.event_rate_hz));
  // Tell the browser to reconnect after 1 s when the stream breaks.
  if (!write_all(conn, "retry: 1000\n\n")) return 200;
  std::optional<uint64_t> sent;
  Clock::time_point last_write = Clock::now();
  Clock::time_point last_event{};
  while (!stopping_) {
    const auto now = Clock::now();
    const uint64_t v = state_->version();
    if ((!sent || *sent != v) && now - last_event >= min_period) {
      // A slow browser only delays its own stream: the state is copied out under the lock.
      const std::string event =
          "event: state\ndata: " +
          state_->to_json().dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n\n";
      if (!write_all(conn, event)) break;
      sent = v;
      last_event = last_write = now;
    } else if (now - last_write >= std::chrono::seconds(15)) {
      if (!write_all(conn, ": keep-alive\n\n")) break;
      last_write = now;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return 200;
}

}  // namespace lookout::dashboard
