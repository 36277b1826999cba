// beatsync's own estimator: an ECG-locked beat template fused with the delayed measurements at
// their acquisition times.
//
// The ECG's R wave precedes the motion it triggers by the electromechanical delay (150-200 ms,
// paper 002 sec. II-C), so the beat a measurement belongs to, and where in that beat it lies,
// is known from the detected R waves, not guessed from the motion. Each measurement y_i taken
// between R_k and R_k+1 has
//   tau_i   = t_i - R_k        (time since the R wave: systole is locked to it), and
//   sigma_i = R_k+1 - t_i      (time to the next R wave: late diastole and the atrial kick are).
// Two templates are learned online from completed beats, F(tau) and G(sigma), each per 5 ms
// bin a local quadratic fit of the beat-detrended measurements around it, exponentially
// forgotten from beat to beat (a mean would flatten the ejection stroke between 20 Hz frames);
// the template value at t blends them by the position in the beat (F early, G late), so a longer
// or shorter beat stretches diastole, not systole, as physiology does. Each bin also learns how
// its value changes with the beat's RR (a second regressor of its local fit, ridge
// rr_slope_prior_s), so the templates follow a stroke whose timing depends on the RR.
//
// While a beat is open (its next R wave not yet detected) its RR is the predicted one, moved
// by what the beat's samples so far say: the least-squares shift of the RR along the template's
// derivative in RR, with a prior (rr_infer_sd_s against rr_infer_noise_mm). A stroke that runs
// long tells that the beat will.
//
// At each new measurement a weighted least-squares fit over the recent samples gives
//   y(t) ~ a + b (t - t_n) + s T(t) + r exp(-(t - t_n) / tau_r)
// (the baseline, with the breathing trend; this beat's amplitude s; and r, the newest samples'
// residual, this beat's own deviation from the template, decaying). Two baselines compete, a
// constant one with a window of several beats (3 s: the amplitude and level are estimated
// over them) and a linear one with a short window (0.15 s: it follows breathing); the one whose
// recent forecasts of each new sample were better is used. Each also has a variant that holds
// the residual longer (residual_hold_s): where the samples are fresh and dense (a 257 Hz
// sonomicrometer 4 ms late) this beat's deviation persists over the whole lead, where they are
// 100 ms old it does not. The forecasts are made score_lead_s ahead (the sensor's delay) and
// compared after a low-pass (score_filter_s): the tracking loop the estimate feeds follows a
// slow error and filters a fast one. The estimate at any target time,
// now or over the horizon, is the fit evaluated there, with the R waves not yet detected placed
// at the predicted RR, but never earlier than the detector's latency allows (an R wave that
// was due and has not been detected is late: the open beat's diastole is stretched, as it is
// in the heart, instead of forecasting a systole nobody has seen begin; overdue_latency_beats).
// Nothing is interpolated, so there is no upsampling delay.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "beatsync/common/config.hpp"
#include "beatsync/common/ecg_wave.hpp"
#include "beatsync/common/qrs_revision.hpp"
#include "beatsync/motion_predictor/estimator.hpp"

