#include <gtest/gtest.h>

#include "beatsync/safety_monitor/cardiac_phase.hpp"
#include "beatsync/safety_monitor/stream_watch.hpp"

namespace beatsync::safety {
namespace {

TEST(StreamWatch, WaitsForEveryStreamThenTracks) {
  StreamWatch w({"us/poi", "robot/state"}, {});
  EXPECT_EQ(w.decision().mode, Mode::kRetract);
  EXPECT_EQ(w.decision().reason, "waiting for us/poi, robot/state");
  w.OnSample("robot/state", 0.1);
  EXPECT_EQ(w.decision().reason, "waiting for us/poi");
  w.OnSample("us/poi", 0.2);
  EXPECT_EQ(w.decision().mode, Mode::kTracking);
  EXPECT_TRUE(w.tracked());
}

TEST(StreamWatch, InvalidSamplesDoNotStartAStreamAndAfterTheStartAreAFault) {
  StreamWatch w({"motion/predicted", "robot/state"}, {.latch = false, .recovery_s = 0.5});
  w.OnSample("robot/state", 0.0);
  w.OnSample("motion/predicted", 0.1, false);  // a prediction made without measurements
  EXPECT_EQ(w.decision().reason, "waiting for motion/predicted");
  w.OnSample("motion/predicted", 3.6);
  EXPECT_EQ(w.decision().mode, Mode::kTracking);
  w.OnSample("motion/predicted", 5.0, false);
  EXPECT_EQ(w.decision().mode, Mode::kRetract);
  EXPECT_EQ(w.decision().trigger, "motion/predicted");
  EXPECT_NE(w.decision().reason.find("motion/predicted: samples not valid at t = 5.000 s"), std::string::npos)
      << w.decision().reason;
  w.OnSample("motion/predicted", 5.1, false);  // still invalid: the fault keeps its first time
  EXPECT_NE(w.decision().reason.find("at t = 5.000 s"), std::string::npos) << w.decision().reason;
  w.OnSample("motion/predicted", 5.2);  // valid again: tracking after the recovery time
  EXPECT_EQ(w.decision().mode, Mode::kRetract);
  w.Tick(5.71);
  EXPECT_EQ(w.decision().mode, Mode::kTracking);
}

TEST(StreamWatch, AFaultRetractsNamingTheStreamAndLatches) {
  StreamWatch w({"us/poi", "robot/state"}, {.latch = true});
  w.OnSample("us/poi", 0);
  w.OnSample("robot/state", 0);
  w.OnFault("us/poi", StreamFault::kDeadlineMissed, 1.25);
  EXPECT_EQ(w.decision().mode, Mode::kRetract);
  EXPECT_EQ(w.decision().trigger, "us/poi");
  EXPECT_NE(w.decision().reason.find("us/poi: deadline missed at t = 1.250 s"), std::string::npos);
  w.OnSample("us/poi", 1.3);  // the stream is back, but the fault is latched
  w.OnSample("robot/state", 100);
  w.Tick(100);
  EXPECT_EQ(w.decision().mode, Mode::kRetract);
}

TEST(StreamWatch, UnlatchedResumesOnceTheStreamHasBeenCleanForTheRecoveryTime) {
  StreamWatch w({"robot/state", "us/poi"}, {.latch = false, .recovery_s = 0.5});
  w.OnSample("robot/state", 0);
  w.OnSample("us/poi", 0);
  w.OnFault("robot/state", StreamFault::kLivelinessLost, 1);
  EXPECT_EQ(w.decision().mode, Mode::kRetract);
  w.OnSample("robot/state", 2);  // back, but not yet clean for 0.5 s
  EXPECT_EQ(w.decision().mode, Mode::kRetract);
  EXPECT_EQ(w.decision().trigger, "robot/state");
  EXPECT_NE(w.decision().reason.find("recovering: robot/state: writer not alive at t = 1.000 s; clean since t = 2.000 s"),
            std::string::npos);
  w.Tick(2.49);
  EXPECT_EQ(w.decision().mode, Mode::kRetract);
  w.OnFault("robot/state", StreamFault::kDeadlineMissed, 2.3);  // a new fault restarts the hold
  w.OnSample("robot/state", 2.4);
  w.Tick(2.6);
  EXPECT_EQ(w.decision().mode, Mode::kRetract);
  w.Tick(2.9);
  EXPECT_EQ(w.decision().mode, Mode::kTracking);
}

TEST(StreamWatch, ZeroRecoveryResumesWithTheFirstSample) {
  StreamWatch w({"robot/state"}, {.latch = false, .recovery_s = 0.0});
  w.OnSample("robot/state", 0);
  w.OnFault("robot/state", StreamFault::kDeadlineMissed, 1);
  EXPECT_EQ(w.decision().mode, Mode::kRetract);
  w.OnSample("robot/state", 1.01);
  EXPECT_EQ(w.decision().mode, Mode::kTracking);
}

TEST(StreamWatch, FaultsBeforeAStreamStartedAndUnwatchedTopicsAreIgnored) {
  StreamWatch w({"robot/state"}, {});
  w.OnFault("robot/state", StreamFault::kDeadlineMissed, 0.5);  // not started: still waiting
  EXPECT_EQ(w.decision().reason, "waiting for robot/state");
  w.OnSample("robot/state", 1);
  w.OnFault("ping", StreamFault::kDeadlineMissed, 2);
  EXPECT_EQ(w.decision().mode, Mode::kTracking);
}

EcgWaveEvent Wave(EcgWaveKind k, double t) { return {k, t, t + 0.1, 0, 1}; }

TEST(CardiacPhaseTracker, FollowsTheWavesThroughABeat) {
  CardiacPhaseTracker c;
  EXPECT_EQ(c.PhaseAt(0), CardiacPhase::kUnknown);
  c.OnWave(Wave(EcgWaveKind::kQrs, 0.0));
  c.OnWave(Wave(EcgWaveKind::kQrs, 1.0));  // RR known from the second beat
  EXPECT_DOUBLE_EQ(c.rr_s(), 1.0);
  EXPECT_DOUBLE_EQ(c.heart_rate_bpm(), 60.0);
  EXPECT_EQ(c.PhaseAt(1.02), CardiacPhase::kIsovolumicContraction);
  EXPECT_EQ(c.PhaseAt(1.2), CardiacPhase::kEjection);  // no T yet
  c.OnWave(Wave(EcgWaveKind::kT, 1.3));
  EXPECT_EQ(c.PhaseAt(1.35), CardiacPhase::kEjection);
  EXPECT_EQ(c.PhaseAt(1.42), CardiacPhase::kIsovolumicRelaxation);
  EXPECT_EQ(c.PhaseAt(1.6), CardiacPhase::kVentricularFilling);
  c.OnWave(Wave(EcgWaveKind::kP, 1.85));
  EXPECT_EQ(c.PhaseAt(1.9), CardiacPhase::kAtrialSystole);
}

TEST(CardiacPhaseTracker, ARevisedQrsIsForgotten) {
  CardiacPhaseTracker c;
  for (int i = 0; i < 5; ++i) c.OnWave(Wave(EcgWaveKind::kQrs, i * 1.0));
  c.OnWave(Wave(EcgWaveKind::kQrs, 4.8));  // the P wave of the beat at 5.0, taken for its QRS
  EXPECT_TRUE(c.irregular());
  EcgWaveEvent revised = Wave(EcgWaveKind::kQrs, 5.0);
  revised.revises_previous = true;
  c.OnWave(revised);
  EXPECT_FALSE(c.irregular());
  EXPECT_DOUBLE_EQ(c.rr_s(), 1.0);
  EXPECT_EQ(c.PhaseAt(5.02), CardiacPhase::kIsovolumicContraction);
  // A beat reported late and out of order changes nothing.
  c.OnWave(Wave(EcgWaveKind::kQrs, 3.5));
  EXPECT_FALSE(c.irregular());
  EXPECT_DOUBLE_EQ(c.rr_s(), 1.0);
}

TEST(CardiacPhaseTracker, APrematureBeatIsAnIrregularity) {
  CardiacPhaseTracker c;
  for (int i = 0; i < 5; ++i) c.OnWave(Wave(EcgWaveKind::kQrs, i * 1.0));
  EXPECT_FALSE(c.irregular());
  c.OnWave(Wave(EcgWaveKind::kQrs, 4.6));  // 40 % early
  EXPECT_TRUE(c.irregular());
  EXPECT_EQ(c.PhaseAt(4.7), CardiacPhase::kIrregularity);
  c.OnWave(Wave(EcgWaveKind::kQrs, 5.6));  // back to the median RR
  EXPECT_FALSE(c.irregular());
}

}  // namespace
}  // namespace beatsync::safety

