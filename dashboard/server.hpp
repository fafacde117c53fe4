// The dashboard's HTTP server (civetweb): the page, the state as JSON, the map and the camera
// frame as images, and server-sent events that push the state when it changes (at most
// `event_rate_hz` times a second per browser). Every request is checked against the token
// first. Read-only: nothing a request does reaches the search.
//
//   GET /                 the page (one HTML file, scripts and styles inline; no CDN)
//   GET /api/state        the state (DashboardState::to_json)
//   GET /api/map.png      the occupancy grid
//   GET /api/frame.jpg    the latest camera frame
//   GET /events           text/event-stream, one "state" event per change
#pragma once

#include <spdlog/spdlog.h>

#include <atomic>
#include <memory>
#include <string>
#include <string_view>

#include "dashboard/auth.hpp"
#include "dashboard/dashboard_state.hpp"

struct mg_context;
struct mg_connection;

namespace lookout::dashboard {

struct ServerOptions {
  ListenAddress listen;
  std::string token;  // empty: no token asked
  int threads = 16;
  double event_rate_hz = 5.0;
  // Browsers served by server-sent events at once; more are told to retry (503).
  int max_event_streams = 8;
};

// check_token on a request's "Authorization: Bearer T" header or its token=T query parameter
// (the page, its event stream, and `lookout bridge`'s WebSocket all take the token so).
AuthResult check_request_token(const mg_connection* conn, std::string_view token);

// The page, built into the binary from dashboard/web/.
std::string_view page_html();

class DashboardServer {
 public:
  // Throws std::runtime_error with civetweb's reason when it cannot listen.
  DashboardServer(ServerOptions options, std::shared_ptr<DashboardState> state,
                  std::shared_ptr<spdlog::logger> log);
  ~DashboardServer();
  DashboardServer(const DashboardServer&) = delete;
  DashboardServer& operator=(const DashboardServer&) = delete;

  // The port it listens on (the one the system picked when asked for port 0).
  int port() const { return port_; }
  std::string url() const;
  uint64_t refused() const { return refused_.load(); }

 private:
  static int on_request(mg_connection* conn, void* self);
  int handle(mg_connection* conn);
  int stream_events(mg_connection* conn);
  static int on_log(const mg_connection* conn, const char* message);

  ServerOptions options_;
  std::shared_ptr<DashboardState> state_;
  std::shared_ptr<spdlog::logger> log_;
  mg_context* ctx_ = nullptr;
  int port_ = 0;
  std::atomic<bool> stopping_{false};
  std::atomic<int> streams_{0};
  std::atomic<uint64_t> refused_{0};
};

}  // namespace lookout::dashboard
