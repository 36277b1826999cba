#include "beatsync/common/host_stall_probe.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

namespace beatsync {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(StallDetector, OnTimeWakeupsAreNotStalls) {
  StallDetector d(1 * kMs, 5 * kMs);
  d.Start(10 * kMs);
  for (int i = 0; i < 100; ++i) {
    const std::int64_t due = d.due_ns();
    EXPECT_FALSE(d.OnWake(due + 200'000).has_value());  // 0.2 ms late
    EXPECT_EQ(d.due_ns(), due + 1 * kMs);
  }
  EXPECT_EQ(d.wakeups(), 100u);
  EXPECT_EQ(d.max_late_ns(), 200'000);
}

TEST(StallDetector, AStallIsReportedOnceAndTheSlotsItSwallowedAreSkipped) {
  StallDetector d(1 * kMs, 5 * kMs);
  d.Start(10 * kMs);
  const auto stall = d.OnWake(25 * kMs);  // due at 10 ms, woke at 25 ms
  ASSERT_TRUE(stall.has_value());
  EXPECT_EQ(*stall, 15 * kMs);
  EXPECT_EQ(d.due_ns(), 26 * kMs);  // not 11 ms: no train of 14, 13, 12 ... ms "stalls"
  EXPECT_FALSE(d.OnWake(26 * kMs + 100).has_value());
  EXPECT_EQ(d.max_late_ns(), 15 * kMs);
}

TEST(StallDetector, TheThresholdIsExclusive) {
  StallDetector d(1 * kMs, 5 * kMs);
  d.Start(0);
  EXPECT_FALSE(d.OnWake(5 * kMs).has_value());
  d.Start(0);
  EXPECT_TRUE(d.OnWake(5 * kMs + 1).has_value());
}

// The stalls a probe reports, kept from its thread.
struct StallLog {
  std::mutex m;
  std::vector<HostStall> stalls;
  HostStallProbe::OnStall Recorder() {
    return [this](const HostStall& s) {
      std::lock_guard<std::mutex> lock(m);
      stalls.push_back(s);
    };
  }
};

TEST(HostStallProbe, RunsAndStopsPromptly) {
  RealClock clock;
  StallLog log;
  std::mutex& m = log.m;
  std::vector<HostStall>& stalls = log.stalls;
  HostStallProbe probe(clock, {.period_s = 0.001, .threshold_s = 0.005, .priority = 0}, log.Recorder());
  EXPECT_NE(probe.description().find("every 1 ms, stall > 5 ms"), std::string::npos) << probe.description();
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const auto t0 = std::chrono::steady_clock::now();
  probe.Stop();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(500));
  EXPECT_GT(probe.wakeups(), 10u);
  std::lock_guard<std::mutex> lock(m);
  for (const auto& s : stalls) EXPECT_GT(s.late_ms, 5.0);  // only what passed the threshold
}

// The real clock, except that one sleep (the 20th) overruns by 40 ms: the freeze of a host, as
// the probe thread lives it.
class FreezingClock : public Clock {
 public:
  std::int64_t SystemNowNs() const override { return real_.SystemNowNs(); }
  std::int64_t SteadyNowNs() const override { return real_.SteadyNowNs(); }
  void SleepUntilSteadyNs(std::int64_t steady_ns) override {
    real_.SleepUntilSteadyNs(steady_ns + (++sleeps_ == 20 ? 40 * kMs : 0));
  }

 private:
  RealClock real_;
  std::atomic<int> sleeps_{0};
};

TEST(HostStallProbe, SeesAFreezeOfItsThread) {
  FreezingClock clock;
  StallLog log;
  std::mutex& m = log.m;
  std::vector<HostStall>& stalls = log.stalls;
  HostStallProbe probe(clock, {.period_s = 0.001, .threshold_s = 0.005, .priority = 0}, log.Recorder());
  // Wait (bounded) until the probe is well past its 20th wake-up.
  for (int i = 0; i < 400 && probe.wakeups() < 40; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  probe.Stop();
  ASSERT_GE(probe.wakeups(), 40u);
  std::lock_guard<std::mutex> lock(m);
  // The 40 ms freeze is one stall of at least 40 ms (a loaded host may add to it, and add
  // stalls of its own: each is past the threshold).
  ASSERT_FALSE(stalls.empty());
  double longest = 0;
  for (const auto& s : stalls) {
    EXPECT_GT(s.late_ms, 5.0);
    longest = std::max(longest, s.late_ms);
  }
  EXPECT_GE(longest, 40.0);
  EXPECT_GE(probe.max_late_ms(), 40.0);
  const std::int64_t now = RealClock().SystemNowNs();
  for (const auto& s : stalls) EXPECT_LT(s.due_system_ns, now);
}

}  // namespace
}  // namespace beatsync
