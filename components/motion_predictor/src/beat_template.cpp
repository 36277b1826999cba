#include "beatsync/motion_predictor/beat_template.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace beatsync::motion {

namespace {
constexpr double kScoreWeight = 0.02;  // EMA weight of a new forecast error (about 50 samples)
}  // namespace

void BeatTemplateConfig::Describe(config::Schema<BeatTemplateConfig>& s) {
  s.Field("bin_s", &BeatTemplateConfig::bin_s, "template resolution, s", config::InRange(0.0005, 0.05));
  s.Field("max_beat_s", &BeatTemplateConfig::max_beat_s, "longest beat covered, s", config::InRange(0.5, 4.0));
  s.Field("local_degree", &BeatTemplateConfig::local_degree,
          "template per bin: local polynomial fit of this degree (0: kernel mean)", config::IntInRange(0, 2));
  s.Field("kernel_spacings", &BeatTemplateConfig::kernel_spacings,
          "kernel half width, in sample spacings of the learned beat", config::InRange(0.1, 5.0));
  s.Field("rr_slope_prior_s", &BeatTemplateConfig::rr_slope_prior_s,
          "each bin also learns its slope on the beat's RR, with this ridge, s (0: no RR term)",
          config::InRange(0.0, 1.0));
  s.Field("rr_infer_sd_s", &BeatTemplateConfig::rr_infer_sd_s,
          "the open beat's RR is inferred from its samples so far: prior sd of its deviation from the predicted RR, s "
          "(0: the predicted RR)",
          config::InRange(0.0, 1.0));
  s.Field("rr_infer_noise_mm", &BeatTemplateConfig::rr_infer_noise_mm,
          "... the measurement noise sd that inference assumes, mm", config::InRange(1e-6, 10.0));
  s.Field("forgetting", &BeatTemplateConfig::forgetting, "weight of the old template per learned beat",
          config::InRange(0.0, 0.99));
  s.Field("flat_window_s", &BeatTemplateConfig::flat_window_s,
          "time constant of the fit with a constant baseline, s", config::InRange(0.05, 5.0));
  s.Field("trend_window_s", &BeatTemplateConfig::trend_window_s, "time constant of the fit with a linear baseline, s",
          config::InRange(0.02, 5.0));
  s.Field("amplitude_prior", &BeatTemplateConfig::amplitude_prior, "ridge pulling the amplitude towards 1",
          config::InRange(0.0, 100.0));
  s.Field("residual_time_s", &BeatTemplateConfig::residual_time_s,
          "decay time of the newest residual carried forward, s (0: none)", config::InRange(0.0, 5.0));
  s.Field("residual_window_s", &BeatTemplateConfig::residual_window_s, "the newest residual is averaged over this, s",
          config::InRange(0.0, 1.0));
  s.Field("residual_slope", &BeatTemplateConfig::residual_slope, "carry the residual's slope forward too");
  s.Field("residual_hold_s", &BeatTemplateConfig::residual_hold_s,
          "decay time of the held-residual variant of each fit, s (0: no such variants)", config::InRange(0.0, 10.0));
  s.Field("score_filter_s", &BeatTemplateConfig::score_filter_s,
          "forecast errors are low-passed over this before they are compared, s (0: raw)", config::InRange(0.0, 1.0));
  s.Field("blend_start", &BeatTemplateConfig::blend_start,
          "fraction of the beat where the R-locked template starts handing over to the next-R-locked one",
          config::InRange(0.0, 1.0));
  s.Field("blend_end", &BeatTemplateConfig::blend_end, "... and where the hand-over is complete",
          config::InRange(0.0, 1.0));
  s.Field("score_lead_s", &BeatTemplateConfig::score_lead_s,
          "the fits compete on forecasts this far ahead, s (about the sensor delay)", config::InRange(0.0, 1.0));
  s.Field("min_beats", &BeatTemplateConfig::min_beats, "beats learned before the estimate is ready",
          [](const int& b) { return (b >= 1 && b <= 50) ? std::string() : std::string("must be in [1, 50]"); });
  s.Field("rr_min_s", &BeatTemplateConfig::rr_min_s, "shortest accepted R-R interval, s", config::InRange(0.1, 1.0));
  s.Field("rr_max_s", &BeatTemplateConfig::rr_max_s, "longest accepted R-R interval, s", config::InRange(0.5, 5.0));
  s.Check("blend_end", [](const BeatTemplateConfig& c) {
    return c.blend_end > c.blend_start ? std::string() : std::string("must be greater than blend_start");
  });
}

