// The QRS decision on the modulus-maxima pairs at W_{2^3}/W_{2^4} (paper 002 sec. II-D, after
// Bahoura 1997): thresholds, T-wave rejection, held candidates, revisions and search-back.
#include "beatsync/ecg_detector/detector.hpp"

#include <algorithm>
#include <cmath>

#include "detector_scales.hpp"

namespace beatsync::ecg {

using namespace detail;

void EcgDetector::OnMaximum(const Maximum& m, double now, std::vector<EcgWaveEvent>* out) {
  const double thr = threshold();
  if (options_.detect_p_and_t) DetectPT(m);
  if (std::fabs(m.value) >= 0.05 * thr) maxima_.push_back(m);
  if (std::fabs(m.value) < thr) noise_level_ += options_.level_adaptation * 0.25 * (std::fabs(m.value) - noise_level_);
  // A QRS pair: one maximum above the threshold, the other above partner_fraction of it (a
  // small beat among large ectopic ones often has one edge just under the threshold) or, for a
  // nearly monophasic QRS at this scale, above lone_fraction of the strong one.
  const double weak = options_.partner_fraction * thr;
  if (std::fabs(m.value) < 0.05 * thr) return;  // never part of a pair
  // earlier: the pair's first maximum, later: m. The weak one may only be the later: a weak
  // first one is often the Q wave before the R, and pairing them would place R on the Q-R edge.
  auto valid = [&](double earlier, double later) {
    const double strong = std::fabs(earlier), other = std::fabs(later);
    if (strong >= thr && other >= thr) return true;
    const bool lone = options_.lone_fraction > 0 && strong >= options_.lone_strength * signal_level_;
    const double need = lone ? std::min(weak, options_.lone_fraction * strong) : weak;
    return strong >= thr && other >= need;
  };
  // The strongest earlier maximum of opposite sign within the pair window that makes a pair
  // (while a slow candidate is held, one after it: the held wave's own edges are not a QRS's).
  const Maximum* partner = nullptr;
  for (auto it = maxima_.rbegin(); it != maxima_.rend(); ++it) {
    if (it->n == m.n) continue;
    if (m.t - it->t > options_.pair_window_s) break;
    if (held_ && it->t <= held_->b.t) break;
    if (it->value * m.value < 0 && valid(it->value, m.value) &&
        (!partner || std::fabs(it->value) > std::fabs(partner->value)))
      partner = &*it;
  }
  if (!partner) return;
  Pair p{*partner, m};
  if (held_) {
    // A slow candidate is held: a much faster pair after it is the QRS, and the held one was
    // its P wave (large P waves, a long PR interval: MIT-BIH 108) or a flutter wave.
    const double speed = Speed(p);
    const bool faster = speed >= options_.replace_ratio * Speed(*held_) && speed >= options_.slow_ratio;
    const bool larger = p.amplitude() >= options_.replace_amplitude * held_->amplitude();
    // An early candidate (a P wave, when the PR interval is long) gives way to a later one of a
    // QRS's size and speed nearer the beat the rhythm expects.
    bool on_time = false;
    if (held_early_ && rhythm_->last_qrs_t && rhythm_->rr_s > 0) {
      const double expected = *rhythm_->last_qrs_t + rhythm_->rr_s;
      on_time = std::fabs(p.a.t - expected) < std::fabs(held_->a.t - expected) &&
                p.amplitude() >= options_.on_time_amplitude * held_->amplitude() &&
                FastSlope(p) >= options_.on_time_slope * FastSlope(*held_);
    }
    if (p.a.t > held_->b.t && (faster || larger || on_time)) {
      noise_level_ += options_.level_adaptation * (held_->amplitude() - noise_level_);
      held_.reset();
      if (!IsTWave(p)) AcceptQrs(p, now, false, out);
    }
    return;
  }
  if (rhythm_->last_qrs_t && p.a.t - *rhythm_->last_qrs_t < options_.refractory_s) {
    // A pair at least as large and clearly steeper just after the last QRS: that one was its
    // P wave (large P waves, a long PR interval: MIT-BIH 108, 232). This one is reported as
    // the beat, revising the last. A much larger one that is not steeper only teaches the
    // signal level the real QRS size, so the next P wave is held (small) and replaced.
    if (IsTWave(p)) return;
    if (options_.revise_amplitude > 0 && !last_qrs_revised_ && p.amplitude() >= options_.revise_amplitude * last_qrs_amp_ &&
        FastSlope(p) >= options_.revise_slope * last_qrs_fast_) {
      AcceptQrs(p, now, false, out, true);  // forgets the last QRS's rhythm first
    } else if (p.amplitude() >= options_.replace_amplitude * last_qrs_amp_) {
      signal_level_ += options_.level_adaptation * (p.amplitude() - signal_level_);
    }
    return;
  }
  if (IsTWave(p)) {
    // A slow wave soon after a QRS: its T wave, counted as noise.
    noise_level_ += options_.level_adaptation * (p.amplitude() - noise_level_);
    return;
  }
  const bool early =
      rhythm_->last_qrs_t && RegularRhythm() && p.a.t - *rhythm_->last_qrs_t < options_.early_rr * rhythm_->rr_s;
  if (options_.slow_hold_s > 0 &&
      (Speed(p) < options_.slow_ratio || p.amplitude() < options_.small_fraction * signal_level_ || early)) {
    held_early_ = early;
    held_ = p;
    held_until_ = p.b.t + options_.slow_hold_s;
    return;
  }
  AcceptQrs(p, now, false, out);
}

bool EcgDetector::RegularRhythm() const {
  // Only in a regular rhythm does "when the next beat is expected" mean anything (not in atrial
  // fibrillation, nor among frequent ectopic beats).
  if (rhythm_->rr_recent.size() < 4 || rhythm_->rr_s <= 0) return false;
  const auto [lo, hi] = std::minmax_element(rhythm_->rr_recent.begin(), rhythm_->rr_recent.end());
  return *hi - *lo < options_.regular_spread * rhythm_->rr_s;
}

double EcgDetector::FastSlope(const Pair& p) const {
  // The steepest slope of the pair at the fine scale 2^2: a QRS is fast there, a T wave is not.
  const double delay = DyadicWaveletTransform::DelaySamples(kRScale) / kInternalRateHz;
  const std::size_t j = static_cast<std::size_t>(kRScale - 1);
  double best = 0;
  for (std::size_t i = 0; i < history_.size(); ++i) {
    const double t = history_t_[i] - delay;
    if (t < p.a.t - 0.03) continue;
    if (t > p.b.t + 0.03) break;
    best = std::max(best, std::fabs(history_[i][j]));
  }
  return best;
}

bool EcgDetector::IsTWave(const Pair& p) const {
  if (!rhythm_->last_qrs_t || p.a.t - *rhythm_->last_qrs_t >= options_.t_wave_window_s) return false;
  // Slow at the QRS scale, or slow at the fine scale (tall T waves can match the QRS at 2^4).
  return p.amplitude() < options_.t_wave_slope_ratio * last_qrs_amp_ ||
         FastSlope(p) < options_.t_wave_slope_ratio * last_qrs_fast_;
}

double EcgDetector::ZeroCrossingTime(const Pair& p, int scale) const {
  const double delay = DyadicWaveletTransform::DelaySamples(scale) / kInternalRateHz;
  const std::size_t j = static_cast<std::size_t>(scale - 1);
  double best_t = 0.5 * (p.a.t + p.b.t);
  double best_score = -1;
  for (std::size_t i = 1; i < history_.size(); ++i) {
    const double t1 = history_t_[i] - delay;
    if (t1 < p.a.t - 0.02) continue;
    if (t1 > p.b.t + 0.02) break;
    const double w0 = history_[i - 1][j], w1 = history_[i][j];
    if ((w0 > 0) == (w1 > 0) || w0 == w1) continue;
    // The crossing with the steepest change between the two maxima.
    const double t0 = history_t_[i - 1] - delay;
    const double tz = t0 + (t1 - t0) * w0 / (w0 - w1);
    const double score = std::fabs(w1 - w0);
    if (score > best_score) {
      best_score = score;
      best_t = tz;
    }
  }
  return best_t;
}

void EcgDetector::AcceptQrs(const Pair& p, double now, bool searchback, std::vector<EcgWaveEvent>* out,
                            bool revises) {
  const double t_r = ZeroCrossingTime(p, kRScale);
  rhythm_.BeforeQrs(revises);
  last_qrs_revised_ = revises;
  if (rhythm_->last_qrs_t) {
    const double rr = t_r - *rhythm_->last_qrs_t;
    if (rr > 0.2 && rr < 3.0) {
      rhythm_->rr_recent.push_back(rr);
      if (rhythm_->rr_recent.size() > 8) rhythm_->rr_recent.pop_front();
      double sum = 0;
      for (double r : rhythm_->rr_recent) sum += r;
      rhythm_->rr_s = sum / static_cast<double>(rhythm_->rr_recent.size());
    }
  }
  const double weight = searchback ? 0.25 * options_.level_adaptation : options_.level_adaptation;
  signal_level_ += weight * (p.amplitude() - signal_level_);
  rhythm_->last_qrs_t = t_r;
  last_qrs_amp_ = p.amplitude();
  last_qrs_fast_ = FastSlope(p);
  next_searchback_t_ = t_r + options_.searchback_rr * (rhythm_->rr_s > 0 ? rhythm_->rr_s : 1.0);
  if (options_.detect_p_and_t) {
    // A T or P wave that was still being looked for is decided now, before the QRS: the waves
    // go out in the order they occurred.
    if (t_window_end_ > 0) CloseTWindow(now, out);
    if (!p_found_ && p_window_end_ > 0) ClosePWindow(out);
  }
  const double match = MatchTemplate(t_r);
  out->push_back({EcgWaveKind::kQrs, t_r, current_input_t_, rhythm_->rr_s, p.amplitude(), std::fabs(p.b.t - p.a.t),
                  match, revises});
  if (options_.detect_p_and_t) {
    const double rr = rhythm_->rr_s > 0 ? rhythm_->rr_s : 0.8;
    t_window_end_ = t_r + 0.1 + 0.35 * std::sqrt(rr);
    t_best_.reset();
    t_wave_end_ = -1;
    p_window_start_ = t_window_end_;
    p_window_end_ = t_r + rr - 0.06;
    p_found_ = false;
    p_best_.reset();
    pt_window_.clear();
    if (t_level_ == 0) t_level_ = 0.2 * last_qrs_amp_;
    if (p_level_ == 0) p_level_ = 0.1 * last_qrs_amp_;
  }
}

double EcgDetector::MatchTemplate(double t_r) {
  constexpr double kBeforeS = 0.12, kAfterS = 0.02;  // the window around the R wave (what is seen when it is decided)
  constexpr int kMaxLag = 16;                       // samples (64 ms): the R time of a beat may sit on another wave of it
  constexpr double kRefine = 0.9;                   // a beat this alike refines the template
  constexpr int kTemplateMisses = 8;                // a run of this many unlike beats replaces it
  const double delay = DyadicWaveletTransform::DelaySamples(kShapeScale) / kInternalRateHz;
  const std::size_t j = static_cast<std::size_t>(kShapeScale - 1);
  const std::size_t n = static_cast<std::size_t>((kBeforeS + kAfterS) * kInternalRateHz);
  // The signal from kMaxLag samples before the window to its end (or to now, if earlier).
  std::vector<double> signal;
  signal.reserve(n + 2 * kMaxLag);
  const double from = t_r - kBeforeS - kMaxLag / kInternalRateHz;
  for (std::size_t i = 0; i < history_.size() && signal.size() < n + 2 * kMaxLag; ++i)
    if (history_t_[i] - delay >= from) signal.push_back(history_[i][j]);
  RhythmState& r = *rhythm_;
  const bool whole = signal.size() >= n + kMaxLag;  // the unshifted window is all there
  if (r.qrs_template.empty()) {
    if (whole) r.qrs_template.assign(signal.begin() + kMaxLag, signal.begin() + kMaxLag + static_cast<long>(n));
    return 1.0;
  }
  // The best Pearson correlation over shifts of up to kMaxLag samples, where at least 3/4 of
  // the template overlaps what has been seen.
  double best = -1;
  int best_lag = 0;
  for (int lag = -kMaxLag; lag <= kMaxLag; ++lag) {
    const std::size_t start = static_cast<std::size_t>(kMaxLag + lag);
    if (start >= signal.size()) break;
    const std::size_t m = std::min(n, signal.size() - start);
    if (4 * m < 3 * n) continue;
    double sa = 0, sb = 0;
    for (std::size_t i = 0; i < m; ++i) {
      sa += signal[start + i];
      sb += r.qrs_template[i];
    }
    const double ma = sa / static_cast<double>(m), mb = sb / static_cast<double>(m);
    double ab = 0, aa = 0, bb = 0;
    for (std::size_t i = 0; i < m; ++i) {
      const double x = signal[start + i] - ma, y = r.qrs_template[i] - mb;
      ab += x * y;
      aa += x * x;
      bb += y * y;
    }
    const double c = aa > 0 && bb > 0 ? ab / std::sqrt(aa * bb) : 0.0;
    if (c > best) {
      best = c;
      best_lag = lag;
    }
  }
  if (best < -0.99) return 1.0;  // too little of the beat seen to compare
  const std::size_t start = static_cast<std::size_t>(kMaxLag + best_lag);
  if (best >= kRefine && signal.size() >= start + n) {
    for (std::size_t i = 0; i < n; ++i) r.qrs_template[i] += 0.1 * (signal[start + i] - r.qrs_template[i]);
    r.template_misses = 0;
  } else if (best < kRefine && ++r.template_misses >= kTemplateMisses && whole) {
    r.qrs_template.assign(signal.begin() + kMaxLag, signal.begin() + kMaxLag + static_cast<long>(n));
    r.template_misses = 0;
  }
  return best;
}

void EcgDetector::SearchBack(double now, std::vector<EcgWaveEvent>* out) {
  if (!rhythm_->last_qrs_t || rhythm_->rr_s <= 0 || now < next_searchback_t_) return;
  const double thr = options_.searchback_threshold * threshold();
  std::optional<Pair> best;
  double best_score = 0;
  for (std::size_t i = 0; i < maxima_.size(); ++i) {
    const Maximum& b = maxima_[i];
    if (b.t - *rhythm_->last_qrs_t < options_.refractory_s || std::fabs(b.value) < thr) continue;
    for (std::size_t k = i; k-- > 0;) {
      const Maximum& a = maxima_[k];
      if (b.t - a.t > options_.pair_window_s) break;
      if (a.t - *rhythm_->last_qrs_t < options_.refractory_s) break;
      if (a.value * b.value >= 0 || std::fabs(a.value) < thr) continue;
      Pair p{a, b};
      if (IsTWave(p)) continue;
      // Size times fine-scale slope: a missed beat's T wave can be the larger at 2^4, but it is
      // slow at 2^2.
      const double score = p.amplitude() * FastSlope(p);
      if (!best || score > best_score) {
        best = p;
        best_score = score;
      }
    }
  }
  if (best) {
    AcceptQrs(*best, now, true, out);
  } else {
    // Nothing there: look again half an RR later rather than at every sample.
    next_searchback_t_ = now + 0.5 * rhythm_->rr_s;
  }
}

}  // namespace beatsync::ecg
