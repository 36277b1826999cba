// The drill judge on recordings built by hand: a takeover judged against the control period and
// the law's own steps, and the host-stall rules (a step that meets a system a measured host
// stall retracted is reported apart, and only then).
#include "beatsync/drill/judge.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "beatsync/idl/topics.hpp"
#include "synthetic_recording.hpp"

namespace beatsync::drill {
namespace {

constexpr const char* kPrimary = "controller-primary";
constexpr const char* kBackup = "controller-backup";

// What the system around the recording was: the primary's standby is the backup, the monitor
// watches robot/command, the loop runs at 100 Hz.
SystemFacts Facts() {
  SystemFacts f;
  f.control_period_s = 0.01;
  f.tracking_start_s = 1.0;
  f.watched = {std::string(topics::kRobotCommand.name)};
  f.line_s[std::string(topics::kRobotCommand.name)] = 0.03;
  f.deadline_s[std::string(topics::kRobotCommand.name)] = 0.02;
  f.standby[kPrimary] = kBackup;
  return f;
}

// Modes the monitor published after it began TRACKING at 2 s: (t, mode, reason).
struct ModeChange {
  double t_s;
  idl::SafetyModeKind mode;
  std::string reason;
};

// 20 s at 100 Hz: the tool 3 mm short of a POI moving as 5 mm sin(2 pi t), tracked exactly,
// under the commands of the primary until the robot receives the backup's first one at
// 12.019 s (the primary killed at 12 s). Both controllers write all along, the law's current
// 0.1 A sin(2 pi t): the handover's step is one of the law's own.
std::string TakeoverRecording(const std::string& name, const std::vector<ModeChange>& later_modes,
                              const std::vector<std::pair<double, double>>& stalls) {
  testing::SyntheticRecording rec(name);
  const auto truth_topic = recorder::SimTruthTopic();
  const auto surgeon_topic = recorder::SurgeonCommandTopic();
  const auto state_topic = recorder::RobotStateTopic();
  const auto command_topic = recorder::RobotCommandTopic();
  const auto mode_topic = recorder::SafetyModeTopic();
  idl::SurgeonCommand surgeon;
  surgeon.offset_m(-0.003);
  surgeon.engaged(true);
  rec.Add(surgeon_topic, surgeon, "haptic-master", 0.0);
  std::vector<ModeChange> modes = {{0.5, idl::MODE_RETRACT, "waiting for robot/state"},
                                   {2.0, idl::MODE_TRACKING, "every stream alive and in deadline"}};
  modes.insert(modes.end(), later_modes.begin(), later_modes.end());
  for (const auto& m : modes) {
    idl::SafetyMode s;
    s.mode(m.mode);
    s.reason(m.reason);
    rec.Add(mode_topic, s, "safety-monitor", m.t_s);
  }
  for (const auto& [t, ms] : stalls) rec.HostStall(t, ms);
  for (int k = 0; k <= 2000; ++k) {
    const double t = 0.01 * k;
    const double poi = 0.005 * std::sin(2 * M_PI * t);
    const double current = 0.1 * std::sin(2 * M_PI * t);
    idl::SimTruth truth;
    truth.poi_m(poi);
    rec.Add(truth_topic, truth, "simulator", t);
    idl::RobotCommand command;
    command.current_a(current);
    if (t < 12.0) rec.Add(command_topic, command, kPrimary, t);
    rec.Add(command_topic, command, kBackup, t);
    const bool backup = t > 12.015;
    idl::RobotState state;
    state.position_m(poi - 0.003);
    state.command_current_a(current);
    state.command_source(backup ? kBackup : kPrimary);
    state.command_received_ns(rec.Ns(t - 0.001));
    rec.Add(state_topic, state, "robot", t);
  }
  return rec.Finish();
}

std::vector<DoneStep> KillThePrimaryAt12() {
  DoneStep kill;
  kill.t_s = 12.0;
  kill.action = "kill";
  kill.node = kPrimary;
  return {kill};
}

std::optional<Criterion> Find(const DrillVerdict& v, const std::string& step_prefix, const std::string& name) {
  for (const auto& c : v.criteria)
    if (c.step.rfind(step_prefix, 0) == 0 && c.name == name) return c;
  return std::nullopt;
}

std::string Describe(const DrillVerdict& v) {
  std::string out;
  for (const auto& c : v.criteria)
    out += c.step + " / " + c.name + ": " + (c.pass ? "pass" : "FAIL") + (c.in_host_stall ? " (host stall)" : "") + ", " +
           std::to_string(c.value) + " against " + std::to_string(c.limit) + " " + c.unit + ": " + c.detail + "\n";
  return out;
}

TEST(Judge, AStandbysCommandsWithinThreeControlPeriodsAndAStepOfTheLawsOwnAreATakeover) {
  const std::string path = TakeoverRecording("takeover.sqlite", {}, {});
  const DrillVerdict v = JudgeDrill(path, KillThePrimaryAt12(), DrillCriteria{}, Facts());
  EXPECT_TRUE(v.pass) << Describe(v);
  const auto takeover = Find(v, "kill controller-primary", "takeover");
  ASSERT_TRUE(takeover) << Describe(v);
  EXPECT_TRUE(takeover->pass);
  // The robot received the backup's first command (the state at 12.02 s) at 12.019 s.
  EXPECT_NEAR(takeover->value, 19.0, 1e-3);
  EXPECT_DOUBLE_EQ(takeover->limit, 30.0) << "3 periods of 10 ms";
  const auto jump = Find(v, "kill controller-primary", "command_jump");
  ASSERT_TRUE(jump);
  EXPECT_TRUE(jump->pass) << jump->detail;
  // The law's largest step in the 10 s before: 0.1 A x 2 sin(pi x 0.01) at a zero crossing.
  EXPECT_NEAR(jump->limit, 0.2 * std::sin(M_PI * 0.01), 1e-4);
  for (const char* name : {"takeover_error", "mode_kept", "tissue"}) {
    const auto c = Find(v, "kill controller-primary", name);
    ASSERT_TRUE(c) << name << "\n" << Describe(v);
    EXPECT_TRUE(c->pass) << name << ": " << c->detail;
  }
  const auto loss = Find(v, "run", "loss");
  ASSERT_TRUE(loss);
  EXPECT_TRUE(loss->pass) << loss->detail;

  // Tightened past what the run did, the same takeover fails.
  DrillCriteria strict;
  strict.takeover_periods = 1.5;
  const DrillVerdict s = JudgeDrill(path, KillThePrimaryAt12(), strict, Facts());
  EXPECT_FALSE(s.pass);
  EXPECT_FALSE(Find(s, "kill controller-primary", "takeover")->pass);
  EXPECT_FALSE(Find(s, "kill controller-primary", "takeover")->in_host_stall);
}

// A measured host stall retracted the system at 11.5 s, before the kill: what the kill was to
// show (a takeover while tracking) cannot be judged there. Its four criteria fail, reported
// apart; the same retraction with no stall measured is the system's own, and the takeover is
// judged as usual.
TEST(Judge, AKillThatMeetsASystemAHostStallRetractedIsReportedApartAndOnlyThen) {
  const std::vector<ModeChange> retraction = {
      {11.5, idl::MODE_RETRACT, "robot/state: deadline missed at t = 11.5 s"},
      {11.9, idl::MODE_RETRACT, "recovering: robot/state: deadline missed; clean since t = 11.6 s"}};
  const std::string stalled = TakeoverRecording("stalled.sqlite", retraction, {{11.47, 30.0}});
  const DrillVerdict v = JudgeDrill(stalled, KillThePrimaryAt12(), DrillCriteria{}, Facts());
  EXPECT_TRUE(v.pass) << "failed only inside a measured host stall\n" << Describe(v);
  for (const char* name : {"takeover", "command_jump", "takeover_error", "mode_kept"}) {
    const auto c = Find(v, "kill controller-primary", name);
    ASSERT_TRUE(c) << name << "\n" << Describe(v);
    EXPECT_FALSE(c->pass) << name;
    EXPECT_TRUE(c->in_host_stall) << name;
    EXPECT_NE(c->detail.find("not judged: the monitor was out of TRACKING when the step came, since t = 11.500 s"),
              std::string::npos)
        << c->detail;
  }
  EXPECT_EQ(v.failed(), 0);
  EXPECT_EQ(v.failed_in_host_stalls(), 4);

  const std::string unstalled = TakeoverRecording("unstalled.sqlite", retraction, {});
  const DrillVerdict u = JudgeDrill(unstalled, KillThePrimaryAt12(), DrillCriteria{}, Facts());
  const auto takeover = Find(u, "kill controller-primary", "takeover");
  ASSERT_TRUE(takeover) << Describe(u);
  EXPECT_FALSE(takeover->in_host_stall);
  EXPECT_EQ(takeover->detail.find("not judged"), std::string::npos) << takeover->detail;
  EXPECT_NEAR(takeover->value, 19.0, 1e-3);
}

}  // namespace
}  // namespace beatsync::drill
