#include "beatsync/motion_predictor/beat_template.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <numbers>

#include "beatsync/motion_predictor/pipeline.hpp"

namespace beatsync::motion {
namespace {

// A beat of a fixed shape after each R wave (systole fixed, diastole stretching), sampled at
// 34 Hz with a 111 ms delay, and the R waves reported 80 ms after they happen.
struct Beats {
  std::vector<double> r;
  double Motion(double t) const {
    auto it = std::upper_bound(r.begin(), r.end(), t);
    if (it == r.begin() || it == r.end()) return 0;
    const double tau = t - *(it - 1), rr = *it - *(it - 1);
    const double stroke = tau < 0.45 ? std::sin(std::numbers::pi * tau / 0.45) : 0.0;
    const double kick = 0.3 * std::exp(-std::pow((rr - tau - 0.1) / 0.04, 2));
    return 5.0 * stroke + kick;
  }
};

// Drives the estimator from t = 0 to `until` in 10 ms ticks: 34 Hz frames 111 ms late, the
// first `waves` R waves of `b` reported 80 ms after them; `on_tick(t)` after each Advance.
void Drive(BeatTemplateEstimator& e, const Beats& b, double until, std::size_t waves, double baseline_slope,
           const std::function<void(double)>& on_tick) {
  const double dt = 0.01, frame = 1.0 / 34, delay = 0.111;
  std::size_t next_r = 0;
  double next_frame = 0;
  for (double t = 0; t < until; t += dt) {
    while (next_frame + delay <= t) {
      e.AddMeasurement({next_frame, b.Motion(next_frame) + baseline_slope * next_frame, true});
      next_frame += frame;
    }
    while (next_r < std::min(waves, b.r.size()) && b.r[next_r] + 0.08 <= t) {
      e.AddWave({EcgWaveKind::kQrs, b.r[next_r], b.r[next_r] + 0.08, 0, 1});
      ++next_r;
    }
    e.Advance(t, dt);
    on_tick(t);
  }
}

void RunBeats(BeatTemplateEstimator& e, const Beats& b, double until, double baseline_slope,
         std::vector<double>* errors, double score_from) {
  Drive(e, b, until, b.r.size(), baseline_slope, [&](double t) {
    if (t >= score_from && e.ready()) errors->push_back(e.EstimateAt(t) - (b.Motion(t) + baseline_slope * t));
  });
}

TEST(BeatTemplate, LearnsThePeriodicMotionAndPredictsThroughTheDelay) {
  Beats b;
  for (int k = 0; k < 40; ++k) b.r.push_back(0.3 + k * 0.9 + 0.03 * std::sin(k * 1.3));  // RR varies +-3 %
  BeatTemplateEstimator e(BeatTemplateConfig{});
  std::vector<double> err;
  RunBeats(e, b, 30, 0.0, &err, 10);
  ASSERT_GT(err.size(), 1000u);
  double sq = 0;
  for (double x : err) sq += x * x;
  // Holding the newest measurement (no prediction) is off by the motion over the delay.
  double hold_sq = 0;
  int n = 0;
  for (double t = 10; t < 30; t += 0.01, ++n) {
    const double newest = std::floor((t - 0.111) * 34) / 34;
    hold_sq += std::pow(b.Motion(newest) - b.Motion(t), 2);
  }
  const double rms = std::sqrt(sq / err.size()), hold = std::sqrt(hold_sq / n);
  EXPECT_LT(rms, 0.3) << "RMS of the estimate now, through a 111 ms delay";
  EXPECT_LT(rms, 0.2 * hold) << "hold-last RMS " << hold;
  EXPECT_TRUE(e.TemplateReady());
  EXPECT_NEAR(e.predicted_rr(), 0.9, 0.05);
}

// The template learned from 20 Hz frames of a strictly periodic beat (the same 18 phases every
// beat), against the true heartbeat part (the motion minus its mean over the beat).
double TemplateErrorAt20Hz(int local_degree, double kernel_spacings) {
  Beats b;
  for (int k = 0; k < 30; ++k) b.r.push_back(0.3 + k * 0.9);
  BeatTemplateConfig config;
  config.local_degree = local_degree;
  config.kernel_spacings = kernel_spacings;
  BeatTemplateEstimator e(config);
  for (double t = 0; t < 25; t += 0.05) e.AddMeasurement({t, b.Motion(t), true});
  for (double r : b.r)
    if (r < 25) e.AddWave({EcgWaveKind::kQrs, r, r + 0.08, 0, 1});
  double mean = 0;
  const double r0 = b.r[20];
  for (int i = 0; i < 900; ++i) mean += b.Motion(r0 + i * 0.001) / 900;
  double sq = 0;
  int n = 0;
  for (int i = 0; i < 900; ++i, ++n) {
    const double t = r0 + i * 0.001;
    const auto v = e.TemplateAt(t);
    EXPECT_TRUE(v.has_value()) << "no template at " << t;
    sq += std::pow(v.value_or(0.0) - (b.Motion(t) - mean), 2);
  }
  return std::sqrt(sq / n);
}

TEST(BeatTemplate, ALocalQuadraticTemplateFollowsASteepStrokeAt20Hz) {
  const double quadratic = TemplateErrorAt20Hz(2, 1.5), mean = TemplateErrorAt20Hz(0, 0.5);
  EXPECT_LT(quadratic, 0.05) << "RMS, mm, of a 5 mm stroke";
  EXPECT_GT(mean, 2 * quadratic) << "a kernel mean flattens the stroke between the frames";
}

// Feeds e a sonomicrometer's samples of motion(t) (257 Hz, 4 ms late) and the R waves r,
// each reported r_latency after it, on a clock of step dt up to `until`; on_tick(t) runs after
// each Advance.
template <typename Motion, typename OnTick>
void RunSonomicrometer(BeatTemplateEstimator& e, const Motion& motion, const std::vector<double>& r, double r_latency,
                       double dt, double until, const OnTick& on_tick) {
  const double frame = 1.0 / 257, delay = 0.004;
  std::size_t next_r = 0;
  double next_frame = 0;
  for (double t = 0; t < until; t += dt) {
    while (next_frame + delay <= t) {
      e.AddMeasurement({next_frame, motion(next_frame), true});
      next_frame += frame;
    }
    while (next_r < r.size() && r[next_r] + r_latency <= t) {
      e.AddWave({EcgWaveKind::kQrs, r[next_r], r[next_r] + r_latency, 0, 1});
      ++next_r;
    }
    e.Advance(t, dt);
    on_tick(t);
  }
}

// A sonomicrometer's samples (257 Hz, 4 ms late) of beats whose stroke amplitude changes from
// beat to beat by up to 10 %: within a beat the deviation from the template persists. Returns
// the RMS, from 10 s on, of the error of the estimate 12.5 ms ahead, low-passed at 10 Hz (the
// part a tracking loop follows).
double LowPassedErrorAt257Hz(double residual_hold_s) {
  Beats b;
  for (int k = 0; k < 50; ++k) b.r.push_back(0.3 + k * 0.5);
  auto motion = [&](double t) {
    auto it = std::upper_bound(b.r.begin(), b.r.end(), t);
    const double gain = it == b.r.begin() ? 1.0 : 1.0 + 0.1 * std::sin(2.1 * static_cast<double>(it - b.r.begin()));
    return gain * b.Motion(t);
  };
  BeatTemplateConfig config;
  config.residual_hold_s = residual_hold_s;
  config.score_lead_s = 0.004;
  BeatTemplateEstimator e(config);
  const double dt = 0.0005, lead = 0.0125;
  double lp = 0, sq = 0;
  int n = 0;
  RunSonomicrometer(e, motion, b.r, 0.05, dt, 24, [&](double t) {
    if (!e.ready()) return;
    lp += (1.0 - std::exp(-2.0 * std::numbers::pi * 10.0 * dt)) * (e.EstimateAt(t + lead) - motion(t + lead) - lp);
    if (t >= 10) {
      sq += lp * lp;
      ++n;
    }
  });
  return std::sqrt(sq / n);
}

TEST(BeatTemplate, HoldsThisBeatsDeviationWhereTheSamplesAreFresh) {
  const double held = LowPassedErrorAt257Hz(0.3), decaying = LowPassedErrorAt257Hz(0.0);
  EXPECT_LT(held, 0.8 * decaying) << "RMS, mm, of the 10 Hz part of the error 12.5 ms ahead";
}

TEST(BeatTemplate, TheHeldResidualDoesNotWinThroughAnUltrasoundDelay) {
  // 34 Hz frames 111 ms late: this beat's deviation has changed by the time it is used.
  Beats b;
  for (int k = 0; k < 40; ++k) b.r.push_back(0.3 + k * 0.9 + 0.03 * std::sin(k * 1.3));
  double rms[2];
  for (int i = 0; i < 2; ++i) {
    BeatTemplateConfig config;
    config.residual_hold_s = i == 0 ? 0.3 : 0.0;
    BeatTemplateEstimator e(config);
    std::vector<double> err;
    RunBeats(e, b, 30, 0.0, &err, 10);
    double sq = 0;
    for (double x : err) sq += x * x;
    rms[i] = std::sqrt(sq / err.size());
  }
  EXPECT_LT(rms[0], 1.05 * rms[1]) << "with the held variants " << rms[0] << " mm, without " << rms[1];
}

// Beats whose stroke lasts longer when the beat's own RR is longer (as the simulated heart's
// systole and relaxation do), RR varying by up to 8 %, sampled at 257 Hz 4 ms late. The R waves
// are reported 80 ms late.
struct StretchedBeats {
  std::vector<double> r;
  double Motion(double t) const {
    auto it = std::upper_bound(r.begin(), r.end(), t);
    if (it == r.begin() || it == r.end()) return 0;
    const double tau = t - *(it - 1), rr = *it - *(it - 1);
    const double stroke_s = 0.3 * rr / 0.6;
    return tau < stroke_s ? 5.0 * std::sin(std::numbers::pi * tau / stroke_s) : 0.0;
  }
};

StretchedBeats MakeStretchedBeats() {
  StretchedBeats b;
  double t = 0.3;
  for (int k = 0; k < 80; ++k, t += 0.6 * (1.0 + 0.08 * std::sin(2.3 * k))) b.r.push_back(t);
  return b;
}

BeatTemplateConfig StretchConfig(bool rr_slope, bool rr_infer) {
  BeatTemplateConfig config;
  config.rr_slope_prior_s = rr_slope ? 0.01 : 0.0;
  config.rr_infer_sd_s = rr_infer ? 0.001 : 0.0;
  config.score_lead_s = 0.004;
  return config;
}

// RMS of the estimate 25 ms ahead (a controller's horizon) from 15 s on.
double StretchedBeatsError(bool rr_slope, bool rr_infer) {
  const StretchedBeats b = MakeStretchedBeats();
  BeatTemplateEstimator e(StretchConfig(rr_slope, rr_infer));
  double sq = 0;
  int n = 0;
  RunSonomicrometer(e, [&](double t) { return b.Motion(t); }, b.r, 0.08, 0.001, 40, [&](double t) {
    if (t < 15 || !e.ready()) return;
    sq += std::pow(e.EstimateAt(t + 0.025) - b.Motion(t + 0.025), 2);
    ++n;
  });
  return std::sqrt(sq / n);
}

TEST(BeatTemplate, LearnsHowTheStrokeDependsOnTheBeatsRr) {
  // A completed beat 8 % longer than the mean: the template with its RR term follows its
  // stretched stroke; without, it is the average stroke.
  const StretchedBeats b = MakeStretchedBeats();
  double rms[2];
  for (int i = 0; i < 2; ++i) {
    BeatTemplateEstimator e(StretchConfig(i == 0, false));
    for (double t = 0; t < 30; t += 1.0 / 257) e.AddMeasurement({t, b.Motion(t), true});
    std::size_t k = 0;
    for (; k < b.r.size() && b.r[k] < 30; ++k) e.AddWave({EcgWaveKind::kQrs, b.r[k], b.r[k] + 0.08, 0, 1});
    // The longest completed beat well inside the learned span.
    // The longest completed beat among the last R waves kept (16).
    std::size_t longest = k - 12;
    for (std::size_t j = k - 12; j + 2 < k; ++j)
      if (b.r[j + 1] - b.r[j] > b.r[longest + 1] - b.r[longest]) longest = j;
    ASSERT_GT(b.r[longest + 1] - b.r[longest], 0.63);
    double sq = 0, mean = 0;
    const int steps = 200;
    const double r0 = b.r[longest], rr = b.r[longest + 1] - r0;
    for (int j = 0; j < steps; ++j) mean += b.Motion(r0 + rr * j / steps) / steps;
    for (int j = 0; j < steps; ++j) {
      const double t = r0 + rr * j / steps;
      sq += std::pow(e.TemplateAt(t).value_or(1e3) - (b.Motion(t) - mean), 2);
    }
    rms[i] = std::sqrt(sq / steps);
  }
  EXPECT_LT(rms[0], 0.5 * rms[1]) << "template RMS with the RR term " << rms[0] << " mm, without " << rms[1];
}

TEST(BeatTemplate, InfersTheOpenBeatsRrFromItsSamples) {
  // The beat's own RR is known only when its next R wave is detected, after the stroke; its
  // samples so far show whether the stroke runs long or short.
  const double with = StretchedBeatsError(true, true), without = StretchedBeatsError(true, false);
  EXPECT_LT(with, 0.8 * without) << "RMS 25 ms ahead, mm";
}

TEST(BeatTemplate, FollowsADriftingBaseline) {
  Beats b;
  for (int k = 0; k < 40; ++k) b.r.push_back(0.3 + k * 0.9);
  BeatTemplateEstimator e(BeatTemplateConfig{});
  std::vector<double> err;
  RunBeats(e, b, 30, 0.5, &err, 10);  // 0.5 mm/s drift
  double sq = 0;
  for (double x : err) sq += x * x;
  EXPECT_LT(std::sqrt(sq / err.size()), 0.25);
}

TEST(BeatTemplate, HandsOverToTheFallbackWhenTheEcgStops) {
  Beats b;
  for (int k = 0; k < 12; ++k) b.r.push_back(0.3 + k * 0.9);  // the ECG ends after 10 s
  for (int k = 12; k < 40; ++k) b.r.push_back(0.3 + k * 0.9);
  PipelineConfig fb;
  fb.upsampling = Upsampling::kEkf;
  fb.prediction = Prediction::kEkf;
  fb.sensor_period_s = 1.0 / 34;
  fb.initial_period_s = 0.9;
  BeatTemplateEstimator e(BeatTemplateConfig{}, std::make_unique<PipelineEstimator>(fb));
  bool was_ready = false;
  Drive(e, b, 16, 12, 0.0, [&](double t) {
    if (t > 9 && t < 10.5) was_ready = was_ready || e.TemplateReady();
  });
  EXPECT_TRUE(was_ready);
  EXPECT_FALSE(e.TemplateReady()) << "no R wave for 6 s: the template must not answer";
  EXPECT_TRUE(e.ready()) << "the fallback answers instead";
}

// An R wave that was due and has not been detected is late: the estimator cannot know when it
// comes, only that it cannot lie earlier than now minus the detection latency (80 ms here), or
// it would have been reported. The open beat is stretched to that bound (its diastole longer,
// as in the heart), sliding with now, instead of forecasting a systole from the predicted RR.
TEST(BeatTemplate, AnOverdueRWaveStretchesTheBeatInsteadOfForecastingItsSystole) {
  using Forecast = BeatTemplateConfig::OverdueForecast;
  struct Case {
    int latency_beats;
    Forecast forecast;
    const char* what;
  };
  for (const Case c : {Case{64, Forecast::kLower, "the lower of the bound's and the on-time forecast"},
                       Case{64, Forecast::kLatest, "R waves placed no earlier than the latency allows"},
                       Case{0, Forecast::kLatest, "at the predicted RR"}}) {
    SCOPED_TRACE(c.what);
    Beats b;
    for (int k = 0; k < 20; ++k) b.r.push_back(0.3 + k * 0.9);
    const double last = b.r.back();
    b.r.push_back(last + 1.3);  // the next beat 0.4 s late; not detected in this test
    BeatTemplateConfig config;
    config.overdue_latency_beats = c.latency_beats;
    config.overdue_forecast = c.forecast;
    BeatTemplateEstimator e(config);
    const double dt = 0.01;
    double previous = 0, largest_step = 0;
    const double stop = last + 1.08;  // 0.18 s after the R wave's predicted time (0.9 s)
    Drive(e, b, stop, 20, 0.0, [&](double t) {
      const double now = e.EstimateAt(t);
      if (t > last + 1.0) largest_step = std::max(largest_step, std::fabs(now - previous));
      previous = now;
    });
    ASSERT_TRUE(e.TemplateReady());
    ASSERT_NEAR(e.predicted_rr(), 0.9, 1e-9);
    const double now = stop - dt;  // the last Advance
    // Where the beat after the open one begins: at now - 80 ms once overdue, else at the predicted RR.
    const double placed_r = c.latency_beats ? now - 0.08 : last + 0.9;
    const double learned_beat = b.r[18];
    for (double ahead : {0.0, 0.05, 0.1}) {
      const double tau = now + ahead - placed_r;
      EXPECT_NEAR(*e.TemplateAt(now + ahead), *e.TemplateAt(learned_beat + tau), 0.05)
          << "at now + " << ahead << " s: the learned stroke " << tau << " s after the placed R wave";
    }
    if (c.latency_beats) {
      // Once overdue the placed R wave moves with now, so the estimate of now holds where the
      // stroke was 80 ms after an R wave, tick after tick (at the predicted RR it would rise on;
      // there the frames of the stretched diastole pull it back down in steps of 2 mm).
      EXPECT_LT(largest_step, 0.05);
      // 0.3 s ahead the on-time stroke is over (the true motion, its R wave late, is at rest:
      // 0 mm) while the bound's is halfway down (2.4 mm): the lower one is forecast.
      if (c.forecast == Forecast::kLower) {
        EXPECT_LT(e.EstimateAt(now + 0.3), 0.5);
      } else {
        EXPECT_GT(e.EstimateAt(now + 0.3), 1.5);
      }
    }
  }
}

TEST(BeatTemplate, ARevisedRWaveIsReplaced) {
  // Every fourth R wave is first reported on its P wave 0.2 s early, then revised (both
  // before the next tick): the estimate must be the one made with the right R waves alone.
  // (Without the revision the right R would be dropped as a double detection.)
  Beats b;
  for (double t = 0.3; t < 30; t += 0.95) b.r.push_back(t);
  BeatTemplateEstimator clean(BeatTemplateConfig{});
  std::vector<double> clean_err;
  RunBeats(clean, b, 29, 0.0, &clean_err, 8);
  BeatTemplateEstimator e(BeatTemplateConfig{});
  const double dt = 0.01, frame = 1.0 / 34, delay = 0.111;
  std::size_t next_r = 0;
  double next_frame = 0;
  std::vector<double> err;
  for (double t = 0; t < 29; t += dt) {
    while (next_frame + delay <= t) {
      e.AddMeasurement({next_frame, b.Motion(next_frame), true});
      next_frame += frame;
    }
    while (next_r < b.r.size() && b.r[next_r] + 0.08 <= t) {
      const double r = b.r[next_r];
      if (next_r % 4 == 3) {
        e.AddWave({EcgWaveKind::kQrs, r - 0.2, r - 0.12, 0, 1});
        EcgWaveEvent revised{EcgWaveKind::kQrs, r, r + 0.08, 0, 1};
        revised.revises_previous = true;
        e.AddWave(revised);
      } else {
        e.AddWave({EcgWaveKind::kQrs, r, r + 0.08, 0, 1});
      }
      ++next_r;
    }
    e.Advance(t, dt);
    if (t >= 8 && e.ready()) err.push_back(e.EstimateAt(t) - b.Motion(t));
  }
  ASSERT_EQ(err.size(), clean_err.size());
  for (std::size_t i = 0; i < err.size(); ++i) ASSERT_NEAR(err[i], clean_err[i], 1e-9) << "sample " << i;
  EXPECT_NEAR(e.predicted_rr(), 0.95, 1e-9);
}

// Beats at 34 Hz with 0.1 mm of noise; `offset(t)` is added to the frame acquired at t. Returns
// the largest |estimate now - truth - offset_truth(t)| over [from, to) (`mean`: the mean instead).
double LargestErrorWithFrameOffsets(double gate_sd, const std::function<double(double)>& offset,
                                    const std::function<double(double)>& offset_truth, double from, double to,
                                    bool mean = false) {
  Beats b;
  for (int k = 0; k < 30; ++k) b.r.push_back(0.3 + k * 0.9 + 0.03 * std::sin(k * 1.3));
  BeatTemplateConfig c;
  c.outlier_gate_sd = gate_sd;
  BeatTemplateEstimator e(c);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.1);
  const double dt = 0.01, frame = 1.0 / 34, delay = 0.111;
  std::size_t next_r = 0;
  double next_frame = 0, largest = 0, sum = 0;
  int n = 0;
  for (double t = 0; t < to; t += dt) {
    while (next_frame + delay <= t) {
      e.AddMeasurement({next_frame, b.Motion(next_frame) + noise(rng) + offset(next_frame), true});
      next_frame += frame;
    }
    while (next_r < b.r.size() && b.r[next_r] + 0.08 <= t) {
      e.AddWave({EcgWaveKind::kQrs, b.r[next_r], b.r[next_r] + 0.08, 0, 1});
      ++next_r;
    }
    e.Advance(t, dt);
    if (t >= from) {
      const double error = std::fabs(e.EstimateAt(t) - b.Motion(t) - offset_truth(t));
      largest = std::max(largest, error);
      sum += error;
      ++n;
    }
  }
  return mean ? sum / std::max(n, 1) : largest;
}

TEST(BeatTemplate, ALoneOutlierOnTheStrokeIsLeftOutOfTheFits) {
  // One frame 1 mm off on the rising stroke of the beat from R = 18.3 s (its frames at 34 Hz).
  const double bad = std::floor((18.3 + 0.1) * 34) / 34;
  auto outlier = [bad](double t) { return std::fabs(t - bad) < 1e-6 ? 1.0 : 0.0; };
  auto none = [](double) { return 0.0; };
  const double gated = LargestErrorWithFrameOffsets(4.0, outlier, none, bad + 0.111, bad + 0.5);
  const double ungated = LargestErrorWithFrameOffsets(0.0, outlier, none, bad + 0.111, bad + 0.5);
  const double clean = LargestErrorWithFrameOffsets(0.0, none, none, bad + 0.111, bad + 0.5);
  EXPECT_GT(ungated, clean + 0.5) << "without the gate the outlier moves the estimate (the test can tell)";
  EXPECT_LT(gated, clean + 0.15) << "ungated " << ungated << ", clean " << clean;
}

TEST(BeatTemplate, AChangeTheNextFrameConfirmsIsFollowed) {
  // The heart's level steps by 1.5 mm at 18.4 s and stays: the gate holds the first frame back,
  // the second confirms it, and the estimate follows as without the gate.
  auto step = [](double t) { return t >= 18.4 ? 1.5 : 0.0; };
  // From two frames after the step reached the estimator, for 0.4 s (mean absolute error).
  const double from = 18.4 + 0.111 + 2.0 / 34, to = from + 0.4;
  const double gated = LargestErrorWithFrameOffsets(4.0, step, step, from, to, true);
  const double ungated = LargestErrorWithFrameOffsets(0.0, step, step, from, to, true);
  EXPECT_LT(gated, ungated + 0.1) << "ungated " << ungated;
  // Two seconds on, the step is in the level (a gate that kept rejecting would stay 1.5 mm off).
  const double later = LargestErrorWithFrameOffsets(4.0, step, step, 20.5, 21.5);
  EXPECT_LT(later, 0.8) << "ungated " << LargestErrorWithFrameOffsets(0.0, step, step, 20.5, 21.5);
}

TEST(BeatTemplate, NotReadyWithoutBeats) {
  BeatTemplateEstimator e(BeatTemplateConfig{});
  e.AddMeasurement({0.0, 1.0, true});
  e.Advance(0.2, 0.01);
  EXPECT_FALSE(e.ready());
  EXPECT_DOUBLE_EQ(e.EstimateAt(0.2), 1.0);  // holds the last measurement
}

}  // namespace
}  // namespace beatsync::motion
