// Beat-by-beat scoring after ANSI/AAMI EC57 (as PhysioNet's bxb does it): a detection matches
// a reference beat within +-150 ms; unmatched reference beats are false negatives, unmatched
// detections false positives; only the reference's beat annotations count. Scoring can start
// late (EC57 leaves out the first 5 minutes, the detector's learning period).
#pragma once

#include <vector>

#include "beatsync/common/ecg_wave.hpp"

namespace beatsync::ecg {

struct BeatScore {
  long tp = 0, fn = 0, fp = 0;
  std::vector<double> latency_s;  // detection time - reference beat time, for each match
  std::vector<double> fn_times_s;  // the missed reference beats
  std::vector<double> fp_times_s;  // the unmatched detections
  double sensitivity_pct() const { return tp + fn > 0 ? 100.0 * tp / (tp + fn) : 100.0; }
  double ppv_pct() const { return tp + fp > 0 ? 100.0 * tp / (tp + fp) : 100.0; }
  void Add(const BeatScore& o);
};

// An interval the comparison leaves out: EC57 (and bxb) exclude ventricular flutter and
// fibrillation, marked by the reference's VFON '[' and VFOFF ']' annotations.
struct Interval {
  double begin_s, end_s;
};

// reference: beat times (s), increasing. detections: the detector's QRS events (others ignored).
BeatScore ScoreBeats(const std::vector<double>& reference, const std::vector<EcgWaveEvent>& detections,
                     double window_s = 0.15, double start_s = 0.0, double end_s = 1e18,
                     const std::vector<Interval>& excluded = {});

// Same for any wave kind against true times (the simulator's P/T truth): matches carry the
// timing error (detected wave time - true time).
struct WaveScore {
  long truth = 0, matched = 0, extra = 0;
  std::vector<double> timing_error_s;
  double sensitivity_pct() const { return truth > 0 ? 100.0 * matched / truth : 100.0; }
};
WaveScore ScoreWaves(const std::vector<double>& truth, const std::vector<EcgWaveEvent>& detections, EcgWaveKind kind,
                     double window_s, double start_s, double end_s);

}  // namespace beatsync::ecg
