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

// The estimator part of a method's label: "ECG-template" of "LQ-MPC, ECG-template".
std::string EstimatorLabel(const std::string& method_label);

// The methods compared in a world: the papers' pipelines (parameters from the papers, timing
// from the world's system) and the estimators of our own methods (one row per estimator label).
// own_sets: "path=value" overrides of our estimators' config (motion::EstimatorConfig, e.g.
// beat_template.forgetting=0.9), for studies of its parameters; the papers' rows are fixed.
std::vector<NamedEstimator> PredictionMethods(const World& world, const std::vector<system::MethodConfig>& own,
                                              const std::vector<std::string>& own_sets = {});

PredictReport RunPredictBench(const World& world, const std::vector<NamedEstimator>& methods);

}  // namespace beatsync::bench