namespace beatsync::motion {

struct BeatTemplateConfig {
  double bin_s = 0.005;              // template resolution
  double max_beat_s = 2.0;           // longest beat the templates cover
  double forgetting = 0.85;          // weight of the old template when a beat is learned
  int local_degree = 2;              // template per bin: local polynomial of this degree (0: kernel mean)
  double kernel_spacings = 1.5;      // kernel half-width, in sample spacings of the learned beat
  double rr_slope_prior_s = 0.01;    // each bin also learns its value's slope on the beat's RR, this ridge, s (0: not)
  double rr_infer_sd_s = 0.001;      // this beat's RR is inferred from its samples so far, prior sd, s (0: not)
  double rr_infer_noise_mm = 0.05;   // ... the samples' noise it assumes
  double flat_window_s = 3.0;        // weight time constant of the fit with a constant baseline
  double trend_window_s = 0.15;      // weight time constant of the fit with a linear baseline
  double amplitude_prior = 0.05;     // ridge pulling the amplitude s towards 1
  double residual_time_s = 0.1;      // the newest residual is carried forward with this decay time
  double residual_window_s = 0.008;  // ... fitted by a line over the samples this recent (>= 3)
  bool residual_slope = true;        // ... level and slope (false: level only)
  double residual_hold_s = 0.3;      // decay time of the held-residual variants of each fit (0: none)
  double blend_start = 0.45;         // fraction of the beat where the R-locked template starts handing over
  double blend_end = 0.85;           // ... to the next-R-locked one, complete here
  double score_lead_s = 0.1;         // the fits compete on forecasts this far ahead
  double score_filter_s = 0.016;     // ... on their errors low-passed over this (0: raw)
  int min_beats = 3;                 // beats learned before the estimate counts as ready
  double outlier_gate_sd = 0.0;      // a sample this many robust sd off the forecast is left out of the fits, unless the next one confirms it (0: off)
  double rr_min_s = 0.25;            // R-R intervals outside these bounds are ignored
  double rr_max_s = 2.5;
  // An R wave not yet detected cannot lie earlier than now minus the longest detection latency
  // of this many recent QRS, or it would have been: the open beat is stretched to that bound
  // (0: the R wave stays at the predicted RR however late it is).
  int overdue_latency_beats = 64;
  // While the R wave is overdue it may be late, or it may have come undetected (a detector that
  // stopped): kLower forecasts the lower of the two (the R wave at the latency bound, and at
  // the predicted RR), the side away from the tissue (tool - POI > 0 is past it); kLatest the
  // bound's alone.
  enum class OverdueForecast { kLatest, kLower };
  OverdueForecast overdue_forecast = OverdueForecast::kLower;
  static void Describe(config::Schema<BeatTemplateConfig>& s);
};

class BeatTemplateEstimator final : public MotionEstimator {
 public:
  // `fallback` (may be null) answers until the templates are ready: at start-up, and when
  // the ECG stops (no R wave for two predicted beats).
  BeatTemplateEstimator(const BeatTemplateConfig& config, std::unique_ptr<MotionEstimator> fallback = nullptr);
  std::string name() const override { return "ECG-template"; }
  void AddMeasurement(const PoiSample& sample) override;
  void AddWave(const EcgWaveEvent& wave) override;
  void Advance(double t_now, double dt) override;
  double EstimateAt(double t_target) const override;
  bool ready() const override { return TemplateReady() || (fallback_ && fallback_->ready()); }
  // The template (not the fallback) is answering.
  bool TemplateReady() const { return beats_learned_ >= config_.min_beats && fit_valid_ && !ecg_lost_; }

  // The learned template value at t (for tests and plots), if defined.
  std::optional<double> TemplateAt(double t) const { return TemplateAt(t, 0.0); }
  // ... with the open beat's (not yet detected) R wave moved by rr_shift.
  std::optional<double> TemplateAt(double t, double rr_shift) const;
  double predicted_rr() const { return rr_->predicted; }

