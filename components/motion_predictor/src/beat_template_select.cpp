// The forecast-scored selector among the candidate fits.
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
  double beat = f.s * TemplateAt(t, f.rr_shift).value_or(0.0);
  if (r_overdue_ && config_.overdue_forecast == BeatTemplateConfig::OverdueForecast::kLower) {
    // Late, or come and not detected: never forecast above either (the tissue's side).
    if (const auto on_time = TemplateAt(t, f.rr_shift, false)) beat = std::min(beat, f.s * *on_time);
  }
  return f.Baseline(t) + beat + decay * (f.residual + f.residual_slope * u);
}

}  // namespace beatsync::motion
