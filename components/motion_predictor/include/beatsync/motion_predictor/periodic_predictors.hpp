// Predictors that look one heartbeat back.
//
// PreviousMotionPredictor (paper 001 sec. III-B): the POI at t is the POI one predetermined
// cycle earlier, y(t) = y(t - N T), N the smallest whole number of cycles that reaches data
// already seen. It cannot follow a change of rate: that is paper 001's hypothesis 1.
//
// PreviousCyclePredictor (paper 002 sec. IV-A, eq. 1-3): the previous cycle with the offset
// between the current and the previous cycle added and decayed over the horizon T:
//   y_err[k] = y[k] - y[k - N]                      (1)
//   f[m] = 1 - (m / T)^r                            (2)
//   y_est[k + m] = y[k + m - N] + f[m] y_err[k]     (3), m = 0..T (f = 0 beyond T)
// with k the newest sample, N the heartbeat period (constant, or from the ECG: EcgPeriodEstimator).
#pragma once

#include <optional>

#include "beatsync/common/config.hpp"
#include "beatsync/common/ecg_wave.hpp"
#include "beatsync/common/qrs_revision.hpp"
#include "beatsync/motion_predictor/signal_history.hpp"

namespace beatsync::motion {

class PreviousMotionPredictor {
 public:
  explicit PreviousMotionPredictor(double period_s, double keep_s = 6.0) : period_s_(period_s), history_(keep_s) {}
  void Observe(double t_s, double value_mm) { history_.Add(t_s, value_mm); }
  std::optional<double> Predict(double t_target_s) const;
  void set_period(double period_s) { period_s_ = period_s; }
  double period() const { return period_s_; }
  bool ready() const { return !history_.empty() && history_.newest_time() - history_.oldest_time() >= period_s_; }

 private:
  double period_s_;
  SignalHistory history_;
};

struct PreviousCycleOptions {
  double period_s = 0.5;     // N (paper 002: a constant 0.5 s heartbeat period)
  int order = 6;             // r, the order of the correction function
  int horizon_steps = 50;    // T, in control periods
  // Paper 002 sec. III-B: breathing is split off with a low-pass (1.0 Hz there, half the heart
  // rate) and left to feedback: the previous cycle estimates only the heartbeat part, and the
  // breathing part enters the reference at its current value. 0 turns the split off.
  double breathing_cutoff_hz = 0.0;
  static void Describe(config::Schema<PreviousCycleOptions>& s);
};

class PreviousCyclePredictor {
 public:
  explicit PreviousCyclePredictor(const PreviousCycleOptions& options, double keep_s = 6.0)
      : options_(options), period_s_(options.period_s), history_(keep_s) {}
  void Observe(double t_s, double value_mm);
  // The estimate at t_target (>= the newest sample); dt is the control period that m counts.
  std::optional<double> Predict(double t_target_s, double dt) const;
  // eq. 2.
  static double Correction(double m, double horizon, int order);
  void set_period(double period_s) { period_s_ = period_s; }
  double period() const { return period_s_; }
  bool ready() const { return !history_.empty() && history_.newest_time() - history_.oldest_time() >= period_s_; }

 private:
  PreviousCycleOptions options_;
  double period_s_;
  SignalHistory history_;  // the heartbeat part (everything, without the split)
  // Second-order Butterworth low-pass (bilinear), designed at the first sample spacing seen.
  struct Biquad {
    double b0 = 0, b1 = 0, b2 = 0, a1 = 0, a2 = 0, x1 = 0, x2 = 0, y1 = 0, y2 = 0;
    double Step(double x);
  };
  Biquad low_;
  bool low_designed_ = false;
  double last_t_ = 0;
  double breathing_ = 0;   // the low-pass output now
};

struct EcgPeriodOptions {
  double min_period_s = 0.3;       // bounds on the period (paper 002: "upper and lower period boundaries")
  double max_period_s = 2.0;
  double missed_ratio = 1.6;       // an interval this many periods long means a wave was missed
  static void Describe(config::Schema<EcgPeriodOptions>& s);
};

// The heartbeat period from the ECG (paper 002 sec. IV-B): the average of the latest P-P,
// QRS-QRS and T-T intervals, updated at every wave; an interval spanning a missed wave
// counts as twice the period; the result is kept within bounds.
class EcgPeriodEstimator {
 public:
  explicit EcgPeriodEstimator(const EcgPeriodOptions& options, double initial_period_s)
      : options_(options), period_s_(initial_period_s) {}
  void AddWave(const EcgWaveEvent& wave);
  double period() const { return period_s_; }
  int waves_seen() const { return waves_; }

 private:
  EcgPeriodOptions options_;
  double period_s_;
  int waves_ = 0;
  // Per wave kind (P, QRS, T): the last wave's time and the last interval.
  struct Last {
    double time = 0, period = 0;
    bool have = false;
  };
  Last last_[2];                 // P and T
  RevisableState<Last> qrs_;     // QRS: undone with the QRS the detector revises (qrs_revision.hpp)
  Last& LastOf(EcgWaveKind k) { return k == EcgWaveKind::kQrs ? *qrs_ : last_[k == EcgWaveKind::kP ? 0 : 1]; }
};

// Approach 2 (paper 001 sec. III-C): the delayed POI from the robot-POI distance measured in
// the image and the robot's own position history, P_O(tau) = P_R(tau) - D(tau).
class DelayedPoiReconstructor {
 public:
  explicit DelayedPoiReconstructor(double keep_s = 3.0) : robot_(keep_s) {}
  void AddRobotPosition(double t_s, double position_mm) { robot_.Add(t_s, position_mm); }
  std::optional<double> PoiAt(double t_s, double distance_mm) const;

 private:
  SignalHistory robot_;
};

}  // namespace beatsync::motion
