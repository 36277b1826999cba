// The closed-loop bench: heart, sensor, ECG detector, estimator, controller, the simulated
// robot (integrating the continuous plant) and the scripted surgeon on one simulated clock.
// Tracking error, as the papers define it: (tool - POI) - surgeon offset.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "beatsync/bench/world.hpp"
#include "beatsync/common/stats.hpp"
#include "beatsync/controller/gpc.hpp"
#include "beatsync/controller/rhmpc.hpp"
#include "beatsync/controller/tracking_law.hpp"
#include "beatsync/motion_predictor/factory.hpp"
#include "beatsync/robot/plant.hpp"

namespace beatsync::bench {

// A paper's published figures for a row (NaN where the paper gives none).
struct PaperFigures {
  double mae_mm, ise_mm2, peak_mm, rms_mm;
};

using LawKind = control::LawKind;
enum class Sensing { kRegisteredPoi, kDistance };

// A row of the tracking table: a method as it runs in the world's system (estimator and law
// resolved by system::EstimatorFor / system::LawFor, as the live nodes resolve them).
struct TrackMethod {
  std::string label;
  bool paper_method = false;
  std::string paper_ref;
  std::optional<PaperFigures> paper;
  Sensing sensing = Sensing::kRegisteredPoi;
  bool exact_reference = false;   // the acausal floor: the true future POI
  bool model_oracle = false;      // the causal bound: an estimate that knows the world's model (model_oracle.hpp)
  bool oracle_knows_breathing = true;  // ... and the breathing (false: it estimates it)
  motion::EstimatorConfig estimator;
  control::TrackingLawConfig law;
};

struct TrackTrace {
  std::vector<double> t_s, surgeon_mm, distance_mm, error_mm, poi_mm, tool_mm, input;
  std::vector<bool> feedback_only;  // the bench's safety monitor in F (bench_safety_monitor)
};

struct TrackRow {
  std::string method;
  bool paper_method = false;
  bool exact_reference = false;
  bool model_oracle = false;
  bool oracle_knows_breathing = true;
  std::string paper_ref;
  std::optional<PaperFigures> paper;
  ErrorMetrics error;
  double input_rms = 0;
  int saturated_steps = 0;
  // With the scenario's bench_safety_monitor: the time the row spent in FEEDBACK_ONLY (the
  // cardiac state machine in F), its entries, the error then and the first entry's time.
  bool safety_monitor = false;
  double feedback_only_s = 0;
  long feedback_only_entries = 0;
  double first_feedback_only_s = -1;
  ErrorMetrics error_feedback_only;
  ErrorMetrics error_tracking;  // while TRACKING (prediction on)
  // The furthest the tool came past the POI (tool - POI, mm; > 0 is beyond the tissue surface).
  double max_past_tissue_mm = 0;
  double max_past_tissue_t_s = 0;  // ... and when
  double max_past_feedback_only_mm = -1e300;  // ... while in FEEDBACK_ONLY
};

struct TrackReport {
  std::string scenario;
  long seed = 0;
  double duration_s = 0;
  double elapsed_s = 0;
  std::string plant;
  std::vector<TrackRow> rows;
};

// A method file's row, as it runs in `world`'s system.
TrackMethod OwnTrackMethod(const World& world, const system::MethodConfig& method,
                           const std::vector<std::string>& own_sets = {});

// The rows of the scenario's paper table (parameters from the paper, written here as the
// papers' baselines) and ours (`own`: method files, OwnMethods). own_sets: overrides of our
// estimators' config, as for PredictionMethods. The input limits are the plant's (the law applies
// them), so the rows do not depend on the plant.
std::vector<TrackMethod> TrackMethods(const World& world, const std::vector<system::MethodConfig>& own,
                                      const std::vector<std::string>& own_sets = {});

// Each of our rows again, its estimate replaced by the model oracle ("LQ-MPC, model oracle": no
// causal estimate does better in that world), and by the model oracle that estimates the
// breathing ("LQ-MPC, model oracle, breathing estimated": what a model-based estimate reaches
// knowing less; not a bound).
std::vector<TrackMethod> ModelOracleMethods(const std::vector<TrackMethod>& methods);

// The method labelled `label` (e.g. "LQ-MPC, ECG-template"); throws InputError listing the
// labels there are.
TrackMethod FindTrackMethod(const std::vector<TrackMethod>& methods, const std::string& label);

// `plant` is what the simulated robot integrates; the controllers design on `design` if given
// (e.g. a plant file written by sysid), else on the same plant.
TrackRow RunTrack(const World& world, const robot::PlantConfig& plant, const TrackMethod& method,
                  TrackTrace* trace = nullptr, const robot::PlantConfig* design = nullptr);

TrackReport RunTrackBench(const World& world, const robot::PlantConfig& plant, const std::vector<TrackMethod>& methods,
                          std::vector<TrackTrace>* traces = nullptr, const robot::PlantConfig* design = nullptr);

}  // namespace beatsync::bench
