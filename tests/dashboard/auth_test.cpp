// Who may talk to the dashboard: listen addresses, tokens, and the server refusing requests
// without the right token (a real civetweb server on a loopback port the system picks).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "components/runtime/logging.hpp"
#include "dashboard/auth.hpp"
#include "dashboard/server.hpp"
#include "tests/dashboard/http_get.hpp"

using namespace lookout::dashboard;

TEST(ListenAddress, LoopbackAndOtherAddresses) {
  auto a = parse_listen_address("127.0.0.1:8080");
  EXPECT_EQ(a.host, "127.0.0.1");
  EXPECT_EQ(a.port, 8080);
  EXPECT_TRUE(a.loopback);
  EXPECT_EQ(a.civetweb_port(), "127.0.0.1:8080");
  EXPECT_TRUE(parse_listen_address("localhost:9000").loopback);
  EXPECT_TRUE(parse_listen_address("127.1.2.3:0").loopback);
  EXPECT_FALSE(parse_listen_address("0.0.0.0:8080").loopback);
  EXPECT_FALSE(parse_listen_address("192.168.1.20:80").loopback);
  auto v6 = parse_listen_address("[::1]:8080");
  EXPECT_TRUE(v6.ipv6);
  EXPECT_TRUE(v6.loopback);
  EXPECT_EQ(v6.civetweb_port(), "[::1]:8080");
  EXPECT_FALSE(parse_listen_address("[::]:8080").loopback);
}

TEST(ListenAddress, BadAddressesSayWhatIsWrong) {
  auto message = [](const char* text) {
    try {
      parse_listen_address(text);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message("8080").find("HOST:PORT"), std::string::npos);
  EXPECT_NE(message("127.0.0.1:").find("port"), std::string::npos);
  EXPECT_NE(message("127.0.0.1:70000").find("port"), std::string::npos);
  EXPECT_NE(message("127.0.0.1:80x").find("port"), std::string::npos);
  EXPECT_NE(message(":8080").find("host"), std::string::npos);
  EXPECT_NE(message("example.com:80").find("not an IPv4 address"), std::string::npos);
  EXPECT_NE(message("::1:8080").find("brackets"), std::string::npos);
  EXPECT_NE(message("[::1]8080").find("[IPV6]:PORT"), std::string::npos);
  EXPECT_NE(message("[nonsense]:80").find("not an IPv6 address"), std::string::npos);
}

TEST(Token, ComparedWhole) {
  EXPECT_TRUE(tokens_equal("s3cret-token", "s3cret-token"));
  EXPECT_FALSE(tokens_equal("s3cret-tokeN", "s3cret-token"));
  EXPECT_FALSE(tokens_equal("s3cret-toke", "s3cret-token"));
  EXPECT_FALSE(tokens_equal("s3cret-token-", "s3cret-token"));
  EXPECT_FALSE(tokens_equal("", "s3cret-token"));
  EXPECT_FALSE(tokens_equal("", ""));  // an empty token never matches
}

TEST(Token, NoTokenWrongTokenRightToken) {
  const std::string t = "s3cret-token";
  EXPECT_EQ(check_token(t, std::nullopt, std::nullopt), AuthResult::kMissing);
  EXPECT_EQ(check_token(t, "Basic abc", std::nullopt), AuthResult::kMissing);
  EXPECT_EQ(check_token(t, "Bearer wrong-token", std::nullopt), AuthResult::kWrong);
  EXPECT_EQ(check_token(t, std::nullopt, "wrong-token"), AuthResult::kWrong);
  EXPECT_EQ(check_token(t, std::nullopt, ""), AuthResult::kWrong);
  EXPECT_EQ(check_token(t, "Bearer s3cret-token", std::nullopt), AuthResult::kAllowed);
  EXPECT_EQ(check_token(t, std::nullopt, "s3cret-token"), AuthResult::kAllowed);
  EXPECT_EQ(check_token(t, "Bearer wrong", "s3cret-token"), AuthResult::kAllowed);
  // No token configured (loopback): everyone is allowed.
  EXPECT_EQ(check_token("", std::nullopt, std::nullopt), AuthResult::kAllowed);
}

TEST(Token, RequiredOffLoopback) {
  const auto loopback = parse_listen_address("127.0.0.1:8080");
  const auto any = parse_listen_address("0.0.0.0:8080");
  EXPECT_EQ(resolve_token(loopback, std::nullopt, nullptr), "");
  EXPECT_THROW(resolve_token(any, std::nullopt, nullptr), std::invalid_argument);
  EXPECT_THROW(resolve_token(any, std::nullopt, ""), std::invalid_argument);
  EXPECT_EQ(resolve_token(any, std::string("from-option"), "from-environment"), "from-option");
  EXPECT_EQ(resolve_token(any, std::nullopt, "from-environment"), "from-environment");
  EXPECT_EQ(resolve_token(loopback, std::nullopt, "from-environment"), "from-environment");
  EXPECT_THROW(resolve_token(any, std::string("short"), nullptr), std::invalid_argument);
  EXPECT_THROW(resolve_token(any, std::string(""), nullptr), std::invalid_argument);
  EXPECT_THROW(resolve_token(any, std::string("has space in it"), nullptr), std::invalid_argument);
  try {
    resolve_token(any, std::nullopt, nullptr);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("needs a token"), std::string::npos) << e.what();
  }
}

