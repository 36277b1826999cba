// Causal, streaming ECG wave detector after paper 002 sec. II-D (Bahoura et al. 1997) with
// the modulus-maxima rules of Martinez et al. (2004):
//   1. the signal is brought to 250 Hz (the rate the dyadic scales are defined at), so the
//      detector works at any input rate;
//   2. the quadratic-spline a trous transform W_{2^1..2^5} (wavelet.hpp);
//   3. QRS: a pair of modulus maxima of opposite sign on W_{2^4} within 120 ms, the first above
//      an adaptive threshold (noise level + a fraction of the signal level, updated per beat),
//      the second above 0.6 of it (or, for a nearly monophasic QRS, 5 % of the first);
//      R = the zero crossing of W_{2^2} between them. A refractory period, a T-wave test (a
//      late, slow candidate after a QRS is a T wave) and search-back (if no QRS for 1.66 RR,
//      the pair above 0.3 of the threshold since the last QRS with the largest product of size
//      and fine-scale slope, so not a missed beat's T wave) follow the real-time
//      practice of Pan & Tompkins (1985). A candidate that is slow at the fine scale, small
//      against the signal level or early in the rhythm is held up to 0.3 s: a faster, larger
//      or better-timed pair after it replaces it (it was a P wave or a flutter wave), else it
//      is decided when the hold ends. A pair inside the refractory period that is at least as
//      large and clearly steeper than the QRS just reported revises it (that was a P wave):
//      it is reported with revises_previous, and consumers drop the previous QRS;
//   4. every QRS is correlated with the dominant beat's shape (W_{2^3} from 120 ms before the
//      R wave to 20 ms after, what has been seen when the QRS is decided; the best of shifts up
//      to 64 ms, as the R time of one beat may sit on another wave of it than the template's), a
//      template that the beats matching it (r >= 0.9) refine and a run of 8 beats unlike it
//      replaces; the match and the QRS's width (the time between its pair of maxima) go out
//      with it, for the rhythm monitor;
//   5. T: the largest W_{2^4} pair in a window after the QRS that scales with sqrt(RR);
//      P: the largest W_{2^4} pair in the window from there to 60 ms before the expected
//      next QRS, both of its maxima after the T wave's (else the T wave's falling edge with
//      the P wave's rising one is a pair: 65 ms early on the simulated heart at 120 bpm).
// Every wave carries its estimated time and the time it was decided.
#pragma once

#include <deque>
#include <optional>
#include <vector>

#include "beatsync/common/config.hpp"
#include "beatsync/common/ecg_wave.hpp"
#include "beatsync/common/qrs_revision.hpp"
#include "beatsync/ecg_detector/wavelet.hpp"

namespace beatsync::ecg {

struct DetectorOptions {
  double refractory_s = 0.2;            // no second QRS within this of the last
  double pair_window_s = 0.12;          // the two maxima of a QRS pair lie within this
  double threshold_fraction = 0.3;      // threshold = noise + fraction * (signal - noise)
  double partner_fraction = 0.6;        // a pair's second maximum needs this fraction of the threshold,
  double lone_fraction = 0.05;          // ... or this fraction of the first (a monophasic QRS; 0: off)
  double lone_strength = 1.2;           //     when the first is this many times the signal level
  double level_adaptation = 0.125;      // EMA weight of a new peak in the signal/noise levels
  double t_wave_window_s = 0.36;        // a candidate this soon after a QRS may be its T wave
  double t_wave_slope_ratio = 0.5;      // ... if its slope is below this fraction of the QRS's
  double searchback_rr = 1.66;          // search back after this many RR without a QRS
  double searchback_threshold = 0.3;    // at this fraction of the threshold
  double slow_ratio = 0.45;             // a pair slower than this (fine- to QRS-scale slope), or ...
  double small_fraction = 0.6;          // ... smaller than this fraction of the signal level, is held ...
  double slow_hold_s = 0.3;             // ... this long after it, in case the QRS comes (it was a P wave);
  double replace_ratio = 2.0;           // a pair this many times faster, or ...
  double replace_amplitude = 1.5;       // ... this many times larger replaces it
  double revise_amplitude = 1.0;        // a pair this many times larger inside the refractory period ...
  double revise_slope = 1.2;            // ... and this many times steeper at the fine scale revises the
                                        // QRS just reported: that was a P wave (0: off)
  double early_rr = 0.85;               // in a regular rhythm, a pair this early (fraction of RR) is
                                        // held too, and a later one nearer the expected beat replaces it
  double regular_spread = 2.0;          // regular: the last 8 RR within this fraction of their mean
                                        // (2: every rhythm; a tighter gate measured worse on MIT-BIH,
                                        // 108's P-wave lock-in itself makes the rhythm look irregular)
  double on_time_amplitude = 0.5;       // the later pair must be this large relative to the held one ...
  double on_time_slope = 0.8;           // ... and this fast at the fine scale
  bool detect_p_and_t = true;
  double pt_threshold_fraction = 0.35;  // P/T pairs must exceed this fraction of their running level
  static void Describe(config::Schema<DetectorOptions>& s);
};

class EcgDetector {
 public:
  EcgDetector(double sample_rate_hz, const DetectorOptions& options = {});

