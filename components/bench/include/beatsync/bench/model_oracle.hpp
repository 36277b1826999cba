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
// POI given that knowledge, so the loop it feeds is about as close to the floor as a causal
// estimate can get in that world.
#pragma once

#include <Eigen/Dense>

#include "beatsync/motion_predictor/estimator.hpp"
#include "beatsync/simulator/heart.hpp"

namespace beatsync::bench {

class ModelOracleEstimator final : public motion::MotionEstimator {
 public:
  // `heart` must outlive the estimator. noise_mm: the sensor's noise sd (> 0).
  ModelOracleEstimator(const sim::HeartSimulator& heart, double noise_mm);
  std::string name() const override { return "model oracle"; }
  void AddMeasurement(const motion::PoiSample& sample) override;
  void Advance(double /*t_now*/, double /*dt*/) override {}
  double EstimateAt(double t_target) const override;
  bool ready() const override { return true; }

 private:
  const Eigen::VectorXd& PriorMean(int beat) const;

  const sim::HeartSimulator& heart_;
  double noise_var_;
  int beat_ = -1;            // the beat whose coefficients are being inferred
  Eigen::VectorXd mean_;     // their posterior mean
  Eigen::MatrixXd covariance_;
  mutable int prior_beat_ = -1;  // the last beat whose prior mean was asked for
  mutable Eigen::VectorXd prior_mean_;
};

}  // namespace beatsync::bench
