#include <gtest/gtest.h>

#include <cmath>

#include "beatsync/safety_monitor/limits.hpp"
#include "beatsync/safety_monitor/mode_arbiter.hpp"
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
  u.OnFault("surgeon/command", StreamFault::kLivelinessLost, 1.030);
  EXPECT_EQ(u.decision().mode, Mode::kRetract);
}

TEST(StreamWatch, AWriterLostWhileSamplesStillArriveIsNotAFault) {
  // The owner of robot/command died; the standby's samples go on, but the reader's count of live
  // writers fell to 0 for a moment. The samples decide.
  StreamWatch w = Tracking(0.04);
  w.OnFault("surgeon/command", StreamFault::kLivelinessLost, 1.010);
  w.OnFault("surgeon/command", StreamFault::kUnmatched, 1.011);
  EXPECT_EQ(w.decision().mode, Mode::kTracking) << w.decision().reason;
  // If they stop, the missed deadline and the line retract as for any gap.
  w.OnFault("surgeon/command", StreamFault::kDeadlineMissed, 1.02);
  w.Tick(1.05);
  EXPECT_EQ(w.decision().mode, Mode::kRetract);
  EXPECT_EQ(w.decision().trigger, "surgeon/command");
}

TEST(StreamWatch, WithoutARideThroughTimeAMissedDeadlineRetractsAtOnce) {
  StreamWatch w = Tracking(0.0);
  w.OnFault("motion/predicted", StreamFault::kDeadlineMissed, 1.021);
  EXPECT_EQ(w.decision().mode, Mode::kRetract);
}

TEST(StreamWatch, APerTopicLineRidesThroughLongerGapsWhereTheLoopHoldsWhatCoversThem) {
  StreamWatch w({"motion/predicted", "robot/state"}, {.latch = false, .recovery_s = 1.0, .ride_through_s = 0.04});
  w.SetRideThrough("motion/predicted", 0.15);
  w.OnSample("motion/predicted", 0.0);
  w.OnSample("robot/state", 0.0);
  for (double t = 0.01; t < 1.0; t += 0.01) w.OnSample("robot/state", t);
  w.OnSample("motion/predicted", 1.0);
  w.OnFault("motion/predicted", StreamFault::kDeadlineMissed, 1.02);  // silent since 1.0
  w.OnSample("robot/state", 1.1);
  w.Tick(1.14);
  EXPECT_EQ(w.decision().mode, Mode::kTracking) << "140 ms: inside the 150 ms line";
  w.OnSample("motion/predicted", 1.14);
  EXPECT_EQ(w.ridden_through(), 1);
  w.OnFault("motion/predicted", StreamFault::kDeadlineMissed, 1.16);
  w.Tick(1.30);
  EXPECT_EQ(w.decision().mode, Mode::kRetract) << "160 ms: past it";
  // robot/state keeps the 40 ms line.
  StreamWatch v({"motion/predicted", "robot/state"}, {.latch = false, .recovery_s = 1.0, .ride_through_s = 0.04});
  v.SetRideThrough("motion/predicted", 0.15);
  v.OnSample("motion/predicted", 0.0);
  v.OnSample("robot/state", 0.0);
  v.OnFault("robot/state", StreamFault::kDeadlineMissed, 0.02);
  v.OnSample("motion/predicted", 0.03);
  v.Tick(0.05);
  EXPECT_EQ(v.decision().mode, Mode::kRetract);
  EXPECT_EQ(v.decision().trigger, "robot/state");
}

// ---- Limits: each on a hand-made stream, faulting on the sample that breaks it ----------------

TEST(Limits, NonFiniteFutureStaleAndOutOfOrderSamplesAreFaultsOfTheirTopic) {
  Limits l;
  EXPECT_FALSE(l.OnSample("us/poi", "imaging", 1.0, 0.8, 1, {0.01}));
  auto v = l.OnSample("us/poi", "imaging", 1.02, 0.82, 2, {std::nan("")});
  ASSERT_TRUE(v);
  EXPECT_EQ(v->fault, LimitFault::kNotFinite);
  EXPECT_EQ(v->topic, "us/poi");
  EXPECT_NE(v->reason.find("value 0 of seq 2 from 'imaging' is nan"), std::string::npos) << v->reason;
  v = l.OnSample("us/poi", "imaging", 1.04, 1.1, 3, {0.01});  // acquired 60 ms after now
  ASSERT_TRUE(v);
  EXPECT_EQ(v->fault, LimitFault::kFutureStamp);
  v = l.OnSample("us/poi", "imaging", 2.0, 1.4, 4, {0.01});  // 600 ms old
  ASSERT_TRUE(v);
  EXPECT_EQ(v->fault, LimitFault::kStaleSample);
  EXPECT_FALSE(l.OnSample("us/poi", "imaging", 2.0, 1.9, 5, {0.01}));
  v = l.OnSample("us/poi", "imaging", 2.01, 1.95, 5, {0.01});  // the same seq again
  ASSERT_TRUE(v);
  EXPECT_EQ(v->fault, LimitFault::kOutOfOrder);
  v = l.OnSample("us/poi", "imaging", 2.02, 1.85, 6, {0.01});  // a stamp before the last
  ASSERT_TRUE(v);
  EXPECT_EQ(v->fault, LimitFault::kOutOfOrder);
  // Another writer of the topic has its own order.
  EXPECT_FALSE(l.OnSample("us/poi", "imaging-2", 2.02, 1.96, 1, {0.01}));
  // Limits at their bounds pass.
  EXPECT_FALSE(l.OnSample("robot/state", "robot", 3.0, 3.0 + 0.005, 1, {0.0}));
  EXPECT_FALSE(l.OnSample("robot/state", "robot", 3.6, 3.1, 2, {0.0}));
}