  // Sample k of the block is at t_first_s + k / rate. Appends the waves decided to `out`.
  void Push(const float* samples, std::size_t n, double t_first_s, std::vector<EcgWaveEvent>* out);
  void PushSample(double value, double t_s, std::vector<EcgWaveEvent>* out);

  double rr_s() const { return rhythm_->rr_s; }
  const DetectorOptions& options() const { return options_; }
  // The time of a candidate held back (slow, small or early) and not yet decided, if any.
  std::optional<double> held_time_s() const { return held_ ? std::optional<double>(held_->a.t) : std::nullopt; }
  static constexpr double kInternalRateHz = 250.0;

 private:
  struct Maximum {
    double t;      // signal time (delay removed)
    double value;  // signed W_{2^4}
    std::size_t n; // internal sample index of the maximum
  };
  struct Pair {
    Maximum a, b;
    double amplitude() const;
  };

  void ProcessInternal(double x, double t_internal, std::vector<EcgWaveEvent>* out);
  void OnMaximum(const Maximum& m, double now, std::vector<EcgWaveEvent>* out);
  void AcceptQrs(const Pair& p, double now, bool searchback, std::vector<EcgWaveEvent>* out, bool revises = false);
  double ZeroCrossingTime(const Pair& p, int scale) const;
  double FastSlope(const Pair& p) const;
  // Fine-scale over QRS-scale slope: about 1 for a QRS, 0.1-0.4 for a P wave or flutter wave.
  double Speed(const Pair& p) const { return FastSlope(p) / std::max(p.amplitude(), 1e-12); }
  bool IsTWave(const Pair& p) const;
  void SearchBack(double now, std::vector<EcgWaveEvent>* out);
  void DetectPT(const Maximum& m);
  void CloseTWindow(double now, std::vector<EcgWaveEvent>* out);
  void ClosePWindow(std::vector<EcgWaveEvent>* out);
  bool RegularRhythm() const;
  double threshold() const { return noise_level_ + options_.threshold_fraction * (signal_level_ - noise_level_); }

  DetectorOptions options_;
  double input_rate_;
  LinearResampler resampler_{kInternalRateHz};  // the input onto the 250 Hz grid
  bool started_ = false;
  std::size_t n_ = 0;  // internal samples processed
  double current_input_t_ = 0;  // time of the input sample being processed: the detection time
  DyadicWaveletTransform wt_;
  // Recent wavelet coefficients (for zero crossings), newest last.
  std::deque<std::array<double, kScales>> history_;
  std::deque<double> history_t_;
  ModulusMaximumTracker maxima_tracker_;  // on W_{2^4}
  std::deque<Maximum> maxima_;  // recent maxima above the noise floor
  // Levels and state.
  double signal_level_ = 0, noise_level_ = 0;
  double learn_until_ = 0, learn_max_ = 0;
  bool learning_ = true;
  double last_qrs_amp_ = 0;
  double last_qrs_fast_ = 0;
  double next_searchback_t_ = 0;
  std::vector<Maximum> learning_maxima_;
  // A slow candidate held back: a QRS that is slow, or a P wave whose QRS is still to come.
  std::optional<Pair> held_;
  double held_until_ = 0;
  bool held_early_ = false;
  // The rhythm the QRS so far say: undone with the QRS a revision replaces (qrs_revision.hpp).
  struct RhythmState {
    std::optional<double> last_qrs_t;
    std::deque<double> rr_recent;
    double rr_s = 0;
    // The dominant beat's QRS shape (W_{2^3} around the R wave), and how many QRS in a row
    // have not matched it (a new dominant beat after kTemplateMisses).
    std::vector<double> qrs_template;
    int template_misses = 0;
  };
  // The QRS's shape around t_r, its match with the template, and the template updated.
  double MatchTemplate(double t_r);
  RevisableState<RhythmState> rhythm_;
  bool last_qrs_revised_ = false;
  // T and P search.
  std::optional<Pair> t_best_;
  double t_window_end_ = -1;
  double p_window_start_ = -1, p_window_end_ = -1;
  double t_wave_end_ = -1;  // the reported T wave's later maximum (-1: none since the last QRS)
  bool p_found_ = false;
  double t_level_ = 0, p_level_ = 0;
  double t_best_strength_ = 0;
  std::optional<Pair> p_best_;
  double p_best_strength_ = 0;
  std::deque<Maximum> pt_window_;  // recent W_{2^4} maxima inside a P or T window
};

}  // namespace beatsync::ecg
