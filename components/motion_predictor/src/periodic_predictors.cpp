#include "beatsync/motion_predictor/periodic_predictors.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace beatsync::motion {

std::optional<double> PreviousMotionPredictor::Predict(double t_target_s) const {
  if (history_.empty() || period_s_ <= 0) return std::nullopt;
  const double ahead = t_target_s - history_.newest_time();
  const double cycles = std::max(1.0, std::ceil(ahead / period_s_ - 1e-9));
  return history_.At(t_target_s - cycles * period_s_);
}

void PreviousCycleOptions::Describe(config::Schema<PreviousCycleOptions>& s) {
  s.Field("period_s", &PreviousCycleOptions::period_s, "constant heartbeat period N, s", config::InRange(0.2, 3.0));
  s.Field("order", &PreviousCycleOptions::order, "order r of the offset correction",
          [](const int& r) { return (r >= 1 && r <= 20) ? std::string() : std::string("must be in [1, 20]"); });
  s.Field("horizon_steps", &PreviousCycleOptions::horizon_steps, "correction horizon T, control periods",
          [](const int& t) { return (t >= 1 && t <= 10000) ? std::string() : std::string("must be in [1, 10000]"); });
  s.Field("breathing_cutoff_hz", &PreviousCycleOptions::breathing_cutoff_hz,
          "low-pass splitting breathing off (0: no split)", config::InRange(0.0, 5.0));
}

double PreviousCyclePredictor::Biquad::Step(double x) {
  const double y = b0 * x + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
  x2 = x1;
  x1 = x;
  y2 = y1;
  y1 = y;
  return y;
}

void PreviousCyclePredictor::Observe(double t_s, double value_mm) {
  if (options_.breathing_cutoff_hz <= 0) {
    history_.Add(t_s, value_mm);
    return;
  }
  if (!low_designed_) {
    if (history_.empty() && last_t_ == 0) {
      // The first sample: start the filter at rest on it.
      last_t_ = t_s;
      low_.x1 = low_.x2 = low_.y1 = low_.y2 = value_mm;
      breathing_ = value_mm;
      history_.Add(t_s, 0.0);
      return;
    }
    // Bilinear Butterworth, prewarped, at the sample spacing of the stream.
    const double fs = 1.0 / std::max(t_s - last_t_, 1e-6);
    const double k = std::tan(std::numbers::pi * options_.breathing_cutoff_hz / fs);
    const double norm = 1.0 / (1.0 + std::sqrt(2.0) * k + k * k);
    low_.b0 = k * k * norm;
    low_.b1 = 2.0 * low_.b0;
    low_.b2 = low_.b0;
    low_.a1 = 2.0 * (k * k - 1.0) * norm;
    low_.a2 = (1.0 - std::sqrt(2.0) * k + k * k) * norm;
    low_designed_ = true;
  }
  last_t_ = t_s;
  breathing_ = low_.Step(value_mm);
  history_.Add(t_s, value_mm - breathing_);
}

double PreviousCyclePredictor::Correction(double m, double horizon, int order) {
  if (m >= horizon) return 0.0;
  return 1.0 - std::pow(std::max(m, 0.0) / horizon, order);
}

std::optional<double> PreviousCyclePredictor::Predict(double t_target_s, double dt) const {
  if (history_.empty() || period_s_ <= 0) return std::nullopt;
  const double k = history_.newest_time();
  const auto y_k = history_.At(k);
  const auto y_k_prev = history_.At(k - period_s_);
  if (!y_k || !y_k_prev) return std::nullopt;
  const double y_err = *y_k - *y_k_prev;                       // eq. 1
  const double ahead = std::max(0.0, t_target_s - k);
  const double lookback = period_s_ * std::max(1.0, std::ceil(ahead / period_s_ - 1e-9));
  const auto y_pr = history_.At(t_target_s - lookback);       // y[k + m - N]
  if (!y_pr) return std::nullopt;
  const double m = ahead / dt;
  const double heartbeat = *y_pr + Correction(m, options_.horizon_steps, options_.order) * y_err;  // eq. 2-3
  return options_.breathing_cutoff_hz > 0 ? heartbeat + breathing_ : heartbeat;
}

void EcgPeriodOptions::Describe(config::Schema<EcgPeriodOptions>& s) {
  s.Field("min_period_s", &EcgPeriodOptions::min_period_s, "lower bound on the period, s", config::InRange(0.2, 2.0));
  s.Field("max_period_s", &EcgPeriodOptions::max_period_s, "upper bound on the period, s", config::InRange(0.3, 3.0));
  s.Field("missed_ratio", &EcgPeriodOptions::missed_ratio, "interval/period ratio that means a missed wave",
          config::InRange(1.2, 3.0));
  s.Check("max_period_s", [](const EcgPeriodOptions& o) {
    return o.max_period_s > o.min_period_s ? std::string() : std::string("must be greater than min_period_s");
  });
}

void EcgPeriodEstimator::AddWave(const EcgWaveEvent& wave) {
  ++waves_;
  // A wave older than the last of its kind (a beat filled from a second lead, decided late)
  // would make a negative interval: ignored.
  const Last& seen = LastOf(wave.kind);
  if (!wave.revises_previous && seen.have && wave.wave_time_s <= seen.time) return;
  if (wave.kind == EcgWaveKind::kQrs) qrs_.BeforeQrs(wave.revises_previous);  // a revision forgets the QRS it replaces
  Last& last = LastOf(wave.kind);
  if (last.have) {
    double interval = wave.wave_time_s - last.time;
    // A wave missed in between: the interval spans two periods.
    if (interval > options_.missed_ratio * period_s_) interval *= 0.5;
    if (interval >= options_.min_period_s && interval <= options_.max_period_s) last.period = interval;
  }
  last.time = wave.wave_time_s;
  last.have = true;
  double sum = 0;
  int n = 0;
  for (const Last* l : {&last_[0], &*qrs_, &last_[1]})
    if (l->period > 0) {
      sum += l->period;
      ++n;
    }
  if (n > 0) period_s_ = std::clamp(sum / n, options_.min_period_s, options_.max_period_s);
}

std::optional<double> DelayedPoiReconstructor::PoiAt(double t_s, double distance_mm) const {
  const auto robot = robot_.At(t_s);
  if (!robot) return std::nullopt;
  return *robot - distance_mm;
}

}  // namespace beatsync::motion
