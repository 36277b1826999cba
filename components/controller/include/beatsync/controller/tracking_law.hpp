// One control cycle of a tracking controller, whichever law it runs: the proportional law and
// the Smith predictors (paper 001 sec. IV), GPC (paper 000 sec. III) or receding-horizon LQ
// (paper 002 sec. IV-C) with its state observer. The bench's closed loop and the live
// controller node both run this, so a law behaves the same on simulated and on real time.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "beatsync/common/config.hpp"
#include "beatsync/controller/feedback.hpp"
#include "beatsync/controller/gpc.hpp"
#include "beatsync/controller/rhmpc.hpp"
#include "beatsync/robot/plant.hpp"

namespace beatsync::control {

enum class LawKind { kProportional, kSmithOne, kSmithTwo, kGpc, kRhmpc };

const char* ToString(LawKind law);

struct TrackingLawConfig {
  LawKind law = LawKind::kRhmpc;   // which law runs
  double gain_a_per_mm = 0.2;      // proportional and Smith predictor gain |C|
  int smith_delay_steps = 0;       // Smith predictors: delay of D^- in control periods
  GpcConfig gpc;                   // GPC weights and horizons
  RhmpcConfig rhmpc;               // LQ-MPC weights and horizon
  double observer_process_noise = 1e-2;  // LQ-MPC observer: process noise variance per period
  static void Describe(config::Schema<TrackingLawConfig>& s);
};

// How far ahead a law reads the reference, in control periods (0 for the proportional law and
// the Smith predictors, d + N_u for GPC, T for LQ-MPC).
int ReferenceSteps(const TrackingLawConfig& config);

// What the law sees in one cycle. Positions in metres, the tool's frame.
struct LawInputs {
  double measured_position_m = 0;  // encoder now
  double surgeon_offset_m = 0;     // the surgeon's commanded offset from the POI now
  // Predicted POI at now + offset_s (offset_s = j * dt, j = 0 .. reference_steps()).
  std::function<double(double offset_s)> poi_m;
  // Smith predictors: the delayed, upsampled tool-POI distance D^-.
  std::optional<double> delayed_distance_m;
  // The input the robot actually held over the last period, if it reports one (the observer
  // propagates with it, so a robot that ignored commands, e.g. retracting, does not mislead it).
  std::optional<double> applied_last_input;
  // Control periods since the state of the previous Update (>= 1; StateCadence counts them).
  // After a robot's stalled tick the state comes n periods after the last one, the input held
  // all along: LQ-MPC's observer propagates over all n with it. The other laws take every
  // Update as one period.
  int periods = 1;
};

class TrackingLaw {
 public:
  // `plant` sets the input limit; the law designs on `design` (the same plant, or a model from
  // sysid). dt is the control period; initial_position_m primes the observer.
  TrackingLaw(const TrackingLawConfig& config, const robot::PlantConfig& plant, const robot::PlantConfig& design,
              double dt, double initial_position_m);
  // Returns the input (A or N), saturated at the plant's limit.
  double Update(const LawInputs& in);
  // How far ahead the law reads the reference, in control periods.
  int reference_steps() const { return reference_steps_; }
  const TrackingLawConfig& config() const { return config_; }
  double dt() const { return dt_; }

 private:
  TrackingLawConfig config_;
  double dt_;
  double input_limit_;
  int reference_steps_ = 0;
  ProportionalLaw proportional_;
  std::optional<SmithPredictor> smith_;
  std::optional<Gpc> gpc_;
  std::optional<Rhmpc> mpc_;
  std::optional<StateObserver> observer_;
  bool observer_predict_pending_ = false;
  double last_u_ = 0;
  std::vector<double> reference_;
};

}  // namespace beatsync::control
