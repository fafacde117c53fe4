// The Foxglove WebSocket protocol as lookout bridge speaks it: the server's JSON messages and
// Message Data frame laid out as docs/spec.md of foxglove/ws-protocol says, and a client's bad
// messages (not JSON, unknown op, unknown channel, ids reused or unknown) answered by an error
// status that names the problem, with the subscriptions left as they were.
#include "tools/bridge/foxglove_ws.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace lookout::bridge {
namespace {

using nlohmann::json;

TEST(FoxgloveWs, ServerInfoAnnouncesNoCapabilities) {
  const json m = json::parse(server_info_json("lookout bridge", "123"));
  EXPECT_EQ(m["op"], "serverInfo");
  EXPECT_EQ(m["name"], "lookout bridge");
  EXPECT_EQ(m["capabilities"], json::array());
  EXPECT_EQ(m["sessionId"], "123");
}

TEST(FoxgloveWs, AdvertiseGivesCdrWithRos2msgSchemas) {
  const json m = json::parse(
      advertise_json({{3, "/camera/image_raw", "sensor_msgs/msg/Image", "uint32 height\n"},
                      {4, "/map", "x", ""}}));
  EXPECT_EQ(m["op"], "advertise");
  ASSERT_EQ(m["channels"].size(), 2u);
  const json& c = m["channels"][0];
  EXPECT_EQ(c["id"], 3);
  EXPECT_EQ(c["topic"], "/camera/image_raw");
  EXPECT_EQ(c["encoding"], "cdr");
  EXPECT_EQ(c["schemaName"], "sensor_msgs/msg/Image");
  EXPECT_EQ(c["schema"], "uint32 height\n");
  EXPECT_EQ(c["schemaEncoding"], "ros2msg");
  EXPECT_EQ(json::parse(unadvertise_json({3, 4})),
            json::parse(R"({"op":"unadvertise","channelIds":[3,4]})"));
}

TEST(FoxgloveWs, MessageDataIsOpcodeSubscriptionTimeAndPayloadLittleEndian) {
  const uint8_t payload[] = {0x00, 0x01, 0x00, 0x00, 0xAB};
  const auto f = message_data(0x01020304u, 0x1122334455667788ull, payload, sizeof payload);
  const std::vector<uint8_t> want = {0x01, 0x04, 0x03, 0x02, 0x01, 0x88, 0x77, 0x66, 0x55,
                                     0x44, 0x33, 0x22, 0x11, 0x00, 0x01, 0x00, 0x00, 0xAB};
  EXPECT_EQ(f, want);
  EXPECT_EQ(message_data(7, 0, nullptr, 0).size(), 13u);
}

// The one error status a message got, its text.
std::string only_error(const ClientSession::Result& r) {
  EXPECT_EQ(r.replies.size(), 1u);
  if (r.replies.empty()) return "";
  const json m = json::parse(r.replies[0]);
  EXPECT_EQ(m["op"], "status");
  EXPECT_EQ(m["level"], 2);
  return m["message"].get<std::string>();
}

TEST(FoxgloveWs, SubscribeAndUnsubscribe) {
  ClientSession s;
  const auto r = s.handle_text(
      R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":3},{"id":1,"channelId":4}]})",
      {3, 4});
  EXPECT_TRUE(r.replies.empty());
  EXPECT_EQ(r.subscribed_channels, (std::vector<uint32_t>{3, 4}));
  EXPECT_EQ(s.subscriptions_of(3), std::vector<uint32_t>{0});
  EXPECT_EQ(s.subscriptions_of(4), std::vector<uint32_t>{1});
  EXPECT_TRUE(
      s.handle_text(R"({"op":"unsubscribe","subscriptionIds":[0]})", {3, 4}).replies.empty());
  EXPECT_TRUE(s.subscriptions_of(3).empty());
  EXPECT_EQ(s.subscriptions().size(), 1u);
  s.forget_channel(4);
  EXPECT_TRUE(s.subscriptions().empty());
}

TEST(FoxgloveWs, BadClientMessagesGetAStatusThatSaysWhat) {
  ClientSession s;
  const std::set<uint32_t> channels = {3};
  EXPECT_NE(only_error(s.handle_text("{not json", channels)).find("not JSON"), std::string::npos);
  EXPECT_NE(only_error(s.handle_text("[1,2]", channels)).find("'op'"), std::string::npos);
  EXPECT_NE(only_error(s.handle_text(R"({"op":"getParameters","parameterNames":[]})", channels))
                .find("op 'getParameters' is not supported"),
            std::string::npos);
  EXPECT_NE(only_error(s.handle_text(R"({"op":"subscribe"})", channels)).find("no 'subscriptions'"),
            std::string::npos);
  EXPECT_NE(
      only_error(s.handle_text(R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":99}]})",
                               channels))
          .find("no channel 99"),
      std::string::npos);
  EXPECT_NE(
      only_error(s.handle_text(R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":3}]})",
                               channels))
          .find("'id' is -1"),
      std::string::npos);
  EXPECT_NE(only_error(s.handle_text(R"({"op":"subscribe","subscriptions":[{"id":0}]})", channels))
                .find("no 'channelId'"),
            std::string::npos);
  EXPECT_NE(only_error(s.handle_text(R"({"op":"subscribe","subscriptions":[7]})", channels))
                .find("not an object"),
            std::string::npos);
  EXPECT_TRUE(s.subscriptions().empty()) << "nothing bad subscribed";

  ASSERT_TRUE(
      s.handle_text(R"({"op":"subscribe","subscriptions":[{"id":5,"channelId":3}]})", channels)
          .replies.empty());
  EXPECT_NE(
      only_error(
          s.handle_text(R"({"op":"subscribe","subscriptions":[{"id":5,"channelId":3}]})", channels))
          .find("id 5 is already in use"),
      std::string::npos);
  EXPECT_NE(
      only_error(
          s.handle_text(R"({"op":"subscribe","subscriptions":[{"id":6,"channelId":3}]})", channels))
          .find("channel 3 is already subscribed"),
      std::string::npos);
  EXPECT_NE(only_error(s.handle_text(R"({"op":"unsubscribe","subscriptionIds":[8]})", channels))
                .find("no subscription 8"),
            std::string::npos);
  EXPECT_NE(
      only_error(s.handle_text(R"({"op":"unsubscribe"})", channels)).find("no 'subscriptionIds'"),
      std::string::npos);
  EXPECT_EQ(s.subscriptions_of(3), std::vector<uint32_t>{5}) << "the good subscription is kept";

  const uint8_t publish[] = {0x01, 0, 0, 0, 0};
  EXPECT_NE(only_error(s.handle_binary(publish, sizeof publish)).find("opcode 1"),
            std::string::npos);
  EXPECT_NE(only_error(s.handle_binary(nullptr, 0)).find("empty"), std::string::npos);
  // Invalid UTF-8 in what the client sent still gives a valid JSON status.
  const auto r = s.handle_text("{\"op\":\"\xff\"}", channels);
  ASSERT_EQ(r.replies.size(), 1u);
  EXPECT_TRUE(json::accept(r.replies[0])) << r.replies[0];
}

}  // namespace
}  // namespace lookout::bridge

