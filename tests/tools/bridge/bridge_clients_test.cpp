// lookout bridge with WebSocket clients over loopback, as a process (no Node.js needed): a client
// that never reads holds up neither another client nor the bridge's DDS readers (each client has
// a bounded queue and a sending thread of its own; the old bridge wrote to every client from its
// DDS loop and stalled there for civetweb's 30 s write timeout per frame), and a topic whose last
// publisher is gone is unadvertised.
#include <arpa/inet.h>
#include <dds/dds.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "components/runtime/context.hpp"
#include "components/runtime/names.hpp"
#include "msg/all_types.hpp"
#include "tests/integration/child_process.hpp"

namespace {

using namespace lookout;
using namespace std::chrono_literals;
using lookout::testing::ChildProcess;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

// A minimal WebSocket client: the handshake, masked text frames out, server frames in.
class WsClient {
 public:
  // `receive_buffer`: SO_RCVBUF before connecting (0: the kernel's), small for a client that
  // stops reading, so the bridge's writes to it block at once.
  WsClient(int port, int receive_buffer = 0) {
    fd_ = socket(AF_INET, SOCK_STREAM, 0);
    if (receive_buffer > 0) {
      setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &receive_buffer, sizeof receive_buffer);
    }
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      throw std::runtime_error("cannot connect to the bridge");
    }
    const std::string request =
        "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
        "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n"
        "Sec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n";
    write_all(request.data(), request.size());
    std::string response;
    while (response.find("\r\n\r\n") == std::string::npos) {
      char c;
      if (!read_exact(&c, 1, 10s)) throw std::runtime_error("no handshake response");
      response += c;
    }
    if (response.rfind("HTTP/1.1 101", 0) != 0) throw std::runtime_error(response);
  }
  ~WsClient() { close(fd_); }

  void send_text(const std::string& text) {
    std::vector<uint8_t> f{0x81};
    if (text.size() < 126) {
      f.push_back(static_cast<uint8_t>(0x80 | text.size()));
    } else {
      f.push_back(0x80 | 126);
      f.push_back(static_cast<uint8_t>(text.size() >> 8));
      f.push_back(static_cast<uint8_t>(text.size()));
    }
    f.insert(f.end(), 4, 0);  // a zero mask: the payload as it is
    f.insert(f.end(), text.begin(), text.end());
    write_all(f.data(), f.size());
  }

  struct Frame {
    int opcode = 0;
    std::vector<uint8_t> payload;
    std::string text() const { return {payload.begin(), payload.end()}; }
  };
  std::optional<Frame> next(std::chrono::milliseconds timeout) {
    uint8_t h[2];
    if (!read_exact(h, 2, timeout)) return std::nullopt;
    uint64_t len = h[1] & 0x7f;
    const int ext = len == 126 ? 2 : len == 127 ? 8 : 0;
    if (ext) {
      uint8_t e[8];
      if (!read_exact(e, ext, timeout)) return std::nullopt;
      len = 0;
      for (int i = 0; i < ext; ++i) len = len << 8 | e[i];
    }
    Frame f{h[0] & 0x0f, std::vector<uint8_t>(len)};
    if (len > 0 && !read_exact(f.payload.data(), len, timeout)) return std::nullopt;
    return f;
  }

  // The next JSON message with op `op`, skipping others (and binary frames).
  std::optional<json> next_op(const std::string& op, std::chrono::milliseconds timeout) {
    const auto until = Clock::now() + timeout;
    while (Clock::now() < until) {
      const auto f =
          next(std::chrono::duration_cast<std::chrono::milliseconds>(until - Clock::now()));
      if (!f) return std::nullopt;
      if (f->opcode != 1) continue;
      json m = json::parse(f->text());
      if (m["op"] == op) return m;
    }
    return std::nullopt;
  }

 private:
  void write_all(const void* data, std::size_t size) {
    const auto* p = static_cast<const char*>(data);
    while (size > 0) {
      const ssize_t n = ::send(fd_, p, size, MSG_NOSIGNAL);
      if (n <= 0) throw std::runtime_error("write to the bridge failed");
      p += n;
      size -= static_cast<std::size_t>(n);
    }
  }
  bool read_exact(void* data, std::size_t size, std::chrono::milliseconds timeout) {
    auto* p = static_cast<char*>(data);
    const auto until = Clock::now() + timeout;
    while (size > 0) {
      pollfd pfd{fd_, POLLIN, 0};
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - Clock::now());
      if (left.count() <= 0 || poll(&pfd, 1, static_cast<int>(left.count())) <= 0) return false;
      const ssize_t n = ::recv(fd_, p, size, 0);
      if (n <= 0) return false;
      p += n;
      size -= static_cast<std::size_t>(n);
    }
    return true;
  }
  int fd_ = -1;
};

