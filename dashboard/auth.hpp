// Who may talk to the dashboard: the address it listens on and the token every request must
// carry. Loopback needs no token unless one is given; any other address refuses to start without
// one. Pure logic, no sockets, so it is unit-tested on its own.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace lookout::dashboard {

struct ListenAddress {
  std::string host;  // numeric, as the HTTP server binds it: "127.0.0.1", "0.0.0.0", "::1"
  int port = 8080;   // 0: the system picks a free port
  bool ipv6 = false;
  bool loopback = true;
  // "127.0.0.1:8080", "[::1]:8080": the form civetweb's listening_ports takes.
  std::string civetweb_port() const;
};

// Parses HOST:PORT ("127.0.0.1:8080", "localhost:8080", "0.0.0.0:80", "[::1]:8080").
// Throws std::invalid_argument saying what is wrong; host names other than localhost are refused
// (bind to an address, not a name that may resolve elsewhere).
ListenAddress parse_listen_address(std::string_view text);

// Compares in time that depends only on the lengths, not on where the strings differ.
bool tokens_equal(std::string_view given, std::string_view expected);

enum class AuthResult { kAllowed, kMissing, kWrong };

// `expected` empty: every request is allowed. Otherwise the request must carry the token as
// "Authorization: Bearer TOKEN" or as the query parameter token=TOKEN.
AuthResult check_token(std::string_view expected, std::optional<std::string_view> authorization,
                       std::optional<std::string_view> query_token);

// The token to use: --token, else $LOOKOUT_DASHBOARD_TOKEN, else none. Throws
// std::invalid_argument when the address is not loopback and there is no token, or when the
// token is too short to be worth having (fewer than 8 characters) or has characters that do not
// survive a URL or a header unchanged.
std::string resolve_token(const ListenAddress& listen, std::optional<std::string> from_option,
                          const char* from_environment);

}  // namespace lookout::dashboard
