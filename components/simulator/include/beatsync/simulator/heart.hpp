// The simulated heart: beat times from an RR process (or a real MIT-BIH record), POI motion
// within each beat from a multi-harmonic template with a fixed-duration systole and a diastole
// that absorbs RR changes (DiastoleTiming), breathing, and the cardiac state (paper 002 Fig. 8)
// as truth.
// Pure: time is an argument; randomness is drawn once, at construction, from the seed.
#pragma once

#include <complex>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "beatsync/common/cardiac_phase.hpp"
#include "beatsync/simulator/scenario.hpp"

namespace beatsync::sim {

// MIT-BIH-style beat label: 'N' normal, 'V' premature ventricular, 'A' atrial premature, ...
struct Beat {
  double r_time_s = 0;     // R wave peak
  double rr_s = 0;         // interval to the next R wave
  double amplitude = 1;    // motion amplitude factor of this beat
  char type = 'N';
  std::vector<std::complex<double>> shape;  // per-beat template harmonics (index 0 unused)
};

// The cardiac cycle states of paper 002 Fig. 8 (beatsync/common/cardiac_phase.hpp).
using CardiacState = CardiacPhase;

struct HeartTruth {
  double poi_mm = 0;        // offset + heartbeat + breathing
  double heartbeat_mm = 0;
  double breathing_mm = 0;
  double beat_phase = 0;    // [0, 1) since the last R wave
  double rr_s = 0;          // RR interval of the current beat
  double last_r_s = 0;      // time of the last R wave
  int beat_index = -1;
  CardiacState state = CardiacState::kUnknown;
  bool arrhythmia = false;  // the current beat is not a normal sinus beat
};

// The POI at t is affine in the coefficients of the beat whose motion t lies in,
// z = amplitude * shape (harmonics 1..H, as Re, Im pairs):  POI(t) = offset_mm + row . z.
struct PoiRegressor {
  int motion_beat = -1;     // the beat whose motion t lies in (-1: before the first beat's motion)
  double offset_mm = 0;     // POI offset, breathing and the beat's starting level
  double breathing_mm = 0;  // the breathing's part of offset_mm
  std::vector<double> row;  // d POI / d z, 2 H entries (empty when motion_beat is -1)
};

// The distribution a beat's coefficients are drawn from, linearised about its mean (the
// amplitude and each harmonic's gain and phase are normal with small sd).
struct BeatCoefficientPrior {
  std::vector<double> mean;        // 2 H
  std::vector<double> covariance;  // 2 H x 2 H, row-major
};

class HeartSimulator {
 public:
  // Draws the beats (or takes the scenario's recorded ones), breaths and per-beat variation for
  // [0, duration_s + margin).
  explicit HeartSimulator(const Scenario& scenario);
  // Same, with beat times and types given (from a record) instead of the RR process.
  HeartSimulator(const Scenario& scenario, const std::vector<AnnotatedBeat>& beats);

  HeartTruth At(double t_s) const;
  double PoiMm(double t_s) const { return At(t_s).poi_mm; }

  const std::vector<Beat>& beats() const { return beats_; }
  // Index of the beat whose R wave is the latest at or before t (-1 before the first).
  int BeatIndexAt(double t_s) const;
  // Mean heart rate the schedule asks for at t (bpm), before variability.
  double ScheduledRateBpm(double t_s) const;
  double template_scale_mm() const { return scale_mm_; }
  // The beat template g(phase) (zero mean, unit peak-to-peak) at the initial rate.
  double TemplateAt(double phase) const;
  double systole_fraction() const { return systole_fraction_; }
  // The POI as an affine function of the coefficients of the beat moving at t (for a causal
  // bound that knows this model: the bench's model oracle).
  PoiRegressor RegressorAt(double t_s) const;
  // Beat `beat`'s coefficients z, as drawn.
  std::vector<double> BeatCoefficients(int beat) const;
  // The prior z was drawn from (a premature ventricular beat's differs).
  BeatCoefficientPrior CoefficientPrior(int beat) const;

 private:
  void BuildTemplate();
  void DrawBeatVariation(std::mt19937_64& rng);
  void DrawBreaths(std::mt19937_64& rng);
  double BreathingMm(double t_s, double* phase) const;
  double EvalShape(const std::vector<std::complex<double>>& c, double phase) const;
  // The beat whose motion t lies in (-1: none yet), where in its motion (phase in [0, 1) after
  // the time warp), the gain on its shape there (scale and breathing's modulation), and the
  // wall position handed over by a previous beat cut short (paced timing only, else 0).
  int MotionAt(double t_s, double breath_phase, double* phase, double* gain, double* carry_mm) const;
  // Paced timing: the phase of beat `beat`'s motion tau after its onset, and its systole.
  double PacedPhase(int beat, double tau) const;
  double PacedSystoleS(int beat) const;

  Scenario scenario_;
  std::vector<Beat> beats_;
  std::vector<double> breath_onsets_;
  std::vector<std::complex<double>> template_;  // harmonics 1..H of g, index 0 unused
  double systole_fraction_ = 0.3;
  double reference_rr_s_ = 1.0;
  double scale_mm_ = 1.0;
  double breathing_scale_mm_ = 0.0;
  double baseline_ = 0.0;  // g(0): each beat starts here, so beats join without a jump
};

// Where the tool starts in the simulated world: at the POI plus the scripted surgeon's initial
// offset (the simulator draws it there, the bench's robot and beatsync-live's sim robot start there).
double ToolStartMm(const HeartSimulator& heart, const Scenario& scenario);

// Beat times from the RR process: scheduled rate, RSA, AR(1) random variation, PVCs.
std::vector<AnnotatedBeat> DrawRrProcess(const Scenario& scenario, std::mt19937_64& rng);

}  // namespace beatsync::sim
