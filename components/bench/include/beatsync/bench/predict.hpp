// The open-loop prediction bench: every estimator fed the same delayed measurements and ECG
// waves on a simulated clock, scored against the truth now and at the controller's horizon.
#pragma once

#include <string>
#include <vector>

#include "beatsync/bench/world.hpp"
#include "beatsync/common/stats.hpp"
#include "beatsync/motion_predictor/factory.hpp"

namespace beatsync::bench {

struct PredictRow {
  std::string method;
  bool paper_method = false;
  std::string paper_ref;
  ErrorMetrics now;       // estimate of the POI at t (made from data available at t) vs truth
  ErrorMetrics horizon;   // estimate of the POI at t + H dt vs truth there
};

struct PredictReport {
  std::string scenario;
  long seed = 0;
  double duration_s = 0;
  double elapsed_s = 0;
  std::vector<PredictRow> rows;
};

struct NamedEstimator {
  MethodSpec spec;
  motion::EstimatorConfig config;
};

// The methods compared on a scenario: the papers' pipelines (parameters from the papers) and ours.
// own_sets: "path=value" overrides of our estimator's config (motion::EstimatorConfig, e.g.
// beat_template.forgetting=0.9), for studies of its parameters; the papers' rows are fixed.
std::vector<NamedEstimator> PredictionMethods(const sim::Scenario& scenario,
                                              const std::vector<std::string>& own_sets = {});

PredictReport RunPredictBench(const World& world, const std::vector<NamedEstimator>& methods);

}  // namespace beatsync::bench