BeatTemplateEstimator::BeatTemplateEstimator(const BeatTemplateConfig& config, std::unique_ptr<MotionEstimator> fallback)
    : config_(config), fallback_(std::move(fallback)) {
  candidates_.push_back({0, config.flat_window_s, config.residual_time_s, -1, {}, {}, 0.0, 0.0, 0.0, false});
  candidates_.push_back({1, config.trend_window_s, config.residual_time_s, -1, {}, {}, 0.0, 0.0, 0.0, false});
  if (config.residual_hold_s > 0) {
    // The same fits with the newest residual held longer: where the samples are fresh and
    // dense (a 257 Hz sonomicrometer 4 ms late), this beat's deviation persists over the whole
    // lead; where they are 100 ms old it has changed. The forecasts decide.
    candidates_.push_back({0, config.flat_window_s, config.residual_hold_s, 0, {}, {}, 0.0, 0.0, 0.0, false});
    candidates_.push_back({1, config.trend_window_s, config.residual_hold_s, 1, {}, {}, 0.0, 0.0, 0.0, false});
  }
  const std::size_t bins = static_cast<std::size_t>(std::ceil(config.max_beat_s / config.bin_s)) + 1;
  forward_.m.assign(bins, {0, 0, 0, 0, 0});
  forward_.my.assign(bins, {0, 0, 0});
  forward_.value.assign(bins, std::numeric_limits<double>::quiet_NaN());
  forward_.ma.assign(bins, {0, 0, 0});
  forward_.maa.assign(bins, 0.0);
  forward_.may.assign(bins, 0.0);
  forward_.rr_slope.assign(bins, 0.0);
  backward_ = forward_;
}

void BeatTemplateEstimator::AddWave(const EcgWaveEvent& wave) {
  if (fallback_) fallback_->AddWave(wave);
  if (wave.kind != EcgWaveKind::kQrs) return;
  const bool ending_learned = r_waves_.size() >= 2 && learned_until_ >= r_waves_[r_waves_.size() - 2];
  // The last R wave was another wave (a P wave): the beats end at this one instead. (Once a beat
  // ending there has been learned, it is too late: revisions come within 0.2 s plus the
  // detection latency, long before that.)
  const bool revise = wave.revises_previous && !r_waves_.empty() && !ending_learned;
  rr_.BeforeQrs(revise);  // the RR state from before the revised QRS (qrs_revision.hpp)
  if (revise) {
    r_waves_.pop_back();
    ++template_epoch_;
  }
  if (!r_waves_.empty()) {
    const double rr = wave.wave_time_s - r_waves_.back();
    if (rr < config_.rr_min_s) return;  // a double detection
    if (rr <= config_.rr_max_s) {
      RrState& st = *rr_;
      st.recent.push_back(rr);
      if (st.recent.size() > 4) st.recent.pop_front();
      double mean = 0;
      for (double r : st.recent) mean += r;
      mean /= static_cast<double>(st.recent.size());
      // The last interval carries the beat-to-beat correlation; the mean steadies it.
      st.predicted = 0.5 * rr + 0.5 * mean;
    }
  }
  r_waves_.push_back(wave.wave_time_s);
  ++template_epoch_;
  while (r_waves_.size() > 16) r_waves_.pop_front();
  LearnCompletedBeats();
  Refit();
}

void BeatTemplateEstimator::LearnCompletedBeats() {
  // A beat can be learned once both its R waves are known and the measurements up to half a
  // beat past its end have arrived (the baseline at each sample is a moving average centred
  // on it); measurements arrive after the sensor delay.
  if (samples_.empty()) return;
  for (std::size_t i = 0; i + 1 < r_waves_.size(); ++i) {
    const double r0 = r_waves_[i], r1 = r_waves_[i + 1];
    if (r0 <= learned_until_) continue;
    if (samples_.back().t < r1 + 0.5 * (r1 - r0)) break;
    if (r1 - r0 >= config_.rr_min_s && r1 - r0 <= config_.rr_max_s) LearnBeat(r0, r1);
    learned_until_ = r0;
  }
}

void BeatTemplateEstimator::AddMeasurement(const PoiSample& sample) {
  if (fallback_) fallback_->AddMeasurement(sample);
  if (!sample.valid) return;
  if (!samples_.empty() && sample.t_acquired_s <= samples_.back().t) return;
  const Sample s{sample.t_acquired_s, sample.value_mm, 0.0, ~std::uint64_t{0}};
  ScoreCandidates(s);
  samples_.push_back(s);
  const double keep = 3.0 * std::max(config_.max_beat_s, 4.0 * std::max(config_.flat_window_s, config_.trend_window_s));
  while (samples_.size() > 2 && samples_.front().t < sample.t_acquired_s - keep) samples_.pop_front();
  last_value_ = sample.value_mm;
  have_value_ = true;
  LearnCompletedBeats();
  Refit();
}