namespace lookout::bridge {
namespace {

SendQueue::Frame frame(uint32_t channel, bool droppable, uint8_t tag, std::size_t size = 10) {
  return {true, channel, droppable, std::vector<uint8_t>(size, tag)};
}

TEST(SendQueue, KeepsTheNewestFramesOfASensorChannel) {
  SendQueue q({3, 1 << 20});
  for (uint8_t i = 0; i < 5; ++i) ASSERT_TRUE(q.push(frame(1, true, i)));
  ASSERT_TRUE(q.push(frame(2, true, 100)));
  EXPECT_EQ(q.dropped(), 2u);
  EXPECT_EQ(q.bytes(), 40u);
  std::vector<uint8_t> order;
  while (auto f = q.pop()) order.push_back(f->bytes[0]);
  // The two oldest of channel 1 went; the others kept their order.
  EXPECT_EQ(order, (std::vector<uint8_t>{2, 3, 4, 100}));
  EXPECT_EQ(q.bytes(), 0u);
}

TEST(SendQueue, NeverDropsControlMessagesOrLatchedChannels) {
  SendQueue q({1, 1 << 20});
  ASSERT_TRUE(q.push({false, 0, false, {'a'}}));
  for (uint8_t i = 0; i < 4; ++i) ASSERT_TRUE(q.push(frame(7, false, i)));
  ASSERT_TRUE(q.push(frame(1, true, 50)));
  ASSERT_TRUE(q.push(frame(1, true, 51)));
  EXPECT_EQ(q.dropped(), 1u);
  std::vector<uint8_t> order;
  while (auto f = q.pop()) order.push_back(f->bytes[0]);
  EXPECT_EQ(order, (std::vector<uint8_t>{'a', 0, 1, 2, 3, 51}));
}

TEST(SendQueue, GivesUpAClientOverItsBytes) {
  SendQueue q({8, 100});
  for (int i = 0; i < 9; ++i) ASSERT_TRUE(q.push(frame(7, false, 1)));
  EXPECT_FALSE(q.given_up());
  EXPECT_FALSE(q.push(frame(7, false, 1, 20)));  // 110 bytes: over
  EXPECT_TRUE(q.given_up());
  EXPECT_TRUE(q.empty());
  EXPECT_EQ(q.bytes(), 0u);
  EXPECT_FALSE(q.push({false, 0, false, {'a'}}));  // nothing more is queued for it
  EXPECT_FALSE(q.pop());
}

}  // namespace
}  // namespace lookout::bridge