// The channel id of `topic` in the advertisements the client gets.
std::optional<uint32_t> advertised(WsClient& c, const std::string& topic) {
  const auto until = Clock::now() + 20s;
  while (Clock::now() < until) {
    const auto m = c.next_op("advertise", 20s);
    if (!m) return std::nullopt;
    for (const auto& ch : (*m)["channels"]) {
      if (ch["topic"] == topic) return ch["id"].get<uint32_t>();
    }
  }
  return std::nullopt;
}

class Bridge {
 public:
  Bridge() : p_({LOOKOUT_BRIDGE, "--listen", "127.0.0.1:0"}) {
    const std::string marker = "Foxglove WebSocket on ws://127.0.0.1:";
    for (int i = 0; i < 600 && !p_.wait(50ms); ++i) {
      const std::string err = p_.err();
      if (const auto at = err.find(marker); at != std::string::npos) {
        port_ = std::stoi(err.substr(at + marker.size()));
        return;
      }
    }
  }
  int port() const { return port_; }
  ChildProcess& process() { return p_; }

 private:
  ChildProcess p_;
  int port_ = 0;
};

// A volatile (sensor data) writer of T on `topic`.
template <class T>
dds_entity_t writer(runtime::Context& context, const std::string& topic) {
  const dds_entity_t t =
      context.topic(runtime::dds_topic_name(topic), idl::TypeSupport<T>::descriptor());
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
  const dds_entity_t w = dds_create_writer(context.participant(), t, q, nullptr);
  dds_delete_qos(q);
  return w;
}

template <class T>
void write(dds_entity_t w, const T& m) {
  idl::BorrowArena arena;
  typename idl::TypeSupport<T>::CType c{};
  idl::TypeSupport<T>::to_c(m, c, arena);
  dds_write(w, &c);
}

// A 320x240 bgr8 frame (230 KB, the simulator's) numbered by its stamp.
sensor_msgs::msg::Image frame(int32_t number) {
  sensor_msgs::msg::Image m;
  m.header.stamp.sec = number;
  m.header.frame_id = "camera";
  m.width = 320;
  m.height = 240;
  m.encoding = "bgr8";
  m.step = 960;
  m.data.assign(960 * 240, static_cast<uint8_t>(number));
  return m;
}

// The frame number of a Message Data frame of an Image: its stamp's seconds, the first field
// after the 13-byte frame header and the 4-byte CDR encapsulation header (little-endian).
int32_t frame_number(const WsClient::Frame& f) {
  int32_t sec = 0;
  std::memcpy(&sec, f.payload.data() + 13 + 4, 4);
  return sec;
}

std::string subscribe(uint32_t id, uint32_t channel) {
  return json{{"op", "subscribe"}, {"subscriptions", {{{"id", id}, {"channelId", channel}}}}}
      .dump();
}

