// The Foxglove sessions: what each client is sent, subscriptions, errors, rate limits.
#include "beatsync/console/hub.hpp"

#include <gtest/gtest.h>

namespace beatsync::console {
namespace {

using nlohmann::json;

struct Sent {
  ClientId client;
  std::string message;
  bool binary;
  bool is_data;
};

struct Fixture {
  std::vector<Sent> sent;
  Hub hub{"test", json::object(), [this](ClientId c, std::string m, bool b, bool d) { sent.push_back({c, std::move(m), b, d}); }};
  std::uint32_t poi = 0, mode = 0;
  Fixture() {
    foxglove::Channel a;
    a.topic = "us/poi";
    poi = hub.AddChannel(a, 0.0);
    foxglove::Channel b;
    b.topic = "safety/mode";
    mode = hub.AddChannel(b, 10.0);
  }
  std::vector<Sent> To(ClientId c) const {
    std::vector<Sent> out;
    for (const auto& s : sent)
      if (s.client == c) out.push_back(s);
    return out;
  }
};

TEST(Hub, ANewClientGetsServerInfoThenEveryChannel) {
  Fixture f;
  EXPECT_EQ(f.poi, 1u);
  EXPECT_EQ(f.mode, 2u);
  EXPECT_EQ(f.hub.ChannelOf("safety/mode"), 2u);
  EXPECT_EQ(f.hub.ChannelOf("nothing"), 0u);
  f.hub.OnOpen(5);
  ASSERT_EQ(f.sent.size(), 2u);
  EXPECT_EQ(json::parse(f.sent[0].message)["op"], "serverInfo");
  const json adv = json::parse(f.sent[1].message);
  EXPECT_EQ(adv["op"], "advertise");
  EXPECT_EQ(adv["channels"].size(), 2u);
  EXPECT_FALSE(f.sent[1].is_data) << "never dropped";
}

TEST(Hub, EachSubscriberGetsTheMessageUnderItsOwnSubscriptionId) {
  Fixture f;
  f.hub.OnOpen(1);
  f.hub.OnOpen(2);
  f.hub.OnText(1, R"({"op":"subscribe","subscriptions":[{"id":10,"channelId":1}]})");
  f.hub.OnText(2, R"({"op":"subscribe","subscriptions":[{"id":20,"channelId":1},{"id":21,"channelId":2}]})");
  f.sent.clear();
  EXPECT_TRUE(f.hub.Wanted(1));
  ASSERT_TRUE(f.hub.Admit(1, 0));
  f.hub.Publish(1, 99, "{\"x\":1}", 0);
  ASSERT_EQ(f.sent.size(), 2u);
  std::string error;
  for (const auto& s : f.sent) {
    EXPECT_TRUE(s.binary);
    EXPECT_TRUE(s.is_data);
    const auto m = foxglove::ParseMessageData(s.message, &error);
    ASSERT_TRUE(m) << error;
    EXPECT_EQ(m->subscription_id, s.client == 1 ? 10u : 20u);
    EXPECT_EQ(m->receive_time_ns, 99u);
    EXPECT_EQ(m->payload, "{\"x\":1}");
  }
  // Unsubscribed, and gone: nobody wants channel 1 any more.
  f.hub.OnText(1, R"({"op":"unsubscribe","subscriptionIds":[10]})");
  f.hub.OnClose(2);
  EXPECT_FALSE(f.hub.Wanted(1));
  EXPECT_FALSE(f.hub.Admit(1, 1));
  EXPECT_EQ(f.hub.clients(), 1u);
}

TEST(Hub, BadRequestsAreAnsweredWithAStatusNamingThem) {
  Fixture f;
  f.hub.OnOpen(1);
  f.sent.clear();
  f.hub.OnText(1, R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":9}]})");
  f.hub.OnText(1, R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":1}]})");
  f.hub.OnText(1, R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":2}]})");
  f.hub.OnText(1, R"({"op":"unsubscribe","subscriptionIds":[4]})");
  f.hub.OnText(1, "garbage");
  f.hub.OnText(1, R"({"op":"callService"})");
  std::vector<std::string> said;
  for (const auto& s : f.To(1)) {
    const json j = json::parse(s.message);
    EXPECT_EQ(j["op"], "status");
    said.push_back(j["message"]);
  }
  ASSERT_EQ(said.size(), 5u);
  EXPECT_NE(said[0].find("no channel 9"), std::string::npos) << said[0];
  EXPECT_NE(said[1].find("subscription id 1 is in use"), std::string::npos) << said[1];
  EXPECT_NE(said[2].find("no subscription 4"), std::string::npos) << said[2];
  EXPECT_NE(said[3].find("not JSON"), std::string::npos) << said[3];
  EXPECT_NE(said[4].find("'callService' is not served"), std::string::npos) << said[4];
  // The good subscription stands.
  EXPECT_TRUE(f.hub.Wanted(1));
}

TEST(Hub, ASubscriptionsOwnRateLimitHoldsForItAlone) {
  Fixture f;
  f.hub.OnOpen(1);
  f.hub.OnOpen(2);
  f.hub.OnText(1, R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":1,"maxRateHz":25}]})");
  f.hub.OnText(2, R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":1}]})");
  f.sent.clear();
  // 100 Hz for a second: the limited one gets 25, the other all 100.
  for (std::int64_t t = 0; t < 1'000'000'000; t += 10'000'000)
    if (f.hub.Admit(1, t)) f.hub.Publish(1, static_cast<std::uint64_t>(t), "{}", t);
  EXPECT_NEAR(static_cast<double>(f.To(1).size()), 25.0, 1.0);
  EXPECT_EQ(f.To(2).size(), 100u);
  // Alone, the limited subscriber's channel is not even encoded between its slots.
  f.hub.OnClose(2);
  int admitted = 0;
  for (std::int64_t t = 1'000'000'000; t < 2'000'000'000; t += 10'000'000) {
    if (!f.hub.Admit(1, t)) continue;
    ++admitted;
    f.hub.Publish(1, 0, "{}", t);
  }
  EXPECT_NEAR(admitted, 25, 1);
  // A bad rate is refused by name.
  f.sent.clear();
  f.hub.OnText(1, R"({"op":"subscribe","subscriptions":[{"id":2,"channelId":2,"maxRateHz":-1}]})");
  ASSERT_EQ(f.To(1).size(), 1u);
  EXPECT_NE(f.To(1)[0].message.find("maxRateHz"), std::string::npos);
}

TEST(Hub, AChannelsRateLimitHoldsForAllItsSubscribers) {
  Fixture f;
  f.hub.OnOpen(1);
  f.hub.OnText(1, R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":2}]})");
  int admitted = 0;
  for (std::int64_t t = 0; t < 1'000'000'000; t += 1'000'000) admitted += f.hub.Admit(2, t);
  EXPECT_NEAR(admitted, 10, 1);
  f.sent.clear();
  f.hub.PublishTime(123);
  ASSERT_EQ(f.sent.size(), 1u);
  EXPECT_EQ(f.sent[0].message, foxglove::Time(123));
}

}  // namespace
}  // namespace beatsync::console