namespace beatsync::safety {
namespace {

StreamWatch Tracking(double ride_through_s) {
  StreamWatch w({"motion/predicted", "surgeon/command"}, {.latch = false, .recovery_s = 1.0, .ride_through_s = ride_through_s});
  w.OnSample("motion/predicted", 0.00);
  w.OnSample("surgeon/command", 0.00);
  w.OnSample("motion/predicted", 1.00);
  w.OnSample("surgeon/command", 1.00);
  return w;
}

TEST(StreamWatch, AShortGapIsRiddenThroughAndReported) {
  StreamWatch w = Tracking(0.04);
  ASSERT_EQ(w.decision().mode, Mode::kTracking);
  w.OnFault("motion/predicted", StreamFault::kDeadlineMissed, 1.021);  // 20 ms deadline, a host freeze
  EXPECT_EQ(w.decision().mode, Mode::kTracking) << w.decision().reason;
  w.Tick(1.03);
  EXPECT_EQ(w.decision().mode, Mode::kTracking);
  w.OnSample("motion/predicted", 1.027);
  EXPECT_EQ(w.decision().mode, Mode::kTracking);
  EXPECT_EQ(w.ridden_through(), 1);
  EXPECT_NE(w.decision().reason.find("rode through a 27 ms gap in motion/predicted at t = 1.000 s"), std::string::npos)
      << w.decision().reason;
}

TEST(StreamWatch, AGapLongerThanTheRideThroughRetracts) {
  StreamWatch w = Tracking(0.04);
  w.OnFault("surgeon/command", StreamFault::kDeadlineMissed, 1.020);
  EXPECT_EQ(w.decision().mode, Mode::kTracking);
  w.OnFault("surgeon/command", StreamFault::kDeadlineMissed, 1.038);  // 38 ms silent: inside
  EXPECT_EQ(w.decision().mode, Mode::kTracking);
  w.OnFault("surgeon/command", StreamFault::kDeadlineMissed, 1.060);  // 60 ms silent
  EXPECT_EQ(w.decision().mode, Mode::kRetract);
  EXPECT_EQ(w.decision().trigger, "surgeon/command");
  EXPECT_EQ(w.ridden_through(), 0);
  // Without further deadline events, the monitor's own tick ends the ride-through too.
  StreamWatch v = Tracking(0.04);
  v.OnFault("surgeon/command", StreamFault::kDeadlineMissed, 1.020);
  v.Tick(1.035);
  EXPECT_EQ(v.decision().mode, Mode::kTracking);
  v.Tick(1.045);
  EXPECT_EQ(v.decision().mode, Mode::kRetract);
  // A writer that left is no gap to ride through.
  StreamWatch u = Tracking(0.04);
  u.OnFault("surgeon/command", StreamFault::kLivelinessLost, 1.010);
  EXPECT_EQ(u.decision().mode, Mode::kRetract);
}

TEST(StreamWatch, WithoutARideThroughTimeAMissedDeadlineRetractsAtOnce) {
  StreamWatch w = Tracking(0.0);
  w.OnFault("motion/predicted", StreamFault::kDeadlineMissed, 1.021);
  EXPECT_EQ(w.decision().mode, Mode::kRetract);
}

}  // namespace
}  // namespace beatsync::safety
