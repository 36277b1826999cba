#include "beatsync/motion_predictor/beat_template.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace beatsync::motion {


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
  s.Field("outlier_gate_sd", &BeatTemplateConfig::outlier_gate_sd,
          "a sample whose innovation (against the estimate before it came) exceeds this many robust sd is left "
          "out of the fits unless the next sample deviates the same way (0: no gate)",
          config::InRange(0.0, 100.0));
  s.Field("rr_min_s", &BeatTemplateConfig::rr_min_s, "shortest accepted R-R interval, s", config::InRange(0.1, 1.0));
  s.Field("rr_max_s", &BeatTemplateConfig::rr_max_s, "longest accepted R-R interval, s", config::InRange(0.5, 5.0));
  s.Field("overdue_latency_beats", &BeatTemplateConfig::overdue_latency_beats,
          "an undetected R wave is placed no earlier than now minus the longest detection latency of this many recent "
          "QRS (0: at the predicted RR however late)",
          config::InRange(0, 10000));
  s.Enum("overdue_forecast", &BeatTemplateConfig::overdue_forecast,
         "while the R wave is overdue: lower, the lower of the forecasts with the R wave at the latency bound and "
         "at the predicted RR (away from the tissue); latest, the bound's alone",
         {{"lower", BeatTemplateConfig::OverdueForecast::kLower}, {"latest", BeatTemplateConfig::OverdueForecast::kLatest}});
  s.Check("blend_end", [](const BeatTemplateConfig& c) {
    return c.blend_end > c.blend_start ? std::string() : std::string("must be greater than blend_start");
  });
}

BeatTemplateEstimator::BeatTemplateEstimator(const BeatTemplateConfig& config, std::unique_ptr<MotionEstimator> fallback)
    : config_(config),
      fallback_(std::move(fallback)),
      qrs_latency_(static_cast<std::size_t>(std::max(0, config.overdue_latency_beats))) {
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
  qrs_latency_.Add(wave);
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
  Sample s{sample.t_acquired_s, sample.value_mm};
  if (Gate(s)) ScoreCandidates(s);
  samples_.push_back(s);
  const double keep = 3.0 * std::max(config_.max_beat_s, 4.0 * std::max(config_.flat_window_s, config_.trend_window_s));
  while (samples_.size() > 2 && samples_.front().t < sample.t_acquired_s - keep) samples_.pop_front();
  last_value_ = sample.value_mm;
  have_value_ = true;
  LearnCompletedBeats();
  Refit();
}

bool BeatTemplateEstimator::Gate(Sample& s) {
  // One imaging sample off by 0.8 mm on the ejection stroke, carried forward with the residual's
  // slope and the short trend fit, moved the forecast 170 ms ahead by 3 mm. A lone outlier is
  // left out of the fits; a real change shows in the next sample too, which restores both.
  if (config_.outlier_gate_sd <= 0 || !TemplateReady()) return true;
  const double z = s.y - Evaluate(s.t);
  s.innovation = z;
  constexpr std::size_t kFirst = 20;
  constexpr double kWeight = 0.01;  // EMA weight of a new squared innovation (about 100 samples)
  if (first_innovations_.size() < kFirst) {
    first_innovations_.push_back(std::fabs(z));
    if (first_innovations_.size() == kFirst) {
      std::vector<double> a = first_innovations_;
      std::nth_element(a.begin(), a.begin() + kFirst / 2, a.end());
      innovation_var_ = std::pow(1.4826 * a[kFirst / 2], 2);
    }
    return true;
  }
  const double bound = config_.outlier_gate_sd * std::sqrt(innovation_var_);
  innovation_var_ += kWeight * (std::min(z * z, bound * bound) - innovation_var_);
  if (std::fabs(z) <= bound) return true;
  Sample* previous = samples_.empty() ? nullptr : &samples_.back();
  if (previous && previous->weight == 0 && previous->innovation * z > 0) {
    previous->weight = 1;  // two in a row, the same way: the heart did it
    return true;
  }
  s.weight = 0;
  return false;
}

double BeatTemplateEstimator::Evaluate(double t) const {
  const Candidate* best = nullptr;
  for (const Candidate& c : candidates_)
    if (c.fit.valid && (!best || (c.scored && c.error2 < best->error2))) best = &c;
  return best ? EvaluateFit(best->fit, best->residual_time_s, t) : last_value_;
}

void BeatTemplateEstimator::Advance(double t_now, double dt) {
  now_ = t_now;
  // The latency bound moves the open beat's R wave once it passes where BeatAround would put it
  // for any RR shift in use: the fits' own, 0 (the cached sample values) and the derivative's
  // step. While it does, the open beat's end moves with now and cached template values change.
  double earliest_shift = -kRrDerivativeStepS;
  for (const Candidate& c : candidates_)
    if (c.fit.valid) earliest_shift = std::min(earliest_shift, c.fit.rr_shift);
  const bool overdue =
      !r_waves_.empty() && rr_->predicted > 0 &&
      EarliestUndetectedR() > r_waves_.back() + std::max(rr_->predicted + earliest_shift, 0.5 * rr_->predicted);
  if (overdue || overdue != r_overdue_) ++template_epoch_;
  r_overdue_ = overdue;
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
