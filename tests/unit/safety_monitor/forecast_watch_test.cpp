#include "beatsync/safety_monitor/forecast_watch.hpp"

#include <gtest/gtest.h>

#include "beatsync/safety_monitor/mode_arbiter.hpp"

namespace beatsync::safety {
namespace {

// A forecast made at t0: the POI rising 1 mm per 10 ms control period.
control::PredictionHorizon Rising(double from_m = 0.0) {
  control::PredictionHorizon h;
  h.dt_s = 0.01;
  for (int j = 0; j < 21; ++j) h.values.push_back(from_m + 0.001 * j);
  return h;
}

TEST(ForecastWatch, AMeasurementFarFromTheForecastForItsAcquisitionBreaksItOnlyWhileArmed) {
  ForecastWatch w;  // 3 mm
  w.OnForecast(1.0, Rising());
  // Acquired 5 ms after the forecast's t0: forecast 0.5 mm; measured 3.4 mm is 2.9 mm above.
  w.SetArmed(true);
  w.OnMeasurement(1.005, 0.0034, 1.12);
  EXPECT_FALSE(w.broken());
  EXPECT_NEAR(*w.last_error_m(), 0.0029, 1e-12);
  // Disarmed (the loop is not following the forecast), a larger error breaks nothing.
  w.SetArmed(false);
  w.OnMeasurement(1.006, 0.0100, 1.13);
  EXPECT_FALSE(w.broken());
  w.SetArmed(true);
  // 3.6 mm below: broken, and the reason names the measurement, the error and the limit.
  w.OnMeasurement(1.007, 0.0007 - 0.0036, 1.14);
  EXPECT_TRUE(w.broken());
  EXPECT_EQ(w.reason(), "us/poi acquired at t = 1.007 s 3.60 mm below its forecast (limit 3.00 mm)");
  EXPECT_DOUBLE_EQ(w.broken_since_s(), 1.14);
  EXPECT_EQ(w.breaks(), 1);
}

TEST(ForecastWatch, TheNewestForecastIsReadWithinItsHorizonOnlyWhateverItsAge) {
  ForecastWatch w;
  EXPECT_FALSE(w.has_forecast());
  EXPECT_FALSE(w.NewestAt(1.0).has_value());
  w.OnForecast(1.0, Rising());
  w.OnForecast(1.01, Rising(0.002));
  EXPECT_TRUE(w.has_forecast());
  // The newest (made at 1.01 s), not the one whose t0 precedes the time asked for.
  EXPECT_NEAR(*w.NewestAt(1.0), 0.002, 1e-12);
  EXPECT_NEAR(*w.NewestAt(1.105), 0.0115, 1e-12);  // older than max_forecast_age_s: still read
  EXPECT_NEAR(*w.NewestAt(1.21), 0.022, 1e-12);    // its last sample
  EXPECT_FALSE(w.NewestAt(1.22).has_value());      // past its horizon
}

TEST(ForecastWatch, EachMeasurementIsJudgedAgainstTheForecastMadeByItsAcquisition) {
  ForecastWatch w;
  w.SetArmed(true);
  w.OnForecast(0.00, Rising(0.0));
  w.OnForecast(0.02, Rising(0.010));  // a newer forecast, 10 mm higher
  // Acquired at 15 ms: the loop then followed the first forecast (1.5 mm), whatever came later.
  w.OnMeasurement(0.015, 0.0015, 0.2);
  EXPECT_FALSE(w.broken());
  EXPECT_NEAR(*w.last_error_m(), 0.0, 1e-12);
  // Acquired at 25 ms: against the second (10.5 mm).
  w.OnMeasurement(0.025, 0.0015, 0.2);
  EXPECT_TRUE(w.broken());
  EXPECT_NEAR(*w.last_error_m(), -0.009, 1e-12);
}

TEST(ForecastWatch, NoForecastRecentEnoughOrCoveringTheAcquisitionJudgesNothing) {
  ForecastWatch w({.max_forecast_age_s = 0.05});
  w.SetArmed(true);
  w.OnMeasurement(0.5, 1.0, 0.6);  // no forecast at all
  EXPECT_FALSE(w.last_error_m());
  w.OnForecast(1.0, Rising());
  w.OnMeasurement(0.99, 1.0, 1.1);  // acquired before the only forecast
  w.OnMeasurement(1.06, 1.0, 1.2);  // 60 ms after it: the predictor was silent
  EXPECT_FALSE(w.last_error_m());
  EXPECT_FALSE(w.broken());
  // Off (max_error_m 0): nothing is judged.
  ForecastWatch off({.max_error_m = 0.0});
  off.SetArmed(true);
  off.OnForecast(1.0, Rising());
  off.OnMeasurement(1.0, 1.0, 1.1);
  EXPECT_FALSE(off.broken());
}

TEST(ForecastWatch, TheForecastIsRightAgainAfterRecoverSOfSmallErrors) {
  ForecastWatch w({.max_error_m = 0.003, .recover_error_m = 0.0015, .recover_s = 2.0});
  w.SetArmed(true);
  auto measure = [&](double t, double error_m) {
    w.OnForecast(t, Rising());
    w.OnMeasurement(t, error_m, t + 0.1);
  };
  measure(1.0, 0.004);
  ASSERT_TRUE(w.broken());
  w.SetArmed(false);  // FEEDBACK_ONLY now: the errors still count toward recovery
  double t = 1.0;
  for (; t < 2.5; t += 0.03) measure(t, 0.001);
  measure(t, 0.002);  // one error above recover_error_m starts the count again
  EXPECT_TRUE(w.broken());
  const double again = t + 0.03;
  for (t = again; t < again + 1.99; t += 0.03) measure(t, -0.001);
  EXPECT_TRUE(w.broken());
  measure(again + 2.001, -0.001);
  EXPECT_FALSE(w.broken());
  EXPECT_TRUE(w.reason().empty());
}

TEST(ModeArbiter, TheMotionOffItsForecastIsFeedbackOnlyWhileTracking) {
  ModeArbiter a({"robot/state"}, {.latch = false, .recovery_s = 0.5}, {}, {}, /*resume_beats=*/0, {});
  a.forecast().OnForecast(0.0, Rising());
  a.forecast().OnMeasurement(0.0, 0.01, 0.0);  // before tracking: not armed
  EXPECT_FALSE(a.forecast().broken());
  a.streams().OnSample("robot/state", 0.1);
  EXPECT_EQ(a.Decide(0.1).mode, Mode::kTracking);
  a.forecast().OnForecast(0.1, Rising());
  a.forecast().OnMeasurement(0.1, 0.005, 0.2);
  EXPECT_EQ(a.Decide(0.2).mode, Mode::kFeedbackOnly);
  EXPECT_EQ(a.decision().trigger, "us/poi");
  EXPECT_EQ(a.decision().reason,
            "motion off its forecast: us/poi acquired at t = 0.100 s 5.00 mm above its forecast (limit 3.00 mm)");
  // A stream fault is the more severe.
  a.streams().OnFault("robot/state", StreamFault::kLivelinessLost, 0.3);
  EXPECT_EQ(a.Decide(0.3).mode, Mode::kRetract);
}

}  // namespace
}  // namespace beatsync::safety
