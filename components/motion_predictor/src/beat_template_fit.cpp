// The fit of the template to the current beat's samples: baseline, RR inference, residual.
#include "beatsync/motion_predictor/beat_template.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace beatsync::motion {

std::optional<double> BeatTemplateEstimator::SampleTemplate(const Sample& s) const {
  if (s.template_epoch != template_epoch_) {
    s.template_value = TemplateAt(s.t).value_or(std::numeric_limits<double>::quiet_NaN());
    s.template_epoch = template_epoch_;
  }
  if (std::isnan(s.template_value)) return std::nullopt;
  return s.template_value;
}

std::optional<double> BeatTemplateEstimator::SampleRrDerivative(const Sample& s) const {
  if (s.rr_derivative_epoch != template_epoch_) {
    const double h = kRrDerivativeStepS;
    const auto hi = TemplateAt(s.t, h), lo = TemplateAt(s.t, -h);
    s.rr_derivative = hi && lo ? (*hi - *lo) / (2 * h) : std::numeric_limits<double>::quiet_NaN();
    s.rr_derivative_epoch = template_epoch_;
  }
  if (std::isnan(s.rr_derivative)) return std::nullopt;
  return s.rr_derivative;
}

BeatTemplateEstimator::Fit BeatTemplateEstimator::FitCandidate(const Candidate& c) const {
  Fit fit;
  const double t_n = samples_.back().t;
  const int n = c.order + 2;  // baseline polynomial (order + 1 terms) and the template
  Eigen::Matrix4d A4 = Eigen::Matrix4d::Zero();
  Eigen::Vector4d rhs4 = Eigen::Vector4d::Zero();
  int used = 0;
  for (auto it = samples_.rbegin(); it != samples_.rend(); ++it) {
    const double u = it->t - t_n;
    if (u < -4.0 * c.window_s) break;
    if (it->weight == 0) continue;  // a suspected outlier
    const auto T = SampleTemplate(*it);
    if (!T) continue;
    const double w = std::exp(u / c.window_s);
    Eigen::Vector4d phi = Eigen::Vector4d::Zero();
    phi(0) = 1.0;
    if (c.order >= 1) phi(1) = u;
    if (c.order >= 2) phi(2) = u * u;
    phi(n - 1) = *T;
    A4.noalias() += w * phi * phi.transpose();
    rhs4.noalias() += w * it->y * phi;
    ++used;
  }
  if (used < n + 2) return fit;
  Eigen::MatrixXd A = A4.topLeftCorner(n, n);
  Eigen::VectorXd rhs = rhs4.head(n);
  // Ridge: the amplitude stays near 1 unless the data say otherwise.
  const double ridge = config_.amplitude_prior * A.trace() / n;
  A(n - 1, n - 1) += ridge;
  rhs(n - 1) += ridge;
  const Eigen::VectorXd x = A.ldlt().solve(rhs);
  if (!x.allFinite()) return fit;
  fit.t0 = t_n;
  fit.a = x(0);
  fit.b = c.order >= 1 ? x(1) : 0.0;
  fit.c = c.order >= 2 ? x(2) : 0.0;
  fit.s = x(n - 1);
  if (config_.rr_infer_sd_s > 0 && !r_waves_.empty() && t_n > r_waves_.back()) {
    // This beat's RR, from how its samples so far deviate along the template's RR slope.
    double sgg = 0, srg = 0;
    for (auto it = samples_.rbegin(); it != samples_.rend() && it->t > r_waves_.back(); ++it) {
      if (it->weight == 0) continue;
      const auto T = SampleTemplate(*it);
      const auto dT = SampleRrDerivative(*it);
      if (!T || !dT) continue;
      const double g = fit.s * *dT;
      const double r = it->y - fit.Baseline(it->t) - fit.s * *T;
      sgg += g * g;
      srg += r * g;
    }
    const double lambda = std::pow(config_.rr_infer_noise_mm / config_.rr_infer_sd_s, 2);
    fit.rr_shift = std::clamp(srg / (sgg + lambda), -0.3 * rr_->predicted, 0.3 * rr_->predicted);
  }
  // The newest samples' residual: this beat's deviation from the template, which persists
  // for a while (the deviation is smooth over the beat). Its level and slope, by a line
  // through the residuals of the last residual_window_s (at least three samples).
  double sw = 0, st = 0, sr = 0, stt = 0, str = 0;
  int count = 0;
  for (auto it = samples_.rbegin(); it != samples_.rend(); ++it) {
    if (t_n - it->t > config_.residual_window_s && count >= 3) break;
    if (it->weight == 0) continue;
    const double r = it->y - fit.Baseline(it->t) -
                     fit.s * (fit.rr_shift != 0 ? TemplateAt(it->t, fit.rr_shift) : SampleTemplate(*it)).value_or(0.0);
    const double u = it->t - t_n;
    sw += 1;
    st += u;
    sr += r;
    stt += u * u;
    str += u * r;
    ++count;
  }
  if (count > 0) {
    const double det = sw * stt - st * st;
    fit.residual_slope = (config_.residual_slope && count >= 3 && det > 1e-15) ? (sw * str - st * sr) / det : 0.0;
    fit.residual = (sr - fit.residual_slope * st) / sw;  // the line's value at t_n
  }
  fit.valid = true;
  return fit;
}

}  // namespace beatsync::motion
