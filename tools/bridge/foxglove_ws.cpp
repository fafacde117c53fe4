#include "tools/bridge/foxglove_ws.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <limits>
#include <optional>

namespace lookout::bridge {

using nlohmann::json;

std::string server_info_json(const std::string& name, const std::string& session_id) {
  // No capabilities: the server only streams (no client publishing, parameters or services).
  return json{{"op", "serverInfo"},
              {"name", name},
              {"capabilities", json::array()},
              {"supportedEncodings", json::array()},
              {"metadata", json::object()},
              {"sessionId", session_id}}
      .dump();
}

std::string advertise_json(const std::vector<Channel>& channels) {
  json list = json::array();
  for (const auto& c : channels) {
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", "cdr"},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", "ros2msg"}});
  }
  return json{{"op", "advertise"}, {"channels", list}}.dump();
}

std::string unadvertise_json(const std::vector<uint32_t>& channel_ids) {
  return json{{"op", "unadvertise"}, {"channelIds", channel_ids}}.dump();
}

std::string status_json(StatusLevel level, const std::string& message) {
  return json{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}}.dump(
      -1, ' ', false, json::error_handler_t::replace);
}

std::vector<uint8_t> message_data(uint32_t subscription_id, uint64_t receive_time_ns,
                                  const uint8_t* payload, std::size_t size) {
  std::vector<uint8_t> out(1 + 4 + 8 + size);
  out[0] = kMessageData;
  for (int i = 0; i < 4; ++i) out[1 + i] = static_cast<uint8_t>(subscription_id >> (8 * i));
  for (int i = 0; i < 8; ++i) out[5 + i] = static_cast<uint8_t>(receive_time_ns >> (8 * i));
  if (size > 0) std::copy(payload, payload + size, out.begin() + 13);
  return out;
}

namespace {

std::string error(const std::string& what) {
  return status_json(StatusLevel::kError, what);
}

// A uint32 field of a JSON object, or nothing with `why` saying what is wrong.
std::optional<uint32_t> id_field(const json& object, const char* key, std::string& why) {
  const auto it = object.find(key);
  if (it == object.end()) {
    why = std::string("no '") + key + "'";
  } else if (!it->is_number_unsigned() ||
             it->get<uint64_t>() > std::numeric_limits<uint32_t>::max()) {
    why = std::string("'") + key + "' is " + it->dump() + ", not a non-negative 32-bit integer";
  } else {
    return it->get<uint32_t>();
  }
  return std::nullopt;
}

}  // namespace

ClientSession::Result ClientSession::handle_text(std::string_view text,
                                                 const std::set<uint32_t>& channels) {
  Result r;
  json m;
  try {
    m = json::parse(text);
  } catch (const json::exception& e) {
    r.replies.push_back(error(std::string("message is not JSON: ") + e.what()));
    return r;
  }
  if (!m.is_object() || !m.contains("op") || !m["op"].is_string()) {
    r.replies.push_back(error("message is not a JSON object with a string 'op'"));
    return r;
  }
  const std::string op = m["op"].get<std::string>();
  if (op == "subscribe") {
    if (!m.contains("subscriptions") || !m["subscriptions"].is_array()) {
      r.replies.push_back(error("subscribe: no 'subscriptions' array"));
      return r;
    }
    for (const auto& s : m["subscriptions"]) {
      if (!s.is_object()) {
        r.replies.push_back(error("subscribe: a subscription is " + s.dump() + ", not an object"));
        continue;
      }
      std::string why;
      const auto id = id_field(s, "id", why);
      const auto channel = id ? id_field(s, "channelId", why) : std::nullopt;
      if (!id || !channel) {
        r.replies.push_back(error("subscribe: " + why + " in " + s.dump()));
      } else if (!channels.count(*channel)) {
        r.replies.push_back(
            error("subscribe: no channel " + std::to_string(*channel) + " is advertised"));
      } else if (by_id_.count(*id)) {
        r.replies.push_back(error("subscribe: subscription id " + std::to_string(*id) +
                                  " is already in use (channel " + std::to_string(by_id_.at(*id)) +
                                  ")"));
      } else if (!subscriptions_of(*channel).empty()) {
        r.replies.push_back(error("subscribe: channel " + std::to_string(*channel) +
                                  " is already subscribed (subscription " +
                                  std::to_string(subscriptions_of(*channel).front()) + ")"));
      } else {
        by_id_[*id] = *channel;
        r.subscribed_channels.push_back(*channel);
      }
    }
  } else if (op == "unsubscribe") {
    if (!m.contains("subscriptionIds") || !m["subscriptionIds"].is_array()) {
      r.replies.push_back(error("unsubscribe: no 'subscriptionIds' array"));
      return r;
    }
    for (const auto& v : m["subscriptionIds"]) {
      if (!v.is_number_unsigned() || v.get<uint64_t>() > std::numeric_limits<uint32_t>::max()) {
        r.replies.push_back(error("unsubscribe: subscription id " + v.dump() +
                                  " is not a non-negative 32-bit integer"));
      } else if (by_id_.erase(v.get<uint32_t>()) == 0) {
        r.replies.push_back(error("unsubscribe: no subscription " + v.dump()));
      }
    }
  } else {
    r.replies.push_back(error("op '" + op +
                              "' is not supported: this server streams only (subscribe, "
                              "unsubscribe)"));
  }
  return r;
}

ClientSession::Result ClientSession::handle_binary(const uint8_t* data, std::size_t size) const {
  Result r;
  r.replies.push_back(
      error(size == 0 ? std::string("empty binary message")
                      : "binary message (opcode " + std::to_string(static_cast<int>(data[0])) +
                            ") not supported: the server announces no clientPublish or services"));
  return r;
}

std::vector<uint32_t> ClientSession::subscriptions_of(uint32_t channel) const {
  std::vector<uint32_t> out;
  for (const auto& [id, c] : by_id_) {
    if (c == channel) out.push_back(id);
  }
  return out;
}

void ClientSession::forget_channel(uint32_t channel) {
  std::erase_if(by_id_, [&](const auto& e) { return e.second == channel; });
}

bool SendQueue::push(Frame f) {
  if (given_up_) return false;
  if (f.droppable && per_channel_[f.channel] >= limits_.per_channel) {
    const auto oldest = std::find_if(frames_.begin(), frames_.end(), [&](const Frame& q) {
      return q.droppable && q.channel == f.channel;
    });
    bytes_ -= oldest->bytes.size();
    --per_channel_[f.channel];
    frames_.erase(oldest);
    ++dropped_;
  }
  if (bytes_ + f.bytes.size() > limits_.max_bytes) {
    given_up_ = true;
    dropped_ += frames_.size() + 1;
    frames_.clear();
    per_channel_.clear();
    bytes_ = 0;
    return false;
  }
  if (f.droppable) ++per_channel_[f.channel];
  bytes_ += f.bytes.size();
  frames_.push_back(std::move(f));
  return true;
}

std::optional<SendQueue::Frame> SendQueue::pop() {
  if (frames_.empty()) return std::nullopt;
  Frame f = std::move(frames_.front());
  frames_.pop_front();
  bytes_ -= f.bytes.size();
  if (f.droppable) --per_channel_[f.channel];
  return f;
}

}  // namespace lookout::bridge
