// The model oracle: a causal estimate that knows the simulated world's own model, for a bound
// on what any causal estimate can reach in a scenario (the exact reference is the acausal floor).
//
// It knows every beat's R wave and RR (so the time warp of each beat's motion), the breathing
// and its modulation of the heartbeat, the template, and the distribution each beat's amplitude
// and shape are drawn from. It does not know the amplitude and shape drawn for the beat now
// moving: those 2 H coefficients it infers from that beat's measurements so far, the posterior
// mean under the (linearised) prior with the sensor's noise (a Kalman update per sample; the
// POI is affine in them, HeartSimulator::RegressorAt). Beats whose motion has not started yet
// are at their prior mean. The posterior mean is the least-squares estimate of every future
// POI given that knowledge; a real estimate knows less, so none comes closer to the true future.
//
// With knows_breathing false it estimates the breathing as a real estimate must, from the
// samples: a quadratic in time, fitted jointly with the moving beat's coefficients over that
// beat's samples and the previous beat's last breathing_lookback_s (whose heartbeat is that
// beat's posterior mean). It still knows the breathing's modulation of the heartbeat. This one
// is not a bound (a better breathing model would do better): it is what the heart's own model
// buys an estimate that has to find the breathing.
#pragma once

#include <Eigen/Dense>

#include <deque>

#include "beatsync/motion_predictor/estimator.hpp"
#include "beatsync/simulator/heart.hpp"

namespace beatsync::bench {

struct ModelOracleConfig {
  double noise_mm = 0.05;             // the sensor's noise sd it weighs the samples with (> 0)
  bool knows_breathing = true;        // false: the breathing is estimated from the samples
  double breathing_lookback_s = 0.1;  // ... over the moving beat and this much of the one before
};

class ModelOracleEstimator final : public motion::MotionEstimator {
 public:
  // `heart` must outlive the estimator.
  ModelOracleEstimator(const sim::HeartSimulator& heart, const ModelOracleConfig& config);
  std::string name() const override { return "model oracle"; }
  void AddMeasurement(const motion::PoiSample& sample) override;
  void Advance(double /*t_now*/, double /*dt*/) override {}
  double EstimateAt(double t_target) const override;
  bool ready() const override { return true; }

 private:
  const Eigen::VectorXd& PriorMean(int beat) const;
  void StartBeat(int beat);
  struct Sample;
  void AccumulateWithBreathing(const Sample& s);
  void RefitWithBreathing();

  const sim::HeartSimulator& heart_;
  ModelOracleConfig config_;
  double noise_var_;
  int beat_ = -1;            // the beat whose coefficients are being inferred
  Eigen::VectorXd mean_;     // their posterior mean (breathing estimated: their prior mean)
  Eigen::MatrixXd covariance_;
  // Breathing estimated: the samples fitted, the quadratic's origin and coefficients.
  struct Sample {
    double t, y;
    double known_mm;  // what the fit does not estimate: the offset, and an earlier beat's heartbeat
    int beat;         // the moving beat's index, or -1 for an earlier beat's sample
  };
  std::deque<Sample> window_;
  Eigen::VectorXd previous_mean_;  // the previous beat's posterior mean
  int previous_beat_ = -1;
  double origin_s_ = 0;
  Eigen::Vector3d breathing_ = Eigen::Vector3d::Zero();
  Eigen::VectorXd fitted_coefficients_;  // the moving beat's posterior mean (breathing estimated)
  Eigen::MatrixXd prior_root_;           // L with L L' the moving beat's prior covariance
  Eigen::MatrixXd normal_;               // normal equations of the fit (lower triangle), and their right side
  Eigen::VectorXd rhs_;
  mutable int prior_beat_ = -1;  // the last beat whose prior mean was asked for
  mutable Eigen::VectorXd prior_mean_;
};

}  // namespace beatsync::bench
