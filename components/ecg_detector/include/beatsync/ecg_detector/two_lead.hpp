// Two-lead QRS detection: the primary lead's detector decides, and a second lead's detector
// fills the beats the primary missed where the two agree elsewhere.
//
// A lead can lose a stretch of beats that another lead still shows: the electrode's axis
// against the heart's changes, or noise covers one lead (MIT-BIH 116 at 1355-1396 s, where
// MLII all but vanishes; 222's flutter waves). Both leads run their own EcgDetector. Every
// event of the primary passes through as it is decided. A QRS of the second lead is decided
// when the primary has decided that stretch:
//   - it is the same beat if a primary QRS lies within `match_s` of it: dropped;
//   - otherwise it is reported as a beat of its own (a filled beat) if it lies in a gap of the
//     beats reported (none within `min_rr_fraction` of the RR, the median of the last reported
//     intervals), where the rhythm puts a beat (one RR after the last beat before it, within
//     `rhythm_tolerance` of the RR), and the second lead has lately been reliable: of the last
//     `quality_beats` primary beats at least `min_agreement` had a second-lead QRS within
//     `match_s` (it sees the beats), and of its last `quality_beats` QRS judged while the
//     primary was beating around them (a primary beat within 1.5 RR on both sides), at least
//     `min_precision` were the primary's too (it does not add beats); and the QRS is of the
//     second lead's usual size (within `size_ratio` of the median of its recent QRS that the
//     primary also had).
// The primary has decided the stretch when the second-lead QRS is `decide_after_s` old, and
// (searchback_rr - 1) RR + match_s old for the primary's search-back, the primary holds no
// candidate before it, and the primary's next beat has come (or `max_wait_rr` RR passed).
// So a filled beat is reported late, sometimes after a later beat: consumers that need the
// beats in time order drop it (the scorer sorts them).
#pragma once

#include <deque>
#include <string>
#include <vector>

#include "beatsync/common/config.hpp"
#include "beatsync/common/qrs_revision.hpp"
#include "beatsync/common/ecg_wave.hpp"
#include "beatsync/ecg_detector/detector.hpp"

namespace beatsync::ecg {

struct TwoLeadOptions {
  double decide_after_s = 0.45;  // a second-lead QRS is decided this long after it (the primary's p95 latency is 0.39 s)
  double match_s = 0.15;         // QRS of the two leads this close are one beat
  double max_wait_rr = 1.5;      // ... decided at the latest this many RR after it if the primary has no later beat
  double min_rr_fraction = 0.6;  // a filled beat lies at least this fraction of RR from the beats around it
  double rhythm_tolerance = 0.45; // ... and within this fraction of RR of one RR after the last beat before it
  int quality_beats = 16;        // the second lead's agreement is judged over this many primary beats
  double min_agreement = 0.8;    // ... and must be at least this fraction
  double size_ratio = 2.0;       // a filled QRS is within this factor of the second lead's typical QRS size
  double min_precision = 1.0;    // of the last quality_beats second-lead QRS judged, this fraction the primary also had
  static void Describe(config::Schema<TwoLeadOptions>& s);
};

class TwoLeadDetector {
 public:
  TwoLeadDetector(double sample_rate_hz, const DetectorOptions& detector, const TwoLeadOptions& options = {});

  // Sample k of both blocks is at t_first_s + k / rate. Appends the waves decided to `out`.
  void Push(const float* primary, const float* secondary, std::size_t n, double t_first_s,
            std::vector<EcgWaveEvent>* out);

  long filled() const { return filled_; }  // beats reported from the second lead

 private:
  void OnPrimary(const std::vector<EcgWaveEvent>& waves, std::vector<EcgWaveEvent>* out);
  void OnSecondary(const std::vector<EcgWaveEvent>& waves);
  void Decide(double now, std::vector<EcgWaveEvent>* out);
  void JudgeAgreement(double now);
  double Rr() const;
  void Judge(std::deque<bool>* record, bool good) const;
  bool Reliable(const std::deque<bool>& record, double min_fraction) const;
  void Report(const EcgWaveEvent& qrs, std::vector<EcgWaveEvent>* out);

  TwoLeadOptions options_;
  double sample_rate_hz_;
  EcgDetector primary_, secondary_;
  std::vector<EcgWaveEvent> scratch_;
  static constexpr std::size_t kKeptBeats = 32;
  QrsSequence<double> primary_qrs_{kKeptBeats};    // recent primary QRS times (revisions applied)
  std::size_t primary_judged_ = 0;      // primary_qrs_ before this index have been judged for agreement
  QrsSequence<double> secondary_qrs_{kKeptBeats};  // recent second-lead QRS times (revisions applied)
  std::deque<EcgWaveEvent> pending_;    // second-lead QRS not decided yet
  std::deque<bool> agreement_;          // per judged primary beat: did the second lead see it
  std::deque<double> matched_amplitude_;  // sizes of the second lead's recent QRS the primary also had
  std::deque<bool> precision_;          // per judged second-lead QRS: did the primary have it
  QrsSequence<double> reported_{kKeptBeats};       // recent QRS reported (in the order reported)
  bool last_reported_primary_ = false;  // the last QRS reported was the primary's last
  long filled_ = 0;
};

}  // namespace beatsync::ecg