TEST(Limits, NoToolTissueCheckWhereNoPredictionCoversTheState) {
  // A silent predictor's horizon has ended: no POI to check against (the stream's line retracts).
  Limits l;
  l.SetPrediction([](double t) -> std::optional<double> { return t < 10.22 ? std::optional<double>(0.0) : std::nullopt; });
  EXPECT_TRUE(l.OnToolPosition(10.1, 10.1, 0.002)) << "covered: 2 mm past the predicted POI";
  EXPECT_FALSE(l.OnToolPosition(10.6, 10.6, 0.002)) << "beyond the horizon: not judged";
}

TEST(Limits, AWriterThatStartedAgainCountsFromZero) {
  // A restarted node's writer: its sequence starts again, its stamps go on. Not out of order.
  Limits l;
  EXPECT_FALSE(l.OnSample("robot/command", "controller-primary", 12.0, 12.0, 1199, {0.1}));
  EXPECT_FALSE(l.OnSample("robot/command", "controller-primary", 17.18, 17.18, 0, {0.1}));
  EXPECT_FALSE(l.OnSample("robot/command", "controller-primary", 17.19, 17.19, 1, {0.1}));
  // ... but an old sample again (a lower sequence with an older stamp) still is.
  auto v = l.OnSample("robot/command", "controller-primary", 17.2, 17.185, 0, {0.1});
  ASSERT_TRUE(v);
  EXPECT_EQ(v->fault, LimitFault::kOutOfOrder);
}

TEST(Limits, TheToolPastTheTissueSurfacePlusTheMargin) {
  Limits l;  // margin 1.5 mm
  l.SetPrediction([](double t) { return 0.005 * std::sin(t); });
  EXPECT_FALSE(l.OnToolPosition(1.0, 1.0, 0.005 * std::sin(1.0) + 0.0014));
  auto v = l.OnToolPosition(1.01, 1.01, 0.005 * std::sin(1.01) + 0.0016);
  ASSERT_TRUE(v);
  EXPECT_EQ(v->fault, LimitFault::kToolTissue);
  EXPECT_NE(v->reason.find("1.60 mm past the predicted POI (margin 1.50 mm)"), std::string::npos) << v->reason;
  EXPECT_TRUE(ModeArbiter::IsEstop(*v));
}

TEST(Limits, TheTrackingErrorBoundAppliesWhileTrackingAfterTheApproach) {
  Limits l;  // 10 mm, after 5 s of tracking
  l.SetPrediction([](double) { return 0.0; });
  l.SetSurgeonOffset(-0.002);
  EXPECT_FALSE(l.OnToolPosition(1.0, 1.0, -0.02));  // not tracking: no bound
  l.SetTracking(true, 1.0);
  EXPECT_FALSE(l.OnToolPosition(5.9, 5.9, -0.02)) << "the approach";
  EXPECT_FALSE(l.OnToolPosition(6.1, 6.1, -0.0119));
  auto v = l.OnToolPosition(6.2, 6.2, -0.0121);
  ASSERT_TRUE(v);
  EXPECT_EQ(v->fault, LimitFault::kTrackingError);
  EXPECT_FALSE(ModeArbiter::IsEstop(*v));
  l.SetTracking(false, 6.3);  // FEEDBACK_ONLY or RETRACT: no bound
  EXPECT_FALSE(l.OnToolPosition(6.3, 6.3, -0.03));
}