 private:
  struct Sample {
    double t, y;
    // 0 while the sample is a suspected outlier (outlier_gate_sd): the fits leave it out.
    double weight = 1;
    double innovation = 0;  // y minus the estimate at t before the sample arrived
    // TemplateAt(t), cached until the templates or the R waves change (NaN: none).
    mutable double template_value = 0;
    mutable std::uint64_t template_epoch = ~std::uint64_t{0};
    // The template's derivative in the open beat's RR there, cached the same way (NaN: none).
    mutable double rr_derivative = 0;
    mutable std::uint64_t rr_derivative_epoch = ~std::uint64_t{0};
  };
  // The open beat's RR step of SampleRrDerivative's central difference, s.
  static constexpr double kRrDerivativeStepS = 0.005;
  std::optional<double> SampleTemplate(const Sample& s) const;
  std::optional<double> SampleRrDerivative(const Sample& s) const;
  std::uint64_t template_epoch_ = 0;  // bumped whenever TemplateAt could change
  // Per bin, the kernel-weighted moments of the samples around it (offsets u = dx / half
  // width): sum w u^k for k = 0..4 and sum w u^k y for k = 0..2, forgotten per beat; and the
  // template value there, a local polynomial fit of those (NaN where there are no samples).
  struct Accumulator {
    std::vector<std::array<double, 5>> m;
    std::vector<std::array<double, 3>> my;
    // With the beat's RR deviation a = RR - rr_ref as a regressor: sum w u^k a (k = 0..2),
    // sum w a^2 and sum w a y.
    std::vector<std::array<double, 3>> ma;
    std::vector<double> maa, may;
    std::vector<double> value;
    std::vector<double> rr_slope;  // d value / d RR (0 unless rr_slope_prior_s > 0)
  };
  void UpdateValues(Accumulator& a) const;
  // Beat boundaries around t: R_k <= t < R_k+1 (R_k+1 predicted if not yet detected).
  // latency_bound false: the open beat's R wave at the predicted RR however late (its on-time
  // forecast, overdue_forecast).
  bool BeatAround(double t, double* r_k, double* r_next, double rr_shift = 0.0, bool latency_bound = true) const;
  std::optional<double> TemplateAt(double t, double rr_shift, bool latency_bound) const;
  // The earliest time the open beat's R wave can still come, given that it has not been detected
  // by now (-inf with overdue_latency_beats 0 or before any QRS).
  double EarliestUndetectedR() const;
  double Blend(double tau, double rr) const;
  std::optional<double> Lookup(const Accumulator& a, double x, double rr) const;
  void LearnBeat(double r_k, double r_next);
  void LearnCompletedBeats();
  struct Fit {
    bool valid = false;
    double t0 = 0, a = 0, b = 0, c = 0, s = 1, residual = 0, residual_slope = 0, rr_shift = 0;
    double Baseline(double t) const { return a + b * (t - t0) + c * (t - t0) * (t - t0); }
  };
  struct Candidate {
    int order;
    double window_s;
    double residual_time_s;  // decay of the residual carried forward (0: none)
    int shares_fit_of;       // the candidate whose fit this one evaluates differently (-1: its own)
    Fit fit;
    std::deque<Fit> history;  // recent fits, for scoring forecasts at score_lead_s
    double error2 = 0;  // EMA of the squared (low-passed) forecast error of each new sample
    double error_lp = 0, error_t = 0;
    bool scored = false;
  };
  Fit FitCandidate(const Candidate& c) const;
  void Refit();
  void ScoreCandidates(const Sample& s);
  double EvaluateFit(const Fit& f, double residual_time_s, double t) const;
  double Evaluate(double t) const;

  BeatTemplateConfig config_;
  std::deque<double> r_waves_;     // detected R times, increasing
  // The recent RR intervals and the next one predicted: undone with the QRS the detector
  // revises (qrs_revision.hpp).
  struct RrState {
    std::deque<double> recent;
    double predicted = 0;
  };
  RevisableState<RrState> rr_;
  std::deque<Sample> samples_;     // recent measurements (a few beats)
  // The gate's scale: a robust running sd of the innovations (their first values' median
  // absolute deviation, then an average of the squares clipped at the gate).
  bool Gate(Sample& s);
  std::vector<double> first_innovations_;
  double innovation_var_ = 0;
  Accumulator forward_, backward_;
  int beats_learned_ = 0;
  double learned_until_ = -1e9;    // R wave up to which beats have been learned
  double rr_ref_ = 0;              // forgotten mean RR of the learned beats (the RR regressor's origin)
  std::vector<Candidate> candidates_;
  std::unique_ptr<MotionEstimator> fallback_;
  bool ecg_lost_ = false;
  bool fit_valid_ = false;
  QrsLatencyWindow qrs_latency_;   // how late the recent QRS were detected (overdue_latency_beats)
  double now_ = -std::numeric_limits<double>::infinity();  // the last Advance's time
  bool r_overdue_ = false;         // the latency bound moves the open beat's R wave (of some fit or cached value)
  double last_value_ = 0;
  bool have_value_ = false;
};

}  // namespace beatsync::motion
