#include "beatsync/bench/model_oracle.hpp"

#include "beatsync/common/error.hpp"

namespace beatsync::bench {

namespace {
Eigen::Map<const Eigen::VectorXd> AsVector(const std::vector<double>& v) {
  return {v.data(), static_cast<Eigen::Index>(v.size())};
}
}  // namespace

ModelOracleEstimator::ModelOracleEstimator(const sim::HeartSimulator& heart, double noise_mm)
    : heart_(heart), noise_var_(noise_mm * noise_mm) {
  if (!(noise_mm > 0)) throw InputError("model oracle: the sensor noise must be > 0 mm (got " + std::to_string(noise_mm) + ")");
}

const Eigen::VectorXd& ModelOracleEstimator::PriorMean(int beat) const {
  if (beat != prior_beat_) {
    prior_mean_ = AsVector(heart_.CoefficientPrior(beat).mean);
    prior_beat_ = beat;
  }
  return prior_mean_;
}

void ModelOracleEstimator::AddMeasurement(const motion::PoiSample& sample) {
  if (!sample.valid) return;
  const sim::PoiRegressor r = heart_.RegressorAt(sample.t_acquired_s);
  if (r.motion_beat < 0 || r.motion_beat < beat_) return;  // before any motion, or a finished beat's
  if (r.motion_beat != beat_) {
    const sim::BeatCoefficientPrior prior = heart_.CoefficientPrior(r.motion_beat);
    const auto n = static_cast<Eigen::Index>(prior.mean.size());
    mean_ = AsVector(prior.mean);
    covariance_ = Eigen::Map<const Eigen::MatrixXd>(prior.covariance.data(), n, n);
    beat_ = r.motion_beat;
  }
  // y = offset + h . z + noise: the Kalman update (the covariance form: the prior may be singular).
  const Eigen::Map<const Eigen::VectorXd> h = AsVector(r.row);
  const Eigen::VectorXd ph = covariance_ * h;
  const double s = h.dot(ph) + noise_var_;
  mean_ += ph * ((sample.value_mm - r.offset_mm - h.dot(mean_)) / s);
  covariance_ -= ph * ph.transpose() / s;
}

double ModelOracleEstimator::EstimateAt(double t_target) const {
  const sim::PoiRegressor r = heart_.RegressorAt(t_target);
  if (r.motion_beat < 0) return r.offset_mm;
  const Eigen::Map<const Eigen::VectorXd> h = AsVector(r.row);
  return r.offset_mm + h.dot(r.motion_beat == beat_ ? mean_ : PriorMean(r.motion_beat));
}

}  // namespace beatsync::bench
