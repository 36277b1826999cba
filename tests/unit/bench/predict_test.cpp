#include "beatsync/bench/predict.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "test_support.hpp"

namespace beatsync::bench {
namespace {

TEST(PredictBench, EveryMethodHasARowAndTheRunIsDeterministic) {
  const sim::Scenario s = sim::LoadScenario("bowthorpe-multirate", testing::ConfigDir(), {"duration_s=20"});
  const World w = LoadWorld(s, testing::ConfigDir());
  const auto methods = PredictionMethods(w, OwnMethods(w, testing::ConfigDir()));
  const PredictReport a = RunPredictBench(w, methods);
  const PredictReport b = RunPredictBench(w, methods);
  ASSERT_EQ(a.rows.size(), methods.size());
  // What each method achieves here (seed 1, 20 s; the run is deterministic), with about 15 %
  // to spare: a method that got worse fails. A constant predictor's error is the motion's own
  // RMS about its mean (2.9 mm), above every bound.
  const std::map<std::string, double> bound_mm = {
      {"CI+PM", 1.6},  {"EKF+PM", 1.6}, {"CI+EKF", 0.95},    {"EKF+EKF", 0.82},
      {"CI+EKF(f)", 1.05}, {"CI+PC", 2.6}, {"CI+PC+ECG", 1.25}, {"ECG-template", 0.38}};
  std::vector<double> truth;
  for (double t = w.system.loop.tracking_start_s; t < s.duration_s; t += 0.01) truth.push_back(w.heart.PoiMm(t));
  double mean = 0, sq = 0;
  for (double v : truth) mean += v / static_cast<double>(truth.size());
  for (double v : truth) sq += (v - mean) * (v - mean) / static_cast<double>(truth.size());
  const double constant_rms = std::sqrt(sq);
  EXPECT_GT(constant_rms, 2.7);
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    SCOPED_TRACE(a.rows[i].method);
    EXPECT_GT(a.rows[i].now.count, 1000u);
    EXPECT_DOUBLE_EQ(a.rows[i].now.rms, b.rows[i].now.rms);
    ASSERT_TRUE(bound_mm.count(a.rows[i].method)) << "a row without a bound";
    EXPECT_LT(a.rows[i].now.rms, bound_mm.at(a.rows[i].method));
    EXPECT_LT(bound_mm.at(a.rows[i].method), constant_rms);
  }
  EXPECT_FALSE(a.rows.back().paper_method);
  // Ours is the best row by a wide margin (docs/results.md: under half the best paper row).
  double best_paper = 1e9;
  for (const auto& r : a.rows)
    if (r.paper_method) best_paper = std::min(best_paper, r.now.rms);
  EXPECT_LT(a.rows.back().now.rms, 0.5 * best_paper);
}

TEST(PredictBench, TheWorldHasTheScenarioInIt) {
  const sim::Scenario s = sim::LoadScenario("bowthorpe2016-us", testing::ConfigDir(), {"duration_s=10"});
  const World w = LoadWorld(s, testing::ConfigDir());
  // 34 Hz for 10 s, each available 111 ms after it was taken.
  EXPECT_NEAR(static_cast<double>(w.poi_measurements.size()), 340, 1);
  EXPECT_NEAR(w.poi_measurements[5].t_available_s - w.poi_measurements[5].t_acquired_s, 0.1112, 1e-9);
  int qrs = 0;
  for (const auto& e : w.waves) qrs += e.kind == EcgWaveKind::kQrs;
  EXPECT_NEAR(qrs, 64.0 * 8 / 60, 2.5);  // the detector's first 2 s are learning
}

TEST(PredictBench, OwnSetsChangeOurEstimatorOnlyAndBadKeysAreNamed) {
  const sim::Scenario s = sim::LoadScenario("bowthorpe-multirate", testing::ConfigDir(), {"duration_s=20"});
  const World w = LoadWorld(s, testing::ConfigDir());
  const auto own = OwnMethods(w, testing::ConfigDir());
  const auto plain = PredictionMethods(w, own);
  const auto changed = PredictionMethods(w, own, {"beat_template.forgetting=0.5", "beat_template.min_beats=5"});
  ASSERT_EQ(plain.size(), changed.size());
  for (std::size_t i = 0; i < plain.size(); ++i) {
    const bool ours = plain[i].config.kind == motion::EstimatorKind::kBeatTemplate;
    EXPECT_EQ(changed[i].config.beat_template.forgetting, ours ? 0.5 : plain[i].config.beat_template.forgetting);
    EXPECT_EQ(changed[i].config.beat_template.min_beats, ours ? 5 : plain[i].config.beat_template.min_beats);
  }
  try {
    PredictionMethods(w, own, {"beat_template.no_such_key=1"});
    ADD_FAILURE() << "an unknown key was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_key"), std::string::npos) << e.what();
  }
  EXPECT_ANY_THROW(PredictionMethods(w, own, {"beat_template.forgetting=7"}));
}

}  // namespace
}  // namespace beatsync::bench
