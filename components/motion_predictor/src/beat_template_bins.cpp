// The template bins: learning each completed beat into them, and reading them back.
#include "beatsync/motion_predictor/beat_template.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace beatsync::motion {

double BeatTemplateEstimator::Blend(double tau, double rr) const {
  // Weight of the forward (R-locked) template: 1 up to blend_start of the beat, 0 from blend_end.
  const double p = tau / rr;
  if (p <= config_.blend_start) return 1.0;
  if (p >= config_.blend_end) return 0.0;
  return 0.5 + 0.5 * std::cos(std::numbers::pi * (p - config_.blend_start) / (config_.blend_end - config_.blend_start));
}

std::optional<double> BeatTemplateEstimator::Lookup(const Accumulator& a, double x, double rr) const {
  if (x < 0) return std::nullopt;
  const double pos = x / config_.bin_s;
  const std::size_t i = static_cast<std::size_t>(pos);
  if (i + 1 >= a.value.size()) return std::nullopt;
  const double f = pos - static_cast<double>(i);
  const double da = rr - rr_ref_;
  const double v0 = a.value[i] + a.rr_slope[i] * da, v1 = a.value[i + 1] + a.rr_slope[i + 1] * da;
  if (std::isnan(v0) && std::isnan(v1)) return std::nullopt;
  if (std::isnan(v0)) return v1;
  if (std::isnan(v1)) return v0;
  return (1.0 - f) * v0 + f * v1;
}

std::optional<double> BeatTemplateEstimator::TemplateAt(double t, double rr_shift) const {
  return TemplateAt(t, rr_shift, true);
}

std::optional<double> BeatTemplateEstimator::TemplateAt(double t, double rr_shift, bool latency_bound) const {
  double r_k, r_next;
  if (!BeatAround(t, &r_k, &r_next, rr_shift, latency_bound)) return std::nullopt;
  const double tau = t - r_k, sigma = r_next - t, rr = r_next - r_k;
  const double w = Blend(tau, rr);
  const auto f = Lookup(forward_, tau, rr);
  const auto g = Lookup(backward_, sigma, rr);
  if (f && g) return w * *f + (1.0 - w) * *g;
  if (f && w > 0.5) return *f;
  if (g && w <= 0.5) return *g;
  return f ? f : g;
}

void BeatTemplateEstimator::LearnBeat(double r_k, double r_next) {
  // Each sample's heartbeat part: the sample minus the mean over one beat centred on it. A
  // one-period average removes the periodic motion and keeps breathing and drift, so the
  // templates hold the heartbeat alone, continuous from one beat into the next.
  const double period = r_next - r_k;
  std::vector<std::pair<double, double>> beat;  // (t, heartbeat part)
  const std::size_t n = samples_.size();
  // The mean over [a, b] of the line through the samples (trapezoids): a count average of the
  // samples in the window is off by up to a sample's share of the peak-to-peak whenever the
  // window holds one sample more or less (20 samples a beat: 0.25 mm of 10 mm).
  auto window_mean = [&](double a, double b, std::size_t near) -> std::optional<double> {
    if (samples_.front().t > a || samples_.back().t < b) return std::nullopt;
    std::size_t i = near;
    while (i > 0 && samples_[i].t > a) --i;
    double area = 0;
    for (; i + 1 < n && samples_[i].t < b; ++i) {
      const Sample& p0 = samples_[i];
      const Sample& p1 = samples_[i + 1];
      const double lo = std::max(a, p0.t), hi = std::min(b, p1.t);
      if (hi <= lo) continue;
      const double span = p1.t - p0.t;
      if (span > 0.25 * period) return std::nullopt;  // a gap: no honest mean over it
      auto at = [&](double x) { return p0.y + (p1.y - p0.y) * (x - p0.t) / span; };
      area += 0.5 * (at(lo) + at(hi)) * (hi - lo);
    }
    return area / (b - a);
  };
  for (std::size_t i = 0; i < n; ++i) {
    const Sample& s = samples_[i];
    if (s.t < r_k) continue;
    if (s.t >= r_next) break;
    const auto mean = window_mean(s.t - 0.5 * period, s.t + 0.5 * period, i);
    if (!mean) continue;
    beat.emplace_back(s.t, s.y - *mean);
  }
  if (beat.size() < 4) return;
  for (auto* acc : {&forward_, &backward_}) {
    for (auto& m : acc->m)
      for (double& v : m) v *= config_.forgetting;
    for (auto& m : acc->my)
      for (double& v : m) v *= config_.forgetting;
    for (auto& m : acc->ma)
      for (double& v : m) v *= config_.forgetting;
    for (double& v : acc->maa) v *= config_.forgetting;
    for (double& v : acc->may) v *= config_.forgetting;
  }
  // The RR regressor's origin: the beats' forgotten mean RR (moved before this beat is added,
  // so that the origin stays where the moments are).
  rr_ref_ = beats_learned_ == 0 ? period : config_.forgetting * rr_ref_ + (1.0 - config_.forgetting) * period;
  const double da = period - rr_ref_;
  // Each sample spreads over the bins within the kernel's half width (triangular kernel).
  const double spacing = period / static_cast<double>(beat.size());
  const double half = std::max(config_.kernel_spacings * spacing, config_.bin_s);
  for (const auto& [t, v] : beat) {
    for (auto [acc, x] : {std::pair{&forward_, t - r_k}, std::pair{&backward_, r_next - t}}) {
      const long b_lo = static_cast<long>(std::floor((x - half) / config_.bin_s));
      const long b_hi = static_cast<long>(std::ceil((x + half) / config_.bin_s));
      for (long b = std::max(0L, b_lo); b <= b_hi && b < static_cast<long>(acc->m.size()); ++b) {
        const double u = (x - static_cast<double>(b) * config_.bin_s) / half;
        const double w = 1.0 - std::fabs(u);
        if (w <= 0) continue;
        const std::size_t bi = static_cast<std::size_t>(b);
        auto& m = acc->m[bi];
        auto& my = acc->my[bi];
        auto& ma = acc->ma[bi];
        double uk = 1;
        for (std::size_t k = 0; k < 5; ++k, uk *= u) {
          m[k] += w * uk;
          if (k < 3) {
            my[k] += w * uk * v;
            ma[k] += w * uk * da;
          }
        }
        acc->maa[bi] += w * da * da;
        acc->may[bi] += w * da * v;
      }
    }
  }
  UpdateValues(forward_);
  UpdateValues(backward_);
  ++template_epoch_;
  ++beats_learned_;
}

