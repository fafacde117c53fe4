#include "dashboard/auth.hpp"

#include <arpa/inet.h>

#include <charconv>
#include <stdexcept>

namespace lookout::dashboard {

namespace {

bool unreserved(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' ||
         c == '.' || c == '_' || c == '~';
}

}  // namespace

std::string ListenAddress::civetweb_port() const {
  return (ipv6 ? "[" + host + "]" : host) + ":" + std::to_string(port);
}

ListenAddress parse_listen_address(std::string_view text) {
  const std::string shown = "--listen '" + std::string(text) + "'";
  ListenAddress a;
  std::string_view host, port;
  if (!text.empty() && text.front() == '[') {
    const auto close = text.find(']');
    if (close == std::string_view::npos || close + 1 >= text.size() || text[close + 1] != ':') {
      throw std::invalid_argument(shown + ": expected [IPV6]:PORT");
    }
    host = text.substr(1, close - 1);
    port = text.substr(close + 2);
    a.ipv6 = true;
  } else {
    const auto colon = text.rfind(':');
    if (colon == std::string_view::npos)
      throw std::invalid_argument(shown + ": expected HOST:PORT");
    host = text.substr(0, colon);
    port = text.substr(colon + 1);
    if (host.find(':') != std::string_view::npos) {
      throw std::invalid_argument(shown + ": write an IPv6 address in brackets, [::1]:8080");
    }
  }
  int p = -1;
  const auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), p);
  if (port.empty() || ec != std::errc{} || end != port.data() + port.size() || p < 0 || p > 65535) {
    throw std::invalid_argument(shown + ": the port must be a number from 0 to 65535");
  }
  a.port = p;
  a.host = std::string(host);
  if (a.host == "localhost") a.host = "127.0.0.1";
  if (a.host.empty()) throw std::invalid_argument(shown + ": the host is missing");
  if (a.ipv6) {
    in6_addr v6{};
    if (inet_pton(AF_INET6, a.host.c_str(), &v6) != 1) {
      throw std::invalid_argument(shown + ": '" + a.host + "' is not an IPv6 address");
    }
    a.loopback = IN6_IS_ADDR_LOOPBACK(&v6);
  } else {
    in_addr v4{};
    if (inet_pton(AF_INET, a.host.c_str(), &v4) != 1) {
      throw std::invalid_argument(shown + ": '" + a.host +
                                  "' is not an IPv4 address (or localhost)");
    }
    a.loopback = (ntohl(v4.s_addr) >> 24) == 127;
  }
  return a;
}

bool tokens_equal(std::string_view given, std::string_view expected) {
  // Every byte of `expected` is visited whatever `given` holds.
  unsigned char diff = given.size() == expected.size() ? 0 : 1;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const unsigned char g = given.empty() ? 0 : static_cast<unsigned char>(given[i % given.size()]);
    diff |= static_cast<unsigned char>(g ^ static_cast<unsigned char>(expected[i]));
  }
  return diff == 0 && !expected.empty();
}

AuthResult check_token(std::string_view expected, std::optional<std::string_view> authorization,
                       std::optional<std::string_view> query_token) {
  if (expected.empty()) return AuthResult::kAllowed;
  bool offered = false;
  bool ok = false;
  if (authorization) {
    constexpr std::string_view kBearer = "Bearer ";
    if (authorization->size() > kBearer.size() &&
        authorization->substr(0, kBearer.size()) == kBearer) {
      offered = true;
      ok |= tokens_equal(authorization->substr(kBearer.size()), expected);
    }
  }
  if (query_token) {
    offered = true;
    ok |= tokens_equal(*query_token, expected);
  }
  if (ok) return AuthResult::kAllowed;
  return offered ? AuthResult::kWrong : AuthResult::kMissing;
}

std::string resolve_token(const ListenAddress& listen, std::optional<std::string> from_option,
                          const char* from_environment) {
  std::string token;
  if (from_option) {
    token = *from_option;
    if (token.empty()) throw std::invalid_argument("--token: the token is empty");
  } else if (from_environment != nullptr && *from_environment != '\0') {
    token = from_environment;
  }
  if (token.empty()) {
    if (!listen.loopback) {
      throw std::invalid_argument(
          "listening on " + listen.civetweb_port() +
          " (not loopback) needs a token: --token T or $LOOKOUT_DASHBOARD_TOKEN");
    }
    return token;
  }
  if (token.size() < 8) throw std::invalid_argument("the token must have at least 8 characters");
  for (char c : token) {
    if (!unreserved(c)) {
      throw std::invalid_argument(
          "the token may only have letters, digits and - . _ ~ (it travels in URLs)");
    }
  }
  return token;
}

}  // namespace lookout::dashboard
