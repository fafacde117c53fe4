// The Foxglove WebSocket protocol (https://github.com/foxglove/ws-protocol, docs/spec.md), the
// part `lookout bridge` speaks: the server's JSON messages (serverInfo, advertise, unadvertise,
// status), its binary Message Data frame, and one client's subscriptions kept from the JSON it
// sends. Pure C++: no sockets, no DDS, so the framing and the handling of bad client messages
// are unit-tested on their own.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace lookout::bridge {

// The subprotocols a client may ask for, the newer first.
inline constexpr const char* kSubprotocols[] = {"foxglove.sdk.v1", "foxglove.websocket.v1"};

// Binary opcodes the server sends.
inline constexpr uint8_t kMessageData = 0x01;

enum class StatusLevel { kInfo = 0, kWarning = 1, kError = 2 };

// One topic as advertised: CDR messages with the type's ros2msg schema (as an MCAP recording
// holds it).
struct Channel {
  uint32_t id = 0;
  std::string topic;        // ROS name: /camera/image_raw
  std::string schema_name;  // sensor_msgs/msg/Image
  std::string schema;       // the .msg text with its dependencies
};

std::string server_info_json(const std::string& name, const std::string& session_id);
std::string advertise_json(const std::vector<Channel>& channels);
std::string unadvertise_json(const std::vector<uint32_t>& channel_ids);
std::string status_json(StatusLevel level, const std::string& message);

// Message Data: opcode 0x01, subscription id (uint32), receive time in nanoseconds (uint64),
// both little-endian, then the payload (here the sample's CDR, encapsulation header included).
std::vector<uint8_t> message_data(uint32_t subscription_id, uint64_t receive_time_ns,
                                  const uint8_t* payload, std::size_t size);

// A client's subscriptions, from the JSON messages it sends. Anything wrong in a message (not
// JSON, no op, an op the server does not take, an unknown channel, an id already in use) is
// answered by a status message that says what, and changes nothing else.
class ClientSession {
 public:
  struct Result {
    std::vector<std::string> replies;           // status messages to send back
    std::vector<uint32_t> subscribed_channels;  // channels this message subscribed to
  };

  // `channels`: the ids advertised to this client.
  Result handle_text(std::string_view text, const std::set<uint32_t>& channels);
  // Binary messages from a client (Client Message Data, service calls) need capabilities the
  // server does not announce.
  Result handle_binary(const uint8_t* data, std::size_t size) const;

  // The client's subscription ids on a channel (one at most, as the spec allows).
  std::vector<uint32_t> subscriptions_of(uint32_t channel) const;
  // Ends the subscriptions of channels no longer advertised.
  void forget_channel(uint32_t channel);
  const std::map<uint32_t, uint32_t>& subscriptions() const { return by_id_; }

 private:
  std::map<uint32_t, uint32_t> by_id_;  // subscription id -> channel id
};

// What is still to be sent to one client. The DDS thread only queues and the client's own thread
// sends, so a client that reads slowly holds up neither the others nor the DDS readers. Bounded:
// a channel of sensor data (volatile: a newer sample supersedes an older one, as for a
// best-effort reader) keeps its newest `per_channel` frames, the oldest of it dropped first;
// control messages and latched channels (map, plan, found objects: state a viewer would lose)
// are never dropped, but a client with more than `max_bytes` waiting no longer reads at all and
// is given up.
class SendQueue {
 public:
  struct Limits {
    std::size_t per_channel = 8;
    std::size_t max_bytes = std::size_t{64} << 20;
  };
  struct Frame {
    bool binary = false;
    uint32_t channel = 0;    // binary Message Data: its channel
    bool droppable = false;  // sensor data: the oldest of its channel may be dropped
    std::vector<uint8_t> bytes;
  };

  SendQueue() = default;
  explicit SendQueue(Limits limits) : limits_(limits) {}

  // false: the client is over max_bytes and given up (nothing is queued for it any more).
  bool push(Frame f);
  std::optional<Frame> pop();
  bool empty() const { return frames_.empty(); }
  bool given_up() const { return given_up_; }
  std::size_t bytes() const { return bytes_; }
  uint64_t dropped() const { return dropped_; }

 private:
  Limits limits_;
  std::deque<Frame> frames_;
  std::map<uint32_t, std::size_t> per_channel_;  // droppable frames queued, by channel
  std::size_t bytes_ = 0;
  uint64_t dropped_ = 0;
  bool given_up_ = false;
};

}  // namespace lookout::bridge