void BeatTemplateEstimator::UpdateValues(Accumulator& a) const {
  // The value at each bin: the intercept of a weighted polynomial fit of the samples around it
  // (degree 0: their kernel mean). A mean flattens a steep stroke sampled 50 ms apart; a local
  // parabola follows it. Where the samples do not pin the higher terms down (all on one side,
  // or too few), a lower degree answers. With rr_slope_prior_s, the beat's RR deviation is one
  // more regressor (ridge: as if the beats' RR spread that much more with no effect).
  const bool with_rr = config_.rr_slope_prior_s > 0;
  for (std::size_t i = 0; i < a.m.size(); ++i) {
    const auto& m = a.m[i];
    const auto& my = a.my[i];
    double v = std::numeric_limits<double>::quiet_NaN(), d = 0.0;
    if (m[0] > 1e-9) {
      v = my[0] / m[0];
      for (int degree = std::min(config_.local_degree, 2); degree >= (with_rr ? 0 : 1); --degree) {
        const int n = degree + 1, total = n + (with_rr ? 1 : 0);
        Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
        Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
        for (int r = 0; r < n; ++r) {
          rhs(r) = my[static_cast<std::size_t>(r)];
          for (int c = 0; c < n; ++c) A(r, c) = m[static_cast<std::size_t>(r + c)];
        }
        if (with_rr) {
          for (int r = 0; r < n; ++r) A(r, n) = A(n, r) = a.ma[i][static_cast<std::size_t>(r)];
          A(n, n) = a.maa[i] + m[0] * config_.rr_slope_prior_s * config_.rr_slope_prior_s;
          rhs(n) = a.may[i];
        }
        if (degree > 0) {
          // Well posed: the samples spread over the kernel (the smallest pivot against the weight).
          const Eigen::LDLT<Eigen::MatrixXd> poly(A.topLeftCorner(n, n));
          if (poly.info() != Eigen::Success || poly.vectorD().minCoeff() < 0.02 * m[0]) continue;
        }
        const Eigen::LDLT<Eigen::MatrixXd> ldlt(A.topLeftCorner(total, total));
        const Eigen::VectorXd x = ldlt.solve(rhs.head(total));
        if (!x.allFinite()) continue;
        v = x(0);
        if (with_rr) d = x(n);
        break;
      }
    }
    a.value[i] = v;
    a.rr_slope[i] = d;
  }
}

}  // namespace beatsync::motion
