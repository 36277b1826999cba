#include "beatsync/bench/model_oracle.hpp"

#include <string>

#include "beatsync/common/error.hpp"

namespace beatsync::bench {

namespace {
Eigen::Map<const Eigen::VectorXd> AsVector(const std::vector<double>& v) {
  return {v.data(), static_cast<Eigen::Index>(v.size())};
}
}  // namespace

ModelOracleEstimator::ModelOracleEstimator(const sim::HeartSimulator& heart, const ModelOracleConfig& config)
    : heart_(heart), config_(config), noise_var_(config.noise_mm * config.noise_mm) {
  if (!(config.noise_mm > 0))
    throw InputError("model oracle: the sensor noise must be > 0 mm (got " + std::to_string(config.noise_mm) + ")");
  if (!(config.breathing_lookback_s >= 0))
    throw InputError("model oracle: breathing_lookback_s must be >= 0 (got " +
                     std::to_string(config.breathing_lookback_s) + ")");
}

const Eigen::VectorXd& ModelOracleEstimator::PriorMean(int beat) const {
  if (beat != prior_beat_) {
    prior_mean_ = AsVector(heart_.CoefficientPrior(beat).mean);
    prior_beat_ = beat;
  }
  return prior_mean_;
}

void ModelOracleEstimator::StartBeat(int beat) {
  previous_mean_ = config_.knows_breathing ? mean_ : fitted_coefficients_;
  previous_beat_ = beat_;
  const sim::BeatCoefficientPrior prior = heart_.CoefficientPrior(beat);
  const auto n = static_cast<Eigen::Index>(prior.mean.size());
  mean_ = AsVector(prior.mean);
  covariance_ = Eigen::Map<const Eigen::MatrixXd>(prior.covariance.data(), n, n);
  beat_ = beat;
  fitted_coefficients_ = mean_;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(covariance_);
  prior_root_ = eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
}

void ModelOracleEstimator::AddMeasurement(const motion::PoiSample& sample) {
  if (!sample.valid) return;
  const double t = sample.t_acquired_s;
  const sim::PoiRegressor r = heart_.RegressorAt(t);
  if (r.motion_beat >= 0 && r.motion_beat < beat_) return;  // a finished beat's
  if (!config_.knows_breathing) {
    if (r.motion_beat > beat_) {
      StartBeat(r.motion_beat);
      origin_s_ = t;
      // The window: this beat, and the previous one's last breathing_lookback_s with its
      // heartbeat as this estimate last had it.
      while (!window_.empty() && window_.front().t < t - config_.breathing_lookback_s) window_.pop_front();
      for (Sample& s : window_) {
        if (s.beat < 0 || s.beat != previous_beat_) continue;
        const sim::PoiRegressor p = heart_.RegressorAt(s.t);
        s.known_mm = p.offset_mm - p.breathing_mm + AsVector(p.row).dot(previous_mean_);
      }
      for (Sample& s : window_) s.beat = -1;  // earlier: their heartbeat is fixed now
      // The normal equations anew: the noise against the unit prior on w, the earlier samples.
      const auto n = static_cast<Eigen::Index>(mean_.size());
      normal_ = Eigen::MatrixXd::Zero(3 + n, 3 + n);
      normal_.bottomRightCorner(n, n) = noise_var_ * Eigen::MatrixXd::Identity(n, n);
      normal_.topLeftCorner(3, 3) = 1e-9 * Eigen::Matrix3d::Identity();
      rhs_ = Eigen::VectorXd::Zero(3 + n);
      for (const Sample& s : window_) AccumulateWithBreathing(s);
    }
    if (beat_ < 0) {
      // Before the first beat's motion: the window only grows until a beat starts.
      window_.push_back({t, sample.value_mm, r.offset_mm - r.breathing_mm, -1});
      return;
    }
    window_.push_back({t, sample.value_mm, r.offset_mm - r.breathing_mm, r.motion_beat});
    AccumulateWithBreathing(window_.back());
    RefitWithBreathing();
    return;
  }
  if (r.motion_beat < 0) return;
  if (r.motion_beat != beat_) StartBeat(r.motion_beat);
  // y = offset + h . z + noise: the Kalman update (the covariance form: the prior may be singular).
  const Eigen::Map<const Eigen::VectorXd> h = AsVector(r.row);
  const Eigen::VectorXd ph = covariance_ * h;
  const double s = h.dot(ph) + noise_var_;
  mean_ += ph * ((sample.value_mm - r.offset_mm - h.dot(mean_)) / s);
  covariance_ -= ph * ph.transpose() / s;
}

void ModelOracleEstimator::AccumulateWithBreathing(const Sample& s) {
  // y = a + b u + c u^2 + [this beat's samples] (offset - breathing + h . z) + noise, u = t - origin,
  // z = mean + L w with L L' the prior covariance and w ~ N(0, I) (no inverse: the prior may be
  // singular); a flat prior on the quadratic. Earlier beats' samples: their heartbeat is known.
  const auto n = static_cast<Eigen::Index>(mean_.size());
  Eigen::VectorXd phi = Eigen::VectorXd::Zero(3 + n);
  const double u = s.t - origin_s_;
  phi(0) = 1.0;
  phi(1) = u;
  phi(2) = u * u;
  double target = s.y - s.known_mm;
  if (s.beat >= 0 && s.beat == beat_) {
    const sim::PoiRegressor r = heart_.RegressorAt(s.t);
    const Eigen::Map<const Eigen::VectorXd> h = AsVector(r.row);
    target -= h.dot(mean_);
    phi.tail(n) = prior_root_.transpose() * h;
  }
  normal_.selfadjointView<Eigen::Lower>().rankUpdate(phi);
  rhs_ += target * phi;
}

void ModelOracleEstimator::RefitWithBreathing() {
  const auto n = static_cast<Eigen::Index>(mean_.size());
  const Eigen::MatrixXd full = normal_.selfadjointView<Eigen::Lower>();
  const Eigen::VectorXd x = full.ldlt().solve(rhs_);
  if (!x.allFinite()) return;
  breathing_ = x.head(3);
  fitted_coefficients_ = mean_ + prior_root_ * x.tail(n);
}

double ModelOracleEstimator::EstimateAt(double t_target) const {
  const sim::PoiRegressor r = heart_.RegressorAt(t_target);
  if (config_.knows_breathing) {
    if (r.motion_beat < 0) return r.offset_mm;
    const Eigen::Map<const Eigen::VectorXd> h = AsVector(r.row);
    return r.offset_mm + h.dot(r.motion_beat == beat_ ? mean_ : PriorMean(r.motion_beat));
  }
  const double u = t_target - origin_s_;
  double v = r.offset_mm - r.breathing_mm + breathing_(0) + breathing_(1) * u + breathing_(2) * u * u;
  if (r.motion_beat < 0) return v;
  const Eigen::Map<const Eigen::VectorXd> h = AsVector(r.row);
  return v + h.dot(r.motion_beat == beat_ ? fitted_coefficients_ : PriorMean(r.motion_beat));
}

}  // namespace beatsync::bench