TEST(Limits, TheCommandsMagnitudeAndSlew) {
  {
    Limits l;  // 3.05 A; slew off
    EXPECT_FALSE(l.OnCommand("controller", 1.0, 1.00, 3.0));
    EXPECT_FALSE(l.OnCommand("controller", 1.01, 1.01, -3.0)) << "a full swing in a period";
    auto v = l.OnCommand("controller", 1.02, 1.02, -3.1);
    ASSERT_TRUE(v);
    EXPECT_EQ(v->fault, LimitFault::kCommandMagnitude);
    EXPECT_EQ(v->topic, "robot/command");
    EXPECT_NE(v->reason.find("-3.100 A from 'controller' (limit 3.050 A)"), std::string::npos) << v->reason;
  }
  LimitsConfig c;
  c.max_slew_a_per_s = 200;  // a smooth law's bound
  Limits l(c);
  EXPECT_FALSE(l.OnCommand("controller", 1.0, 1.00, 0.0));
  EXPECT_FALSE(l.OnCommand("controller", 1.01, 1.01, 1.9)) << "190 A/s";
  auto v = l.OnCommand("controller", 1.02, 1.02, -0.2);  // 2.1 A in 10 ms
  ASSERT_TRUE(v);
  EXPECT_EQ(v->fault, LimitFault::kCommandSlew);
  // Two commands 1 ms apart (bunched after a host stall) are one control step: 1.5 A over 10 ms.
  EXPECT_FALSE(l.OnCommand("controller", 1.021, 1.021, 1.3));
  // Each writer's slew is its own: the standby's first command is no jump.
  EXPECT_FALSE(l.OnCommand("controller-backup", 1.022, 1.022, -2.0));
}

TEST(ModeArbiter, EstopLatchesRetractRecoversAndIrregularityIsFeedbackOnly) {
  ModeArbiter a({"robot/state"}, {.latch = false, .recovery_s = 0.5}, {}, {}, /*resume_beats=*/0);
  a.streams().OnSample("robot/state", 0.0);
  EXPECT_EQ(a.Decide(0.0).mode, Mode::kTracking);
  // A limit fault: RETRACT at once, TRACKING again after the recovery time.
  a.OnViolation({LimitFault::kCommandSlew, "robot/command", "robot/command: command slew: ...", 1.0});
  EXPECT_EQ(a.decision().mode, Mode::kRetract);
  EXPECT_EQ(a.decision().trigger, "robot/command");
  a.streams().OnSample("robot/state", 1.4);
  EXPECT_EQ(a.Decide(1.4).mode, Mode::kRetract);
  a.streams().OnSample("robot/state", 1.51);
  EXPECT_EQ(a.Decide(1.51).mode, Mode::kTracking);
  // Irregularity: FEEDBACK_ONLY.
  double r = 2.0;
  auto qrs = [&](double t, double match = 0.95) {
    EcgWaveEvent w;
    w.wave_time_s = t;
    w.detected_s = t + 0.09;
    w.template_match = match;
    a.cardiac().OnWave(w);
  };
  for (int i = 0; i < 10; ++i, r += 0.8) qrs(r);
  a.streams().OnSample("robot/state", r);
  EXPECT_EQ(a.Decide(r).mode, Mode::kTracking);
  qrs(r - 0.8 + 0.4, 0.2);
  EXPECT_EQ(a.Decide(r).mode, Mode::kFeedbackOnly);
  EXPECT_NE(a.decision().reason.find("irregularity: premature beat"), std::string::npos) << a.decision().reason;
  // A stream fault during FEEDBACK_ONLY retracts (the more severe).
  a.streams().OnFault("robot/state", StreamFault::kLivelinessLost, r + 0.1);
  EXPECT_EQ(a.Decide(r + 0.1).mode, Mode::kRetract);
  // The tool past the tissue: ESTOP, and it stays.
  a.OnViolation({LimitFault::kToolTissue, "robot/state", "tool past the tissue surface: ...", r + 0.2});
  EXPECT_EQ(a.decision().mode, Mode::kEstop);
  a.streams().OnSample("robot/state", r + 10);
  EXPECT_EQ(a.Decide(r + 100).mode, Mode::kEstop);
  EXPECT_EQ(a.violations(), 2);
}

TEST(ModeArbiter, AfterARetractionTrackingWaitsForBeatsWithEveryInputHealthy) {
  ModeArbiter a({"robot/state"}, {.latch = false, .recovery_s = 0.5}, {}, {}, /*resume_beats=*/2);
  auto qrs = [&](double t) {
    EcgWaveEvent w;
    w.wave_time_s = t;
    w.detected_s = t + 0.09;
    a.cardiac().OnWave(w);
  };
  a.streams().OnSample("robot/state", 0.0);
  EXPECT_EQ(a.Decide(0.0).mode, Mode::kTracking) << "the first start needs no beats";
  for (int i = 0; i < 10; ++i) qrs(0.8 * i);
  a.streams().OnFault("robot/state", StreamFault::kLivelinessLost, 8.0);
  EXPECT_EQ(a.Decide(8.0).mode, Mode::kRetract);
  a.streams().OnSample("robot/state", 8.1);
  qrs(8.0);  // a beat before the streams are clean again does not count
  a.streams().OnSample("robot/state", 8.7);
  EXPECT_EQ(a.Decide(8.7).mode, Mode::kRetract);
  EXPECT_NE(a.decision().reason.find("recovering: every input healthy; 0 of 2 beats"), std::string::npos)
      << a.decision().reason;
  qrs(8.8);
  EXPECT_EQ(a.Decide(8.9).mode, Mode::kRetract);
  qrs(9.6);
  EXPECT_EQ(a.Decide(9.7).mode, Mode::kTracking) << a.decision().reason;
}

}  // namespace
}  // namespace beatsync::safety
