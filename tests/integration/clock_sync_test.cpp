// dds::ClockSync over real DDS, two hosts in one process: a node of host "robot-cart" reads a
// stamp of a node of host "imaging-cart", whose clock runs 25 ms ahead; it asks that node, the
// four stamps give the offset within a millisecond, and the stamp comes back on its own clock.
// Nodes of one host exchange nothing.
#include "beatsync/common/dds/clock_sync.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "beatsync/common/clock.hpp"
#include "test_support.hpp"
#include "dds_test_participant.hpp"

namespace beatsync {
namespace {

constexpr int kDomainClockSync = 177;
constexpr std::int64_t kAheadNs = 25'000'000;

// The system clock of another host, `ahead_ns` ahead of this one's.
class ClockAhead final : public Clock {
 public:
  explicit ClockAhead(std::int64_t ahead_ns) : ahead_ns_(ahead_ns) {}
  std::int64_t SystemNowNs() const override { return real_.SystemNowNs() + ahead_ns_; }
  std::int64_t SteadyNowNs() const override { return real_.SteadyNowNs(); }
  void SleepUntilSteadyNs(std::int64_t steady_ns) override { real_.SleepUntilSteadyNs(steady_ns); }

 private:
  RealClock real_;
  std::int64_t ahead_ns_;
};

dds::ParticipantOptions Options(const std::string& name) { return testing::TestParticipantOptions(kDomainClockSync, name); }

TEST(ClockSync, AnotherHostsClockIsMeasuredAndItsStampsComeOnOurs) {
  RealClock ours;
  ClockAhead theirs(kAheadNs);
  auto robot_p = dds::Participant::Create(Options("robot"));
  auto imaging_p = dds::Participant::Create(Options("imaging"));
  auto monitor_p = dds::Participant::Create(Options("monitor"));
  dds::ClockSync robot(*robot_p, "robot", ours, {}, "robot-cart");
  dds::ClockSync imaging(*imaging_p, "imaging", theirs, {}, "imaging-cart");
  dds::ClockSync monitor(*monitor_p, "monitor", ours, {}, "robot-cart");
  // What each learns from the others' health samples.
  for (auto* c : {&robot, &monitor}) c->NotePeer("imaging", "imaging-cart");
  robot.NotePeer("monitor", "robot-cart");
  monitor.NotePeer("robot", "robot-cart");
  imaging.NotePeer("robot", "robot-cart");

  EXPECT_EQ(robot.SourceOffsetNs("monitor"), 0) << "a node of its own host";
  EXPECT_EQ(robot.SourceOffsetNs("imaging"), 0) << "no estimate yet: taken as it is";
  EXPECT_GE(robot.uncorrected_samples(), 1u);
  // Asked about once, the imaging cart is measured from then on (twice a second).
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < until && (!robot.OffsetToHost("imaging-cart") || robot.OffsetToHost("imaging-cart")->exchanges < 4))
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const auto est = robot.OffsetToHost("imaging-cart");
  ASSERT_TRUE(est.has_value()) << "no exchange with the imaging cart in 20 s";
  EXPECT_NEAR(static_cast<double>(est->offset_ns), static_cast<double>(kAheadNs), 1e6);
  EXPECT_LT(est->delay_ns, 50'000'000);
  EXPECT_NEAR(static_cast<double>(robot.ToLocalNs("imaging", theirs.SystemNowNs()) - ours.SystemNowNs()), 0.0, 2e6);
  // The monitor never read an imaging stamp, and nodes of one host never ask each other.
  EXPECT_FALSE(monitor.OffsetToHost("imaging-cart").has_value());
  EXPECT_TRUE(monitor.Offsets().empty());
  EXPECT_FALSE(imaging.OffsetToHost("robot-cart").has_value()) << "it read no robot-cart stamp";
  EXPECT_EQ(robot.Offsets().size(), 1u);
}

}  // namespace
}  // namespace beatsync