using lookout::testing::http_get;

namespace {

lookout::testing::HttpResponse get(int port, const std::string& target,
                                   const std::string& extra_headers = "") {
  return http_get(port, target, extra_headers);
}

}  // namespace

TEST(Server, RefusesRequestsWithoutTheRightToken) {
  ServerOptions o;
  o.listen = parse_listen_address("127.0.0.1:0");
  o.token = "s3cret-token";
  auto state = std::make_shared<DashboardState>();
  DashboardServer server(o, state, lookout::runtime::make_logger("dashboard-test"));
  ASSERT_GT(server.port(), 0);
  for (const std::string path : {"/", "/api/state", "/api/map.png", "/events"}) {
    const auto none = get(server.port(), path);
    EXPECT_EQ(none.code, 401) << path;
    EXPECT_NE(none.headers.find("WWW-Authenticate: Bearer"), std::string::npos) << path;
    EXPECT_EQ(get(server.port(), path + "?token=wrong-token").code, 403) << path;
    EXPECT_EQ(get(server.port(), path, "Authorization: Bearer wrong-token\r\n").code, 403) << path;
  }
  const auto by_query = get(server.port(), "/api/state?token=s3cret-token");
  EXPECT_EQ(by_query.code, 200);
  EXPECT_EQ(nlohmann::json::parse(by_query.body)["found"], nlohmann::json::array());
  const auto by_header = get(server.port(), "/", "Authorization: Bearer s3cret-token\r\n");
  EXPECT_EQ(by_header.code, 200);
  EXPECT_NE(by_header.body.find("found-table"), std::string::npos);
  // Nothing received yet: the images are not there, and the server says so.
  EXPECT_EQ(get(server.port(), "/api/frame.jpg?token=s3cret-token").code, 404);
  EXPECT_EQ(get(server.port(), "/nothing?token=s3cret-token").code, 404);
  EXPECT_EQ(server.refused(), 12u);
}

TEST(Server, LoopbackWithoutTokenServesThePage) {
  ServerOptions o;
  o.listen = parse_listen_address("127.0.0.1:0");
  auto state = std::make_shared<DashboardState>();
  DashboardServer server(o, state, lookout::runtime::make_logger("dashboard-test"));
  const auto page = get(server.port(), "/");
  ASSERT_EQ(page.code, 200);
  EXPECT_NE(page.headers.find("text/html"), std::string::npos);
  // One self-contained page: no script, style or font from anywhere else.
  EXPECT_EQ(page.body.find("http://"), std::string::npos);
  EXPECT_EQ(page.body.find("https://"), std::string::npos);
  EXPECT_EQ(page.body.find("src=\""), std::string::npos);
  EXPECT_EQ(page.body.find("@STYLE@"), std::string::npos);
  EXPECT_EQ(page.body.find("@SCRIPT@"), std::string::npos);
  EXPECT_NE(page.body.find("EventSource"), std::string::npos);
}

TEST(Server, AnAddressInUseIsAClearError) {
  ServerOptions o;
  o.listen = parse_listen_address("127.0.0.1:0");
  auto state = std::make_shared<DashboardState>();
  auto log = lookout::runtime::make_logger("dashboard-test");
  DashboardServer first(o, state, log);
  o.listen.port = first.port();
  try {
    DashboardServer second(o, state, log);
    FAIL() << "two servers on one port";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(
        std::string(e.what()).find("cannot listen on 127.0.0.1:" + std::to_string(first.port())),
        std::string::npos)
        << e.what();
  }
}
