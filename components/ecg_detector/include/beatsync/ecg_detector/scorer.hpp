// Beat-by-beat scoring after ANSI/AAMI EC57 (as PhysioNet's bxb does it): a detection matches
// a reference beat within +-150 ms; unmatched reference beats are false negatives, unmatched
// detections false positives; only the reference's beat annotations count. Scoring can start
// late (EC57 leaves out the first 5 minutes, the detector's learning period).
#pragma once

#include <map>
#include <string>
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

// Rhythm scoring: a rhythm monitor's irregularity episodes (paper 002's state F) against the
// reference's beat labels. Ectopic beats are the AAMI classes S, V and F (labels A, a, J, S, V,
// E, F: IsEctopic).
//   - An ectopic beat is found if an episode is open at some time from its R wave to the next
//     reference beat plus `latency_s` (the monitor decides on a wave when the detector has
//     reported it: ~0.1 s, 0.4 s at p95 with a search-back). Sensitivity is over all ectopic beats.
//   - The delay is from an ectopic R wave to the episode's start, for the ectopic beats found
//     that came while no episode was open (the ones that needed an entry into F).
//   - A false entry is an episode that starts with no ectopic beat within `clean_beats` beats of
//     it (counted from the reference beats around its start), outside the excluded intervals.
struct AnnotatedBeat {
  double t_s = 0;
  char label = 'N';          // WFDB mnemonic
  std::string rhythm;        // the reference's rhythm at the beat ("(N", "(AFIB", ...; "" unknown)
};
bool IsEctopic(char label);

// An F episode: [begin, end) (end = 1e18 while still open) and what started it (a short cause:
// "premature beat", "late beat", ...).
struct RhythmEpisode {
  double begin_s = 0, end_s = 1e18;
  std::string cause;
  std::string reason;  // the monitor's whole reason, with the times and the figures
};
struct RhythmScore {
  long ectopic = 0, found = 0;        // ectopic beats, and those found
  long entries = 0, false_entries = 0;  // episodes started, and those far from any ectopic beat
  long false_in_sinus = 0;            // false entries where the reference rhythm is sinus ("(N", "(SBR", "(P")
  double hours = 0;
  double hours_in_f = 0;              // time the monitor spent in F
  std::vector<double> delay_s;        // ectopic R wave -> start of F
  std::vector<double> false_entry_s;  // when the false entries began
  std::vector<double> missed_s;       // the ectopic beats not found
  std::map<std::string, long> false_by_cause;  // false entries by what started them
  std::vector<RhythmEpisode> episodes;         // every episode (one record's)
  double sensitivity_pct() const { return ectopic > 0 ? 100.0 * found / ectopic : 100.0; }
  double false_per_hour() const { return hours > 0 ? false_entries / hours : 0.0; }
  double time_in_f_pct() const { return hours > 0 ? 100.0 * hours_in_f / hours : 0.0; }
  void Add(const RhythmScore& o);
};

// episodes: increasing.
RhythmScore ScoreRhythm(const std::vector<AnnotatedBeat>& beats, const std::vector<RhythmEpisode>& episodes,
                        double duration_s, double latency_s = 0.4, int clean_beats = 10,
                        const std::vector<Interval>& excluded = {});

}  // namespace beatsync::ecg