bool BeatTemplateEstimator::BeatAround(double t, double* r_k, double* r_next, double rr_shift) const {
  if (r_waves_.empty() || t < r_waves_.front()) return false;
  auto it = std::upper_bound(r_waves_.begin(), r_waves_.end(), t);
  *r_k = *(it - 1);
  if (it != r_waves_.end()) {
    *r_next = *it;
    return true;
  }
  if (rr_->predicted <= 0) return false;
  // Past the last detected R wave: later R waves come at the predicted RR.
  const double first = std::max(rr_->predicted + rr_shift, 0.5 * rr_->predicted);
  if (*r_k + first > t) {
    *r_next = *r_k + first;
    return true;
  }
  double r = *r_k + first;
  while (r + rr_->predicted <= t) r += rr_->predicted;
  *r_k = r;
  *r_next = r + rr_->predicted;
  return true;
}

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
  double r_k, r_next;
  if (!BeatAround(t, &r_k, &r_next, rr_shift)) return std::nullopt;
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
    const double h = 0.005;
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

void BeatTemplateEstimator::Refit() {
  if (beats_learned_ < 1 || samples_.empty()) return;
  for (Candidate& c : candidates_) {
    c.fit = c.shares_fit_of >= 0 ? candidates_[static_cast<std::size_t>(c.shares_fit_of)].fit : FitCandidate(c);
    if (!c.fit.valid) continue;
    c.history.push_back(c.fit);
    while (c.history.size() > 2 && c.history.front().t0 < c.fit.t0 - config_.score_lead_s - 1.0) c.history.pop_front();
  }
  fit_valid_ = false;
  for (const Candidate& c : candidates_) fit_valid_ = fit_valid_ || c.fit.valid;
}

void BeatTemplateEstimator::ScoreCandidates(const Sample& s) {
  // Each candidate's forecast of the new sample from its last fit: the online evidence of
  // which baseline model this heart needs (flat for a cam, a trend under breathing).
  for (Candidate& c : candidates_) {
    // The fit made when the newest sample was score_lead_s older than this one: the forecast
    // at the lead the estimator is used at (the sensor delay), not one step.
    const Fit* past = nullptr;
    for (auto it = c.history.rbegin(); it != c.history.rend(); ++it)
      if (it->t0 <= s.t - config_.score_lead_s) {
        past = &*it;
        break;
      }
    if (!past) continue;
    double e = s.y - EvaluateFit(*past, c.residual_time_s, s.t);
    if (config_.score_filter_s > 0) {
      // The loop the estimate feeds is a low-pass: a slow error is followed, a fast one is not.
      const double a = c.scored ? 1.0 - std::exp(-(s.t - c.error_t) / config_.score_filter_s) : 1.0;
      c.error_lp += a * (e - c.error_lp);
      e = c.error_lp;
    }
    c.error_t = s.t;
    c.error2 = c.scored ? (1.0 - kScoreWeight) * c.error2 + kScoreWeight * e * e : e * e;
    c.scored = true;
  }
}

double BeatTemplateEstimator::EvaluateFit(const Fit& f, double residual_time_s, double t) const {
  const double u = t - f.t0;
  const double decay = residual_time_s > 0 ? std::exp(-u / residual_time_s) : 0.0;
  return f.Baseline(t) + f.s * TemplateAt(t, f.rr_shift).value_or(0.0) + decay * (f.residual + f.residual_slope * u);
}

double BeatTemplateEstimator::Evaluate(double t) const {
  const Candidate* best = nullptr;
  for (const Candidate& c : candidates_)
    if (c.fit.valid && (!best || (c.scored && c.error2 < best->error2))) best = &c;
  return best ? EvaluateFit(best->fit, best->residual_time_s, t) : last_value_;
}

void BeatTemplateEstimator::Advance(double t_now, double dt) {
  // Without an R wave for two predicted beats the phase is unknown: hand over to the fallback.
  ecg_lost_ = r_waves_.empty() || rr_->predicted <= 0 || t_now - r_waves_.back() > 2.0 * rr_->predicted + 0.3;
  if (fallback_) fallback_->Advance(t_now, dt);
}

double BeatTemplateEstimator::EstimateAt(double t_target) const {
  if (TemplateReady()) return Evaluate(t_target);
  if (fallback_) return fallback_->EstimateAt(t_target);
  return have_value_ ? last_value_ : 0.0;
}

}  // namespace beatsync::motion
