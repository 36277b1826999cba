// Per-node health from health samples and stream gaps, on hand-made timelines.
#include "beatsync/console/node_health.hpp"

#include <gtest/gtest.h>

namespace beatsync::console {
namespace {

constexpr std::int64_t kMs = 1'000'000;

const nlohmann::json* Node(const nlohmann::json& summary, const std::string& name) {
  for (const auto& n : summary["nodes"])
    if (n["node"] == name) return &n;
  return nullptr;
}

TEST(NodeHealth, RateLatencyAndGapsOverTheDeadline) {
  NodeHealthTable t({{"robot/state", 0.020}}, {1.5, 1.0});
  // 100 Hz with 1 ms latency, then one 50 ms gap, then 100 Hz again.
  std::int64_t now = 0;
  for (int i = 0; i < 50; ++i, now += 10 * kMs) t.OnSample("robot/state", "robot", now - kMs, now, now);
  now += 40 * kMs;
  for (int i = 0; i < 50; ++i, now += 10 * kMs) t.OnSample("robot/state", "robot", now - 2 * kMs, now, now);
  EXPECT_EQ(t.deadline_misses("robot", "robot/state"), 1u);
  const auto s = t.Summary(now - 10 * kMs);
  const auto* robot = Node(s, "robot");
  ASSERT_NE(robot, nullptr);
  const auto& topic = (*robot)["topics"][0];
  EXPECT_EQ(topic["topic"], "robot/state");
  // The last second holds 47 samples before the gap and 50 after it.
  EXPECT_NEAR(topic["rate_hz"].get<double>(), 97.0, 1e-9);
  EXPECT_NEAR(topic["latency_ms_p50"].get<double>(), 2.0, 1e-9);
  EXPECT_EQ(topic["deadline_misses"], 1);
  EXPECT_FALSE(topic["stale"].get<bool>());
  EXPECT_FALSE((*robot)["alive"].get<bool>()) << "no health sample yet";
  EXPECT_TRUE((*robot)["health_age_s"].is_null());
  // Silent now for longer than the deadline: stale, and counted as a miss.
  const auto later = t.Summary(now + 100 * kMs);
  const auto& silent = (*Node(later, "robot"))["topics"][0];
  EXPECT_TRUE(silent["stale"].get<bool>());
  EXPECT_EQ(silent["deadline_misses"], 2);
  EXPECT_EQ((*Node(t.Summary(now + 2000 * kMs), "robot"))["topics"][0]["rate_hz"], 0.0) << "none in the last second";
}

TEST(NodeHealth, AliveWhileHealthSamplesComeWithinTheLease) {
  NodeHealthTable t({}, {1.5, 2.0});
  t.OnHealth("imaging", "OK", 12.5, 40960, "imaging-cart", 0);
  auto s = t.Summary(1000 * kMs);
  const auto* n = Node(s, "imaging");
  ASSERT_NE(n, nullptr);
  EXPECT_TRUE((*n)["alive"].get<bool>());
  EXPECT_EQ((*n)["status"], "OK");
  EXPECT_DOUBLE_EQ((*n)["cpu_percent"].get<double>(), 12.5);
  EXPECT_EQ((*n)["rss_kb"], 40960);
  EXPECT_EQ((*n)["host"], "imaging-cart");
  s = t.Summary(1600 * kMs);
  EXPECT_FALSE((*Node(s, "imaging"))["alive"].get<bool>());
  EXPECT_NEAR((*Node(s, "imaging"))["health_age_s"].get<double>(), 1.6, 1e-9);
}

TEST(NodeHealth, ATopicWithoutADeadlineHasNoMisses) {
  NodeHealthTable t({}, {});
  t.OnSample("ecg/wave", "ecg-detector", 0, 0, 0);
  t.OnSample("ecg/wave", "ecg-detector", 0, 0, 5000 * kMs);
  EXPECT_EQ(t.deadline_misses("ecg-detector", "ecg/wave"), 0u);
  EXPECT_FALSE((*Node(t.Summary(9000 * kMs), "ecg-detector"))["topics"][0]["stale"].get<bool>());
}

}  // namespace
}  // namespace beatsync::console
