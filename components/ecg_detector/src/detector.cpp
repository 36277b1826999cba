#include "beatsync/ecg_detector/detector.hpp"
#include "detector_scales.hpp"

#include <algorithm>
#include <cmath>

namespace beatsync::ecg {

using namespace detail;


void DetectorOptions::Describe(config::Schema<DetectorOptions>& s) {
  s.Field("refractory_s", &DetectorOptions::refractory_s, "minimum QRS-to-QRS interval, s", config::InRange(0.1, 0.4));
  s.Field("pair_window_s", &DetectorOptions::pair_window_s, "max time between a QRS pair's maxima, s",
          config::InRange(0.03, 0.3));
  s.Field("threshold_fraction", &DetectorOptions::threshold_fraction, "threshold between noise and signal level",
          config::InRange(0.05, 0.9));
  s.Field("partner_fraction", &DetectorOptions::partner_fraction,
          "a QRS pair's weaker maximum needs this fraction of the threshold", config::InRange(0.1, 1.0));
  s.Field("lone_fraction", &DetectorOptions::lone_fraction,
          "... or this fraction of the strong one (a nearly monophasic QRS; 0: off)", config::InRange(0.0, 1.0));
  s.Field("lone_strength", &DetectorOptions::lone_strength,
          "... when the strong one is this many times the signal level", config::InRange(0.0, 10.0));
  s.Field("level_adaptation", &DetectorOptions::level_adaptation, "EMA weight of a new peak",
          config::InRange(0.01, 0.9));
  s.Field("t_wave_window_s", &DetectorOptions::t_wave_window_s, "a candidate this soon after a QRS may be a T wave",
          config::InRange(0.2, 0.6));
  s.Field("t_wave_slope_ratio", &DetectorOptions::t_wave_slope_ratio, "T wave if its slope is below this fraction",
          config::InRange(0.1, 1.0));
  s.Field("searchback_rr", &DetectorOptions::searchback_rr, "search back after this many RR intervals",
          config::InRange(1.1, 3.0));
  s.Field("searchback_threshold", &DetectorOptions::searchback_threshold, "search-back threshold fraction",
          config::InRange(0.1, 1.0));
  s.Field("slow_ratio", &DetectorOptions::slow_ratio,
          "hold a candidate slower than this (fine- over QRS-scale slope) in case a faster one follows",
          config::InRange(0.0, 5.0));
  s.Field("small_fraction", &DetectorOptions::small_fraction,
          "hold a candidate smaller than this fraction of the signal level", config::InRange(0.0, 1.0));
  s.Field("slow_hold_s", &DetectorOptions::slow_hold_s, "how long a slow or small candidate is held, s",
          config::InRange(0.0, 0.5));
  s.Field("replace_ratio", &DetectorOptions::replace_ratio, "a held candidate is replaced by one this many times faster",
          config::InRange(1.0, 10.0));
  s.Field("early_rr", &DetectorOptions::early_rr,
          "hold a candidate earlier than this fraction of RR; a later one nearer the expected beat replaces it (0: off)",
          config::InRange(0.0, 1.0));
  s.Field("regular_spread", &DetectorOptions::regular_spread,
          "the rhythm is regular when the last 8 RR lie within this fraction of their mean", config::InRange(0.0, 2.0));
  s.Field("on_time_amplitude", &DetectorOptions::on_time_amplitude,
          "a later pair replacing an early one must be this large relative to it", config::InRange(0.0, 5.0));
  s.Field("on_time_slope", &DetectorOptions::on_time_slope,
          "... and this steep at the fine scale relative to it", config::InRange(0.0, 5.0));
  s.Field("replace_amplitude", &DetectorOptions::replace_amplitude,
          "a held candidate is replaced by one this many times larger", config::InRange(1.0, 10.0));
  s.Field("revise_amplitude", &DetectorOptions::revise_amplitude,
          "a pair this many times larger inside the refractory period revises the QRS just reported (0: off)",
          config::InRange(0.0, 10.0));
  s.Field("revise_slope", &DetectorOptions::revise_slope, "... when it is also this many times steeper at the fine scale",
          config::InRange(0.0, 10.0));
  s.Field("detect_p_and_t", &DetectorOptions::detect_p_and_t, "also detect P and T waves");
  s.Field("pt_threshold_fraction", &DetectorOptions::pt_threshold_fraction,
          "P/T pairs must exceed this fraction of their running level", config::InRange(0.05, 1.0));
}

double EcgDetector::Pair::amplitude() const { return std::max(std::fabs(a.value), std::fabs(b.value)); }

EcgDetector::EcgDetector(double sample_rate_hz, const DetectorOptions& options)
    : options_(options), input_rate_(sample_rate_hz) {}

void EcgDetector::Push(const float* samples, std::size_t n, double t_first_s, std::vector<EcgWaveEvent>* out) {
  for (std::size_t i = 0; i < n; ++i) PushSample(samples[i], t_first_s + static_cast<double>(i) / input_rate_, out);
}

void EcgDetector::PushSample(double value, double t_s, std::vector<EcgWaveEvent>* out) {
  if (!started_) {
    started_ = true;
    wt_.Prime(value);
    learn_until_ = t_s + kLearnS;
  }
  current_input_t_ = t_s;  // the detection time of whatever this sample decides
  resampler_.Push(value, t_s, [&](double x, double t_internal) { ProcessInternal(x, t_internal, out); });
}

void EcgDetector::ProcessInternal(double x, double t_internal, std::vector<EcgWaveEvent>* out) {
  const auto w = wt_.Push(x);
  ++n_;
  history_.push_back(w);
  history_t_.push_back(t_internal);
  while (history_t_.size() > 2 && history_t_.front() < t_internal - kHistoryS) {
    history_.pop_front();
    history_t_.pop_front();
  }
  const double w4 = w[kQrsScale - 1];
  const double delay4 = DyadicWaveletTransform::DelaySamples(kQrsScale) / kInternalRateHz;
  const double signal_now = t_internal - delay4;  // the latest time W_{2^4} describes
  // A modulus maximum of W_{2^4} one sample ago.
  const std::optional<double> w4_max = maxima_tracker_.Push(w4);
  if (learning_) {
    learn_max_ = std::max(learn_max_, std::fabs(w4));
    // Keep the learning period's maxima, to detect its beats once the levels are known.
    if (w4_max) learning_maxima_.push_back({signal_now - 1.0 / kInternalRateHz, *w4_max, n_ - 1});
    if (t_internal >= learn_until_) {
      learning_ = false;
      signal_level_ = 0.6 * learn_max_;
      noise_level_ = 0.05 * learn_max_;
      // The beats of the learning period, decided now (late, but not lost).
      for (const Maximum& m : learning_maxima_) OnMaximum(m, signal_now, out);
      learning_maxima_.clear();
    }
  } else if (w4_max) {
    OnMaximum({signal_now - 1.0 / kInternalRateHz, *w4_max, n_ - 1}, signal_now, out);
  }
  if (!learning_) {
    if (held_ && signal_now > held_until_) {
      // Nothing faster came: the slow candidate was the QRS.
      const Pair p = *held_;
      held_.reset();
      AcceptQrs(p, signal_now, false, out);
    }
    if (!held_) SearchBack(signal_now, out);
    if (options_.detect_p_and_t && t_window_end_ > 0 && signal_now > t_window_end_) CloseTWindow(signal_now, out);
    if (options_.detect_p_and_t && !p_found_ && p_window_end_ > 0 && signal_now > p_window_end_) ClosePWindow(out);
  }
  while (!maxima_.empty() && maxima_.front().t < signal_now - kHistoryS + 0.5) maxima_.pop_front();
}

}  // namespace beatsync::ecg
