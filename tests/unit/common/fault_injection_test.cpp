#include "beatsync/common/fault_injection.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "beatsync/common/clock.hpp"
#include "test_support.hpp"

namespace beatsync {
namespace {

FaultPlan Plan(const std::string& yaml) { return config::LoadString<FaultPlan>(yaml, "plan.yaml"); }

TEST(FaultPlan, WhatIsActiveWhen) {
  const FaultPlan p = Plan(R"(faults:
  - {at_s: 10, fault: silence, topic: us/poi, duration_s: 0.5}
  - {at_s: 12, fault: clock_step, step_ms: 50}
  - {at_s: 16, fault: clock_step, step_ms: -20}
  - {at_s: 20, fault: freeze_frames, duration_s: 1}
  - {at_s: 30, fault: corrupt_frames, duration_s: 1, corruption: truncate}
)");
  EXPECT_FALSE(p.Silenced("us/poi", 9.999));
  EXPECT_TRUE(p.Silenced("us/poi", 10.0));
  EXPECT_TRUE(p.Silenced("us/poi", 10.499));
  EXPECT_FALSE(p.Silenced("us/poi", 10.5)) << "the window is [at, at + duration)";
  EXPECT_FALSE(p.Silenced("ecg/wave", 10.2)) << "only its topic";
  EXPECT_EQ(p.ClockStepNs(11.9), 0);
  EXPECT_EQ(p.ClockStepNs(12.0), 50 * kNsPerMs);
  EXPECT_EQ(p.ClockStepNs(17.0), 30 * kNsPerMs) << "steps add up";
  EXPECT_EQ(p.FrameFault(19.99), nullptr);
  ASSERT_NE(p.FrameFault(20.5), nullptr);
  EXPECT_EQ(p.FrameFault(20.5)->fault, FaultKind::kFreezeFrames);
  ASSERT_NE(p.FrameFault(30.0), nullptr);
  EXPECT_EQ(p.FrameFault(30.0)->corruption, FrameCorruption::kTruncate);
  EXPECT_EQ(p.FrameFault(31.0), nullptr);
  EXPECT_EQ(p.Arrhythmia(), nullptr);
}

TEST(FaultPlan, AHeldWriteGoesOnAtTheEndOfItsBlock) {
  const FaultPlan p = Plan(R"(faults:
  - {at_s: 10, fault: block_writes, topic: robot/state, duration_s: 1}
  - {at_s: 20, fault: block_writes, duration_s: 0.5}
  - {at_s: 20.4, fault: block_writes, topic: robot/command, duration_s: 1}
)");
  EXPECT_DOUBLE_EQ(p.WriteReleaseS("robot/state", 9.999), 9.999) << "before the block: at once";
  EXPECT_DOUBLE_EQ(p.WriteReleaseS("robot/state", 10.0), 11.0);
  EXPECT_DOUBLE_EQ(p.WriteReleaseS("robot/state", 10.7), 11.0);
  EXPECT_DOUBLE_EQ(p.WriteReleaseS("robot/state", 11.0), 11.0) << "the window is [at, at + duration)";
  EXPECT_DOUBLE_EQ(p.WriteReleaseS("robot/command", 10.5), 10.5) << "only its topic";
  EXPECT_DOUBLE_EQ(p.WriteReleaseS("health", 20.1), 20.5) << "no topic: every topic";
  EXPECT_DOUBLE_EQ(p.WriteReleaseS("robot/command", 20.1), 21.4) << "released into an overlapping block, it waits that out too";
  EXPECT_FALSE(p.Silenced("robot/state", 10.5)) << "held, not dropped";
}

TEST(FaultPlan, AClockStepBeforeTheStartIsAClockThatDisagreesFromTheFirstStamp) {
  const FaultPlan p = Plan("faults:\n  - {at_s: -60, fault: clock_step, step_ms: 40}\n");
  EXPECT_EQ(p.ClockStepNs(-59.0), 40 * kNsPerMs) << "while the node starts, before t = 0";
  EXPECT_EQ(p.ClockStepNs(100.0), 40 * kNsPerMs);
}

TEST(FaultPlan, BadStepsAreClearErrors) {
  auto error_of = [](const std::string& yaml) {
    try {
      Plan(yaml);
    } catch (const config::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("faults:\n  - {at_s: 1, fault: silence, duration_s: 1}\n").find("topic: is required for a silence"), std::string::npos);
  EXPECT_NE(error_of("faults:\n  - {at_s: 1, fault: silence, topic: x}\n").find("must be > 0 for silence"), std::string::npos);
  EXPECT_NE(error_of("faults:\n  - {at_s: 1, fault: clock_step}\n").find("must not be 0"), std::string::npos);
  EXPECT_NE(error_of("faults:\n  - {at_s: 1, fault: block_writes}\n").find("must be > 0 for block_writes"), std::string::npos);
  EXPECT_NE(error_of("faults:\n  - {at_s: 1, fault: arrhythmia}\n").find("required for an arrhythmia"), std::string::npos);
  EXPECT_NE(error_of("faults:\n  - {at_s: 1, fault: melt}\n").find("melt"), std::string::npos);
  EXPECT_NE(error_of("faults:\n  - {at_s: -1, fault: silence, topic: us/poi, duration_s: 1}\n").find("at_s: must be >= 0 for silence"),
            std::string::npos);
  EXPECT_NE(error_of("faults:\n  - {at_s: 1, fault: arrhythmia, record: a}\n  - {at_s: 2, fault: arrhythmia, record: b}\n")
                .find("at most one arrhythmia"),
            std::string::npos);
}

TEST(FaultPlan, FrameFaultsChangeThePixels) {
  const std::vector<std::uint8_t> good(64 * 48, 90), fresh(64 * 48, 120);
  FaultStep freeze;
  freeze.fault = FaultKind::kFreezeFrames;
  std::vector<std::uint8_t> px = fresh;
  ApplyFrameFault(freeze, good, 1, &px);
  EXPECT_EQ(px, good) << "a freeze repeats the last good frame";
  FaultStep noise;
  noise.fault = FaultKind::kCorruptFrames;
  std::vector<std::uint8_t> ramp(64 * 48);
  for (std::size_t i = 0; i < ramp.size(); ++i) ramp[i] = static_cast<std::uint8_t>(i % 256);
  px = ramp;
  ApplyFrameFault(noise, good, 1, &px);
  ASSERT_EQ(px.size(), ramp.size());
  int changed = 0;
  for (std::size_t i = 0; i < px.size(); ++i) changed += px[i] != ramp[i];
  EXPECT_GT(changed, static_cast<int>(px.size()) * 9 / 10) << "the pixels moved";
  std::vector<std::uint8_t> a = px, b = ramp;
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  EXPECT_EQ(a, b) << "the frame's own grey levels: no black or saturated frame";
  FaultStep truncate = noise;
  truncate.corruption = FrameCorruption::kTruncate;
  px = fresh;
  ApplyFrameFault(truncate, good, 1, &px);
  EXPECT_EQ(px.size(), fresh.size() / 2);
}

TEST(FaultPlan, NoPlanNoFault) {
  // A normal run installs none: the clock is not stepped and no topic is silenced.
  EXPECT_EQ(NodeFaults(), nullptr);
  EXPECT_EQ(NodeFaultClockStepNs(1'700'000'000LL * kNsPerSecond), 0);
  EXPECT_FALSE(NodeFaultSilenced("us/poi"));
}

}  // namespace
}  // namespace beatsync
