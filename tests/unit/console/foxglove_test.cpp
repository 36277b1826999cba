// The Foxglove WebSocket protocol v1 messages, against the protocol's own examples and layout.
#include "beatsync/console/foxglove.hpp"

#include <gtest/gtest.h>

namespace beatsync::console::foxglove {
namespace {

using nlohmann::json;

TEST(Foxglove, MessageDataIsOpcodeOneThenLittleEndianIdAndTimeThenThePayload) {
  const std::string m = MessageData(0x01020304u, 0x1122334455667788ull, "{\"a\":1}");
  ASSERT_EQ(m.size(), 13u + 7u);
  const std::string head = m.substr(0, 13);
  const unsigned char expected[13] = {0x01, 0x04, 0x03, 0x02, 0x01, 0x88, 0x77, 0x66, 0x55, 0x44, 0x33, 0x22, 0x11};
  for (int i = 0; i < 13; ++i) EXPECT_EQ(static_cast<unsigned char>(head[i]), expected[i]) << "byte " << i;
  EXPECT_EQ(m.substr(13), "{\"a\":1}");
  std::string error;
  const auto parsed = ParseMessageData(m, &error);
  ASSERT_TRUE(parsed) << error;
  EXPECT_EQ(parsed->subscription_id, 0x01020304u);
  EXPECT_EQ(parsed->receive_time_ns, 0x1122334455667788ull);
  EXPECT_EQ(parsed->payload, "{\"a\":1}");
}

TEST(Foxglove, AFrameTooShortOrOfAnotherOpcodeIsAnErrorThatSaysSo) {
  std::string error;
  EXPECT_FALSE(ParseMessageData(std::string(12, '\x01'), &error));
  EXPECT_NE(error.find("12 bytes"), std::string::npos) << error;
  EXPECT_FALSE(ParseMessageData(Time(5) + "four", &error));
  EXPECT_NE(error.find("opcode 2"), std::string::npos) << error;
}

TEST(Foxglove, TimeIsOpcodeTwoAndEightBytes) {
  const std::string t = Time(256);
  ASSERT_EQ(t.size(), 9u);
  EXPECT_EQ(t[0], '\x02');
  EXPECT_EQ(t[1], '\x00');
  EXPECT_EQ(t[2], '\x01');
}

TEST(Foxglove, ServerInfoAndAdvertiseCarryTheSpecsFields) {
  const json info = json::parse(ServerInfo("beatsync", {"time"}, {{"mode", "live"}}, "42"));
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["name"], "beatsync");
  EXPECT_EQ(info["capabilities"], json::array({"time"}));
  EXPECT_TRUE(info["supportedEncodings"].is_array());
  EXPECT_EQ(info["metadata"]["mode"], "live");
  EXPECT_EQ(info["sessionId"], "42");
  Channel c;
  c.id = 3;
  c.topic = "us/poi";
  c.schema_name = "beatsync.idl.PoiMeasurement";
  c.schema = "{}";
  const json adv = json::parse(Advertise({c}));
  EXPECT_EQ(adv["op"], "advertise");
  ASSERT_EQ(adv["channels"].size(), 1u);
  EXPECT_EQ(adv["channels"][0]["id"], 3);
  EXPECT_EQ(adv["channels"][0]["topic"], "us/poi");
  EXPECT_EQ(adv["channels"][0]["encoding"], "json");
  EXPECT_EQ(adv["channels"][0]["schemaName"], "beatsync.idl.PoiMeasurement");
  EXPECT_EQ(adv["channels"][0]["schemaEncoding"], "jsonschema");
  const json st = json::parse(Status(StatusLevel::kWarning, "careful"));
  EXPECT_EQ(st["op"], "status");
  EXPECT_EQ(st["level"], 1);
}

TEST(Foxglove, SubscribeAndUnsubscribeParse) {
  std::string error;
  auto m = ParseClientMessage(R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":3},{"id":7,"channelId":1}]})", &error);
  ASSERT_TRUE(m) << error;
  EXPECT_EQ(m->kind, ClientMessage::Kind::kSubscribe);
  ASSERT_EQ(m->subscriptions.size(), 2u);
  EXPECT_EQ(m->subscriptions[1].id, 7u);
  EXPECT_EQ(m->subscriptions[1].channel_id, 1u);
  m = ParseClientMessage(R"({"op":"unsubscribe","subscriptionIds":[0,7]})", &error);
  ASSERT_TRUE(m) << error;
  EXPECT_EQ(m->kind, ClientMessage::Kind::kUnsubscribe);
  EXPECT_EQ(m->subscription_ids, (std::vector<std::uint32_t>{0, 7}));
  m = ParseClientMessage(R"({"op":"getParameters","parameterNames":[]})", &error);
  ASSERT_TRUE(m) << error;
  EXPECT_EQ(m->kind, ClientMessage::Kind::kOther);
  EXPECT_EQ(m->op, "getParameters");
}

TEST(Foxglove, MalformedClientMessagesAreErrorsNamingWhatIsWrong) {
  struct Case {
    const char* text;
    const char* says;
  };
  for (const Case& c : {Case{"{not json", "not JSON"}, Case{"[1,2]", "no string 'op'"}, Case{R"({"op":5})", "no string 'op'"},
                        Case{R"({"op":"subscribe"})", "'subscriptions' is not an array"},
                        Case{R"({"op":"subscribe","subscriptions":[{"id":1}]})", "subscriptions[0]: no 'channelId'"},
                        Case{R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":2}]})", "'id' is not an unsigned"},
                        Case{R"({"op":"subscribe","subscriptions":[{"id":4294967296,"channelId":2}]})", "'id' is not an unsigned"},
                        Case{R"({"op":"unsubscribe","subscriptionIds":["a"]})", "subscriptionIds[0] is not"}}) {
    std::string error;
    EXPECT_FALSE(ParseClientMessage(c.text, &error)) << c.text;
    EXPECT_NE(error.find(c.says), std::string::npos) << c.text << " -> " << error;
  }
}

}  // namespace
}  // namespace beatsync::console::foxglove