TEST(BridgeClients, AClientThatNeverReadsHoldsUpNobody) {
  auto context = runtime::Context::create();
  const dds_entity_t camera = writer<sensor_msgs::msg::Image>(*context, "/camera/image_raw");
  ASSERT_GT(camera, 0);
  Bridge bridge;
  ASSERT_GT(bridge.port(), 0) << bridge.process().err();

  WsClient slow(bridge.port(), 4096);
  const auto channel = advertised(slow, "/camera/image_raw");
  ASSERT_TRUE(channel) << bridge.process().err();
  slow.send_text(subscribe(1, *channel));  // and never reads again

  WsClient reader(bridge.port());
  ASSERT_EQ(advertised(reader, "/camera/image_raw"), channel);
  reader.send_text(subscribe(5, *channel));

  std::mutex mu;
  std::vector<int32_t> got;
  std::atomic<bool> done{false};
  std::thread reading([&] {
    while (!done) {
      const auto f = reader.next(200ms);
      if (!f || f->opcode != 2 || f->payload.size() < 21 || f->payload[0] != 0x01) continue;
      std::lock_guard lock(mu);
      got.push_back(frame_number(*f));
    }
  });

  // 20 MB of frames: far more than the slow client's socket buffers take, so the bridge's
  // writes to it block from the first seconds on.
  constexpr int kFrames = 90;
  for (int i = 1; i <= kFrames; ++i) {
    write(camera, frame(i));
    std::this_thread::sleep_for(30ms);
  }
  // The last frame reaches the reading client (the old bridge was then still stuck writing to
  // the slow one, 30 s per frame).
  const auto until = Clock::now() + 20s;
  auto has_last = [&] {
    std::lock_guard lock(mu);
    return !got.empty() && got.back() == kFrames;
  };
  while (!has_last() && Clock::now() < until) std::this_thread::sleep_for(50ms);
  done = true;
  reading.join();
  ASSERT_TRUE(has_last()) << got.size() << " frames, the last " << (got.empty() ? -1 : got.back())
                          << "\n"
                          << bridge.process().err();
  // Most frames arrived, in the order published.
  EXPECT_GE(got.size(), static_cast<std::size_t>(kFrames / 2));
  EXPECT_TRUE(std::is_sorted(got.begin(), got.end()));
  EXPECT_FALSE(bridge.process().wait(0ms)) << "the bridge ended: " << bridge.process().err();
}

TEST(BridgeClients, ATopicWhosePublishersAreGoneIsUnadvertised) {
  auto context = runtime::Context::create();
  dds_entity_t status = writer<lookout_msgs::msg::SearchStatus>(*context, "/search/status");
  const dds_entity_t camera = writer<sensor_msgs::msg::Image>(*context, "/camera/image_raw");
  Bridge bridge;
  ASSERT_GT(bridge.port(), 0) << bridge.process().err();
  WsClient client(bridge.port());
  std::optional<uint32_t> status_channel, camera_channel;
  for (int i = 0; i < 10 && !(status_channel && camera_channel); ++i) {
    const auto m = client.next_op("advertise", 20s);
    ASSERT_TRUE(m) << bridge.process().err();
    for (const auto& ch : (*m)["channels"]) {
      if (ch["topic"] == "/search/status") status_channel = ch["id"].get<uint32_t>();
      if (ch["topic"] == "/camera/image_raw") camera_channel = ch["id"].get<uint32_t>();
    }
  }
  ASSERT_TRUE(status_channel && camera_channel);
  client.send_text(subscribe(3, *status_channel));

  ASSERT_EQ(dds_delete(status), 0);
  const auto m = client.next_op("unadvertise", 20s);
  ASSERT_TRUE(m) << bridge.process().err();
  EXPECT_EQ((*m)["channelIds"], json::array({*status_channel}));  // the camera's stays

  // A publisher again: a new channel, so a client never takes the new topic for the old one.
  status = writer<lookout_msgs::msg::SearchStatus>(*context, "/search/status");
  ASSERT_GT(status, 0);
  const auto again = advertised(client, "/search/status");
  ASSERT_TRUE(again) << bridge.process().err();
  EXPECT_NE(*again, *status_channel);
  EXPECT_GT(camera, 0);
}

}  // namespace
