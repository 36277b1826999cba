#include "beatsync/motion_predictor/periodic_predictors.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace beatsync::motion {
namespace {

double Heart(double t, double period) { return 3 * std::sin(2 * std::numbers::pi * t / period) + std::sin(4 * std::numbers::pi * t / period); }

TEST(PreviousMotion, RepeatsThePredeterminedCycle) {
  PreviousMotionPredictor pm(0.95);
  for (int k = 0; k <= 300; ++k) pm.Observe(k * 0.01, Heart(k * 0.01, 0.95));
  ASSERT_TRUE(pm.ready());
  // 0.17 s ahead of the newest sample (3.0 s): the value one period earlier.
  EXPECT_NEAR(*pm.Predict(3.17), Heart(3.17 - 0.95, 0.95), 0.02);
  EXPECT_NEAR(*pm.Predict(3.17), Heart(3.17, 0.95), 0.02);
  // 1.2 s ahead needs two cycles back.
  EXPECT_NEAR(*pm.Predict(4.2), Heart(4.2 - 1.9, 0.95), 0.02);
}

TEST(PreviousMotion, CannotFollowARateChange) {
  // The heart speeds up but the cycle length is predetermined: the prediction is off.
  PreviousMotionPredictor pm(0.95);
  for (int k = 0; k <= 300; ++k) pm.Observe(k * 0.01, Heart(k * 0.01, 0.91));
  EXPECT_GT(std::fabs(*pm.Predict(3.1) - Heart(3.1, 0.91)), 0.3);
}

TEST(PreviousCycle, CorrectionFunctionIsEq2) {
  EXPECT_DOUBLE_EQ(PreviousCyclePredictor::Correction(0, 50, 6), 1.0);
  EXPECT_DOUBLE_EQ(PreviousCyclePredictor::Correction(25, 50, 6), 1.0 - std::pow(0.5, 6));
  EXPECT_DOUBLE_EQ(PreviousCyclePredictor::Correction(50, 50, 6), 0.0);
  EXPECT_DOUBLE_EQ(PreviousCyclePredictor::Correction(80, 50, 6), 0.0);
}

TEST(PreviousCycle, Eq3AddsTheOffsetAndDecaysIt) {
  // From t = 1.75 s the motion is shifted up by 2, so at the newest sample (k = 2.0 s) the
  // offset to the previous cycle (1.5 s) is y_err = 2 (eq. 1). At m = 0 the estimate is the
  // current value exactly; at m = 25 it is the previous cycle plus f(25) * 2; at m >= T the
  // previous cycle alone (eq. 2-3).
  PreviousCycleOptions o;
  o.period_s = 0.5;
  o.order = 6;
  o.horizon_steps = 50;
  PreviousCyclePredictor pc(o);
  const double dt = 0.0005;
  for (int k = 0; k <= 4000; ++k) {
    const double t = k * dt;
    pc.Observe(t, Heart(t, 0.5) + (t >= 1.75 ? 2.0 : 0.0));
  }
  const double k_t = 4000 * dt;
  EXPECT_NEAR(*pc.Predict(k_t, dt), Heart(k_t, 0.5) + 2.0, 1e-6);
  const double m25 = k_t + 25 * dt;
  EXPECT_NEAR(*pc.Predict(m25, dt), Heart(m25 - 0.5, 0.5) + (1 - std::pow(0.5, 6)) * 2.0, 1e-9);
  const double m60 = k_t + 60 * dt;
  EXPECT_NEAR(*pc.Predict(m60, dt), Heart(m60 - 0.5, 0.5), 1e-9);
}

TEST(EcgPeriod, AveragesPqrsTAndHandlesAMissedWave) {
  EcgPeriodOptions o;
  EcgPeriodEstimator e(o, 0.5);
  auto wave = [&](EcgWaveKind k, double t) { e.AddWave({k, t, t + 0.1, 0, 1}); };
  for (int b = 0; b < 4; ++b) {
    wave(EcgWaveKind::kP, b * 0.6 - 0.15);
    wave(EcgWaveKind::kQrs, b * 0.6);
    wave(EcgWaveKind::kT, b * 0.6 + 0.25);
  }
  EXPECT_NEAR(e.period(), 0.6, 1e-12);
  // A T wave is missed: its next interval spans two beats and counts as 2 x the period.
  wave(EcgWaveKind::kP, 4 * 0.6 - 0.15);
  wave(EcgWaveKind::kQrs, 4 * 0.6);
  wave(EcgWaveKind::kP, 5 * 0.6 - 0.15);
  wave(EcgWaveKind::kQrs, 5 * 0.6);
  wave(EcgWaveKind::kT, 5 * 0.6 + 0.25);
  EXPECT_NEAR(e.period(), 0.6, 1e-9);
  // The RR lengthens: the average of the three follows.
  wave(EcgWaveKind::kQrs, 5 * 0.6 + 0.9);
  EXPECT_NEAR(e.period(), (0.6 + 0.9 + 0.6) / 3.0, 1e-9);
}

TEST(EcgPeriod, ARevisedQrsIsForgotten) {
  EcgPeriodOptions o;
  EcgPeriodEstimator e(o, 0.5);
  for (int b = 0; b < 3; ++b) e.AddWave({EcgWaveKind::kQrs, b * 0.8, b * 0.8 + 0.1, 0, 1});
  EXPECT_NEAR(e.period(), 0.8, 1e-12);
  // The next "QRS" at 2.19 was the P wave of the beat at 2.4, which revises it.
  e.AddWave({EcgWaveKind::kQrs, 2.19, 2.29, 0, 1});
  EXPECT_NEAR(e.period(), 0.59, 1e-9);
  EcgWaveEvent revised{EcgWaveKind::kQrs, 2.4, 2.5, 0, 1};
  revised.revises_previous = true;
  e.AddWave(revised);
  EXPECT_NEAR(e.period(), 0.8, 1e-9);
  e.AddWave({EcgWaveKind::kQrs, 3.3, 3.4, 0, 1});
  EXPECT_NEAR(e.period(), 0.9, 1e-9);
  // A beat reported late and out of order changes nothing.
  e.AddWave({EcgWaveKind::kQrs, 2.9, 3.5, 0, 1});
  EXPECT_NEAR(e.period(), 0.9, 1e-9);
  e.AddWave({EcgWaveKind::kQrs, 4.2, 4.3, 0, 1});
  EXPECT_NEAR(e.period(), 0.9, 1e-9);
}

TEST(EcgPeriod, StaysWithinBounds) {
  EcgPeriodOptions o;
  o.min_period_s = 0.4;
  o.max_period_s = 1.0;
  EcgPeriodEstimator e(o, 0.5);
  e.AddWave({EcgWaveKind::kQrs, 0.0, 0.1, 0, 1});
  e.AddWave({EcgWaveKind::kQrs, 0.25, 0.35, 0, 1});  // too short: ignored
  EXPECT_DOUBLE_EQ(e.period(), 0.5);
}

TEST(Approach2, PoiIsRobotMinusDistance) {
  DelayedPoiReconstructor r;
  for (int k = 0; k <= 100; ++k) r.AddRobotPosition(k * 0.01, 10.0 + k * 0.01);
  EXPECT_NEAR(*r.PoiAt(0.505, 3.0), 10.505 - 3.0, 1e-12);
  EXPECT_FALSE(r.PoiAt(2.0, 3.0).has_value());  // no robot position there yet
}

}  // namespace
}  // namespace beatsync::motion
