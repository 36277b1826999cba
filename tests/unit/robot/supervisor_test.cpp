#include "beatsync/robot/supervisor.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "beatsync/common/clock.hpp"
#include "test_support.hpp"

namespace beatsync::robot {
namespace {

// A drive whose position the test sets and whose input it reads.
class FakeBackend : public Backend {
 public:
  std::string name() const override { return "fake"; }
  void AdvanceTo(double t) override {
    if (t > t_) integral_ += input_ * (t - t_);
    t_ = std::max(t_, t);
  }
  void Apply(double u) override { input_ = u; }
  double MeasuredPositionM() override { return position_m; }
  double VelocityMS() const override { return 0; }
  double AppliedIntegral() const override { return integral_; }
  double AppliedInput() const override { return input_; }
  double TimeS() const override { return t_; }
  double input() const { return input_; }
  double position_m = 0.0;

 private:
  double t_ = 0, input_ = 0, integral_ = 0;
};

PlantConfig VoiceCoil() { return LoadPlant("voice-coil", testing::ConfigDir()); }

RobotCommandIn Command(double u, std::uint64_t seq) { return {u, seq, 0, 0, "controller-primary"}; }

TEST(Supervisor, FollowsOnlyOnceTrackingAndACommandHaveArrived) {
  FakeBackend drive;
  Supervisor s(SupervisorConfig{}, VoiceCoil(), drive);
  s.Tick(0.00);
  s.OnCommand(0.005, Command(0.5, 1));
  EXPECT_EQ(s.phase(), Phase::kIdle) << "no TRACKING yet";
  s.OnSafetyMode(0.008, true, "every stream alive");
  EXPECT_EQ(s.phase(), Phase::kIdle) << "TRACKING alone does not move the tool";
  s.OnCommand(0.010, Command(0.5, 2));
  EXPECT_EQ(s.phase(), Phase::kFollowing);
  EXPECT_DOUBLE_EQ(drive.input(), 0.5);
  const RobotStateOut out = s.Tick(0.02);
  EXPECT_EQ(out.command_seq, 2u);
  EXPECT_EQ(out.command_source, "controller-primary");
  EXPECT_FALSE(out.retracting);
  // A command beyond the actuator's limit is held at the limit.
  s.OnCommand(0.021, Command(1e6, 3));
  EXPECT_DOUBLE_EQ(drive.input(), VoiceCoil().input_limit);
}

TEST(Supervisor, TheWatchdogRetractsAndOnlyTheMonitorsOwnRecoveryRearms) {
  SupervisorConfig c;
  c.watchdog_s = 0.05;
  FakeBackend drive;
  drive.position_m = -0.004;
  Supervisor s(c, VoiceCoil(), drive);
  s.OnSafetyMode(0.0, true, "ok");
  s.OnCommand(0.01, Command(0.1, 1));
  s.Tick(0.05);
  EXPECT_EQ(s.phase(), Phase::kFollowing) << "40 ms without a command is inside the watchdog";
  s.Tick(0.07);
  EXPECT_EQ(s.phase(), Phase::kRetracting) << "60 ms without a command";
  EXPECT_EQ(s.retract_cause(), RetractCause::kWatchdog);
  // The hold loop pulls back towards 10 mm behind where the tool was: away from the tissue.
  const double sign = VelocityGain(VoiceCoil()) < 0 ? -1.0 : 1.0;
  s.Tick(0.08);
  EXPECT_LT(sign * drive.input(), 0.0);
  // An unbroken TRACKING does not re-arm after a watchdog retraction: the monitor may not have
  // seen the gap.
  s.OnSafetyMode(0.09, true, "still ok");
  EXPECT_EQ(s.phase(), Phase::kRetracting);
  s.OnCommand(0.10, Command(0.1, 2));
  EXPECT_EQ(s.phase(), Phase::kRetracting) << "commands are ignored while retracting";
  // The monitor saw it: RETRACT, then TRACKING again.
  s.OnSafetyMode(0.20, false, "robot/command: deadline missed");
  s.OnSafetyMode(1.20, true, "every stream clean for 1 s");
  EXPECT_EQ(s.phase(), Phase::kIdle);
  s.OnCommand(1.21, Command(0.1, 3));
  EXPECT_EQ(s.phase(), Phase::kFollowing);
  EXPECT_EQ(s.retractions(), 1);
}

// A command computed on a state older than max_command_age_s when it arrives (a controller's
// write held up, then sent) moves nothing and does not feed the watchdog: with only stale
// commands coming, the watchdog retracts.
TEST(Supervisor, ACommandComputedOnAStaleStateIsNotApplied) {
  SupervisorConfig c;
  c.watchdog_s = 0.05;
  c.max_command_age_s = 0.1;
  FakeBackend drive;
  Supervisor s(c, VoiceCoil(), drive);
  s.OnSafetyMode(0.0, true, "ok");
  auto at = [](double u, std::uint64_t seq, double received_s, double state_s) {
    return RobotCommandIn{u, seq, SecondsToNs(received_s), SecondsToNs(state_s), "controller-primary"};
  };
  s.OnCommand(1.00, at(0.3, 1, 1.00, 0.999));
  ASSERT_EQ(s.phase(), Phase::kFollowing);
  EXPECT_DOUBLE_EQ(drive.input(), 0.3);
  s.OnCommand(1.01, at(0.4, 2, 1.01, 0.92));  // 90 ms old: inside the limit, applied
  EXPECT_DOUBLE_EQ(drive.input(), 0.4);
  s.OnCommand(1.02, at(2.0, 3, 1.02, 0.02));  // computed on a state 1 s old
  EXPECT_DOUBLE_EQ(drive.input(), 0.4) << "a stale command moved the tool";
  EXPECT_EQ(s.stale_commands(), 1u);
  EXPECT_EQ(s.Tick(1.03).command_seq, 2u);
  for (int k = 0; k < 5; ++k) s.OnCommand(1.03 + 0.01 * k, at(2.0, 4 + k, 1.03 + 0.01 * k, 0.03 + 0.01 * k));
  s.Tick(1.075);
  EXPECT_EQ(s.phase(), Phase::kRetracting) << "only stale commands for 65 ms: the watchdog";
  EXPECT_EQ(s.retract_cause(), RetractCause::kWatchdog);
  EXPECT_EQ(s.stale_commands(), 6u);
}

TEST(Supervisor, TheMonitorsRetractAndSilenceRetractAndItsTrackingRearms) {
  for (const bool silent : {false, true}) {
    SCOPED_TRACE(silent ? "safety/mode silent" : "safety mode RETRACT");
    FakeBackend drive;
    Supervisor s(SupervisorConfig{}, VoiceCoil(), drive);
    s.OnSafetyMode(0.0, true, "ok");
    s.OnCommand(0.01, Command(0.1, 1));
    if (silent)
      s.OnSafetyModeSilent(0.02, "safety/mode deadline missed");
    else
      s.OnSafetyMode(0.02, false, "us/poi: deadline missed");
    EXPECT_EQ(s.phase(), Phase::kRetracting);
    EXPECT_EQ(s.retract_cause(), silent ? RetractCause::kSafetyModeSilent : RetractCause::kSafetyMode);
    const auto transitions = s.TakeTransitions();
    ASSERT_EQ(transitions.size(), 2u);
    EXPECT_EQ(transitions[1].to, Phase::kRetracting);
    EXPECT_DOUBLE_EQ(transitions[1].t_s, 0.02);
    EXPECT_TRUE(s.TakeTransitions().empty());
    s.OnSafetyMode(1.0, true, "recovered");
    EXPECT_EQ(s.phase(), Phase::kIdle);
  }
}

TEST(Supervisor, WithoutTheSafetyModeItFollowsCommandsAlone) {
  SupervisorConfig c;
  c.follow_safety_mode = false;
  FakeBackend drive;
  Supervisor s(c, VoiceCoil(), drive);
  s.OnCommand(0.01, Command(0.2, 1));
  EXPECT_EQ(s.phase(), Phase::kFollowing);
  s.OnSafetyMode(0.02, false, "ignored");
  EXPECT_EQ(s.phase(), Phase::kFollowing);
}

TEST(Supervisor, TheReportedCurrentIsTheMeanOverThePeriodHoweverLateTheTick) {
  FakeBackend drive;
  Supervisor s(SupervisorConfig{}, VoiceCoil(), drive);
  s.OnSafetyMode(0.0, true, "ok");
  s.OnCommand(0.0, Command(0.0, 1));
  s.Tick(0.0);
  s.OnCommand(0.005, Command(1.0, 2));  // 0 for 5 ms, then 1 A
  // A tick 30 ms late: 0 A for 5 ms and 1 A for 35 ms of the 40 ms since the last one.
  const RobotStateOut out = s.Tick(0.040);
  EXPECT_NEAR(out.current_a, 35.0 / 40.0, 1e-12);
  EXPECT_DOUBLE_EQ(out.command_current_a, 1.0);
}

TEST(Supervisor, ExcitationIgnoresCommandsAndEnds) {
  SupervisorConfig c;
  c.excitation_mode = true;
  c.excitation.duration_s = 0.5;
  FakeBackend drive;
  Supervisor s(c, VoiceCoil(), drive);
  s.OnSafetyMode(0.0, true, "ok");
  s.OnCommand(0.0, Command(2.0, 1));
  EXPECT_EQ(s.phase(), Phase::kExcitation);
  double peak = 0;
  for (int k = 0; k <= 60; ++k) {
    const RobotStateOut out = s.Tick(0.01 * k);
    EXPECT_EQ(out.command_source, "excitation");
    peak = std::max(peak, std::fabs(out.command_current_a));
  }
  EXPECT_GT(peak, 0.05);
  EXPECT_LT(peak, 1.05 * c.excitation.amplitude_a) << "the tool at 0: no hold-loop share";
  EXPECT_TRUE(s.excitation_done(0.6));
}

TEST(Supervisor, OnTheSimulatedPlantTheRetractionBacksTheToolOffByTheRetractDistance) {
  const PlantConfig plant = VoiceCoil();
  SimulatedBackend drive(plant, 1, -0.005);
  SupervisorConfig c;
  Supervisor s(c, plant, drive);
  s.OnSafetyMode(0.0, true, "ok");
  s.OnCommand(0.0, Command(0.0, 1));
  s.OnSafetyMode(0.01, false, "limit");
  ASSERT_EQ(s.phase(), Phase::kRetracting);
  for (int k = 1; k <= 300; ++k) s.Tick(0.01 * k);  // 3 s: six time constants of the 2 Hz loop
  EXPECT_NEAR(drive.true_position_m(), -0.005 - c.retract_distance_m, 5e-4);
}

}  // namespace
}  // namespace beatsync::robot
