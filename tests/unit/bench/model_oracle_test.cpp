#include "beatsync/bench/model_oracle.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "beatsync/bench/track.hpp"
#include "beatsync/common/error.hpp"
#include "test_support.hpp"

namespace beatsync::bench {
namespace {

// RMS error of the oracle's estimate `lead_s` after each measurement's availability, over the
// measurements after t0; `feed` false: it gets none (its prior alone).
double RmsErrorAhead(const World& w, double lead_s, bool feed, double t0 = 5.0, bool knows_breathing = true) {
  ModelOracleConfig config;
  config.noise_mm = w.scenario.sensor.noise_mm;
  config.knows_breathing = knows_breathing;
  ModelOracleEstimator oracle(w.heart, config);
  double sum = 0;
  int n = 0;
  for (const auto& m : w.poi_measurements) {
    if (feed) oracle.AddMeasurement({m.t_acquired_s, m.value_mm, m.valid});
    const double t = m.t_available_s + lead_s;
    if (m.t_acquired_s < t0) continue;
    const double e = oracle.EstimateAt(t) - w.heart.PoiMm(t);
    sum += e * e;
    ++n;
  }
  return std::sqrt(sum / n);
}

TEST(ModelOracle, ExactWhenTheBeatsDoNotVary) {
  // No amplitude or shape variation: the prior is a point, the estimate the truth (RR
  // variability and breathing stay: the oracle knows them).
  const sim::Scenario s = sim::LoadScenario(
      "bebek2007-ecg", testing::ConfigDir(), {"duration_s=10", "heart.motion.amplitude_sd=0", "heart.motion.shape_sd=0"});
  const World w = LoadWorld(s, testing::ConfigDir());
  EXPECT_LT(RmsErrorAhead(w, 0.02, true, 0.0), 1e-9);
}

TEST(ModelOracle, InfersTheMovingBeatFromItsSamples) {
  const sim::Scenario s = sim::LoadScenario("bebek2007-ecg", testing::ConfigDir(), {"duration_s=30"});
  const World w = LoadWorld(s, testing::ConfigDir());
  const double prior_only = RmsErrorAhead(w, 0.01, false);
  const double now = RmsErrorAhead(w, 0.0, true);
  const double ahead = RmsErrorAhead(w, 0.01, true);
  // The beats vary by about 0.3 mm RMS; 257 samples a second of 0.05 mm noise pin most of it.
  EXPECT_GT(prior_only, 0.15);
  EXPECT_LT(ahead, 0.3 * prior_only);
  EXPECT_LT(now, ahead) << "further ahead is less certain";
  EXPECT_LT(now, s.sensor.noise_mm) << "better than a raw sample";
}

TEST(ModelOracle, EstimatesTheBreathingFromTheSamplesWhenAsked) {
  // Beats that do not vary: knowing the breathing, the oracle is exact; estimating it, it is
  // off by what a quadratic through 0.05 mm samples leaves (early in a beat it has only the
  // 0.1 s before it), far less than the breathing.
  const sim::Scenario s = sim::LoadScenario(
      "bebek2007-ecg", testing::ConfigDir(), {"duration_s=20", "heart.motion.amplitude_sd=0", "heart.motion.shape_sd=0"});
  const World w = LoadWorld(s, testing::ConfigDir());
  const double estimated = RmsErrorAhead(w, 0.01, true, 5.0, false);
  EXPECT_LT(RmsErrorAhead(w, 0.01, true, 5.0, true), 1e-9);
  EXPECT_GT(estimated, 1e-4);
  EXPECT_LT(estimated, 0.1);
  EXPECT_GT(s.breathing.rms_mm, 25 * estimated);
  // With the beats varying too, estimating the breathing costs something, not everything.
  const sim::Scenario full = sim::LoadScenario("bebek2007-ecg", testing::ConfigDir(), {"duration_s=20"});
  const World wf = LoadWorld(full, testing::ConfigDir());
  const double knows = RmsErrorAhead(wf, 0.01, true, 5.0, true);
  const double estimates = RmsErrorAhead(wf, 0.01, true, 5.0, false);
  EXPECT_GT(estimates, knows);
  EXPECT_LT(estimates, 2 * knows);
}

TEST(ModelOracle, NamesABadConfig) {
  const sim::Scenario s = sim::LoadScenario("bebek2007-ecg", testing::ConfigDir(), {"duration_s=10"});
  const sim::HeartSimulator heart(s);
  auto message = [&](const ModelOracleConfig& c) -> std::string {
    try {
      ModelOracleEstimator oracle(heart, c);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  ModelOracleConfig zero_noise;
  zero_noise.noise_mm = 0.0;
  EXPECT_NE(message(zero_noise).find("noise"), std::string::npos) << message(zero_noise);
  ModelOracleConfig negative_lookback;
  negative_lookback.breathing_lookback_s = -0.1;
  EXPECT_NE(message(negative_lookback).find("breathing_lookback_s"), std::string::npos) << message(negative_lookback);
  EXPECT_EQ(message(ModelOracleConfig{}), "");
}

TEST(ModelOracle, TrackRowsAreOursAgainAndLieBetweenTheFloorAndOurs) {
  const sim::Scenario s = sim::LoadScenario("bebek2007-ecg", testing::ConfigDir(), {"duration_s=20"});
  const World w = LoadWorld(s, testing::ConfigDir());
  const robot::PlantConfig plant = robot::LoadPlant(w.system.loop.plant, testing::ConfigDir());
  const std::vector<TrackMethod> methods = TrackMethods(w, OwnMethods(w, testing::ConfigDir()));
  const std::vector<TrackMethod> bounds = ModelOracleMethods(methods);
  ASSERT_EQ(bounds.size(), 2u);
  EXPECT_EQ(bounds[0].label, "LQ-MPC, model oracle");
  EXPECT_EQ(bounds[1].label, "LQ-MPC, model oracle, breathing estimated");
  EXPECT_TRUE(bounds[0].oracle_knows_breathing);
  EXPECT_FALSE(bounds[1].oracle_knows_breathing);
  for (const TrackMethod& b : bounds) {
    EXPECT_TRUE(b.model_oracle);
    EXPECT_FALSE(b.paper_method);
    EXPECT_FALSE(b.exact_reference);
  }
  const TrackRow floor = RunTrack(w, plant, FindTrackMethod(methods, "LQ-MPC, exact reference"));
  const TrackRow ours = RunTrack(w, plant, FindTrackMethod(methods, "LQ-MPC, ECG-template"));
  const TrackRow bound = RunTrack(w, plant, bounds[0]);
  const TrackRow looser = RunTrack(w, plant, bounds[1]);
  EXPECT_TRUE(bound.model_oracle);
  EXPECT_GT(bound.error.mae, floor.error.mae);
  EXPECT_GT(looser.error.mae, bound.error.mae) << "knowing less";
  EXPECT_LT(looser.error.mae, ours.error.mae);
}

}  // namespace
}  // namespace beatsync::bench
