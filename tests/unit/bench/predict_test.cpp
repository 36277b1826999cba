#include "beatsync/bench/predict.hpp"

#include <gtest/gtest.h>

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
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    EXPECT_GT(a.rows[i].now.count, 1000u) << a.rows[i].method;
    EXPECT_DOUBLE_EQ(a.rows[i].now.rms, b.rows[i].now.rms) << a.rows[i].method;
    EXPECT_LT(a.rows[i].now.rms, 5.0) << a.rows[i].method;
  }
  EXPECT_FALSE(a.rows.back().paper_method);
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
