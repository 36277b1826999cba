// The cardiac state machine of paper 002 Fig. 8 (Bebek & Cavusoglu 2007), no DDS, explicit time.
//
// The cycle: the R wave (the QRS stands in for it) starts isovolumic contraction (A); the aortic
// valve opening starts ejection (B), which lasts to the end of the T wave; the aortic valve
// closing starts isovolumic relaxation (C); the mitral valve opening starts ventricular filling
// (D); the P wave starts atrial systole (E); the next R wave starts A again. Where no sensor
// reports the valves (OnValve), their events are taken at fixed times after the waves.
//
// F (irregularity) is entered, at the time the wave that shows it is decided, on:
//   - an RR out of bounds (min_rr_s, max_rr_s);
//   - a premature beat: RR shorter than (1 - premature_fraction) x the median of the last
//     rr_history RR, or a late one: longer than (1 + late_fraction) x it;
//   - a sudden RR change: |RR - previous RR| above rr_change_fraction x the median;
//   - a QRS wider than wide_qrs_ratio x the median width of the recent regular beats, or one
//     whose shape correlates less than min_template_match with the dominant beat's (a
//     ventricular or aberrant beat; the detector measures both, EcgWaveEvent::width_s and
//     template_match);
//   - a missing QRS: none for missing_qrs_rr x the median RR since the last (Tick);
//   - waves out of sequence: a P wave during ventricular systole (before this beat's T), a
//     second T wave in one beat; and, where required, a missing T or P wave before the QRS.
// A premature or late beat is one against the previous RR too (half the fraction), so that a
// sinus arrhythmia's gradual swing is not one. It leaves F for A after recovery_beats regular
// beats in a row at the rate before the episode, or settle_beats at a new one.
//
// The detector revises a QRS now and then (a P wave taken for one): the machine's beat state is
// restored to what it was before the revised QRS (RevisableState). A QRS older than the last one
// (a beat filled in late from a second lead) says nothing about the current beat and is ignored.
#pragma once

#include <cstdint>
#include <deque>
#include <string>

#include "beatsync/common/cardiac_phase.hpp"
#include "beatsync/common/config.hpp"
#include "beatsync/common/ecg_wave.hpp"
#include "beatsync/common/qrs_revision.hpp"
#include "beatsync/common/stats.hpp"

namespace beatsync::safety {

using beatsync::CardiacPhase;  // paper 002 Fig. 8 (beatsync/common/cardiac_phase.hpp)

// The valve events of Fig. 8, as a pressure or imaging sensor would report them.
enum class ValveEvent { kMitralCloses, kAorticOpens, kAorticCloses, kMitralOpens };
const char* ToString(ValveEvent v);

// What started an episode of F.
enum class Irregularity {
  kNone,
  kRrOutOfBounds,
  kPrematureBeat,
  kLateBeat,
  kSuddenRrChange,
  kWideQrs,
  kAbnormalQrs,
  kMissingQrs,
  kOutOfSequence,
};
const char* ToString(Irregularity i);

struct CardiacStateConfig {
  double isovolumic_contraction_s = 0.05;  // A -> B this long after the R wave (no aortic-valve sensor)
  double t_wave_end_s = 0.08;              // B -> C this long after the T wave's peak (no sensor)
  double isovolumic_relaxation_s = 0.08;   // C -> D after this (no mitral-valve sensor)
  int rr_history = 8;                      // beats in the running median RR
  double min_rr_s = 0.25;                  // a shorter RR is out of bounds (240 bpm)
  double max_rr_s = 2.5;                   // a longer one too (24 bpm)
  double premature_fraction = 0.15;        // premature: RR below (1 - this) x the median
  double late_fraction = 0.35;             // late (a pause): RR above (1 + this) x the median
  double rr_change_fraction = 0.35;         // sudden change: |RR - previous RR| above this x the median
  double wide_qrs_ratio = 0.0;             // a QRS this many times the median regular width (0: off; on MIT-BIH the
                                           // template match finds the same beats with fewer false entries)
  double min_template_match = 0.75;        // a QRS correlating less with the dominant beat is abnormal (-1: off)
  double missing_qrs_rr = 2.0;             // no QRS for this many median RR: a missing beat (0: off)
  // A beat whose QRS has not come by the late (or sudden-change) limit plus the detector's
  // latency is late now, not when its QRS comes. The latency is the longest of the last
  // overdue_latency_beats QRS (decision time - R wave), plus overdue_margin_s (0 beats: judged
  // at its QRS only).
  int overdue_latency_beats = 64;
  double overdue_margin_s = 0.03;
  // An episode the timing rules began (an overdue or missing QRS: no QRS came in time) ends
  // when that QRS comes after all and passes every test, its RR regular: the beat was on time,
  // only its QRS was late (a detector slower than usual, a link that held the waves). false:
  // such an episode ends as any other, after recovery_beats.
  bool cancel_when_qrs_regular = true;
  bool t_required = false;                 // a QRS before the last beat's T wave is out of sequence
  bool p_required = false;                 // a QRS without a P wave since the last T is out of sequence
  int recovery_beats = 16;                  // regular beats in a row, at the rate before the episode, that end F
  int settle_beats = 40;                   // ... or this many at another rate (the rhythm has changed)
  static void Describe(config::Schema<CardiacStateConfig>& s);
};

class CardiacStateMachine {
 public:
  explicit CardiacStateMachine(const CardiacStateConfig& config = {});

  // A wave, decided at wave.detected_s (>= every time given before).
  void OnWave(const EcgWaveEvent& wave);
  // A valve event at t_s from a sensor: from then on, the phases it bounds follow the sensor.
  void OnValve(ValveEvent valve, double t_s);
  // Time passes: an overdue or missing QRS becomes F.
  void Tick(double now_s);

  // The state at time t (>= the last time given).
  CardiacPhase PhaseAt(double t_s) const;
  bool irregular() const { return beat_->irregular; }
  // Why the machine is in F (empty otherwise), and since when.
  const std::string& reason() const { return beat_->reason; }
  Irregularity cause() const { return beat_->cause; }
  double irregular_since_s() const { return beat_->irregular_since_s; }
  int regular_beats() const { return beat_->regular_run; }  // in a row, toward leaving F
  std::int64_t entries_into_f() const { return beat_->entries; }
  // Of those, the episodes the timing rules began and their awaited, regular QRS ended.
  std::int64_t cancelled_entries() const { return beat_->cancelled; }
  std::int64_t beats() const { return beat_->beats; }  // QRS taken (a revised one counts once)
  double rr_s() const { return beat_->rr_s; }
  double median_rr_s() const;
  double heart_rate_bpm() const { return beat_->rr_s > 0 ? 60.0 / beat_->rr_s : 0.0; }
  const CardiacStateConfig& config() const { return config_; }

 private:
  struct Beat {
    double last_r = -1;     // the last R wave, s
    double rr_s = 0;        // the last RR, s
    std::deque<double> rr;  // recent RR
    std::deque<double> width;  // recent regular beats' QRS widths
    bool t_seen = false, p_seen = false;  // in the cycle since the last R wave
    double t_time = -1, p_time = -1;
    bool irregular = false;
    std::string reason;
    Irregularity cause = Irregularity::kNone;
    double irregular_since_s = -1;
    int regular_run = 0;   // regular beats in a row at the rate before the episode
    int settled_run = 0;   // regular beats in a row at any rate
    double rr_at_entry = 0;  // the median RR when F began
    std::int64_t entries = 0;
    std::int64_t cancelled = 0;  // timing episodes their awaited QRS ended (cancel_when_qrs_regular)
    std::int64_t beats = 0;
    double missing_flagged_for = -1;  // the R wave after which a missing QRS was flagged
    double overdue_flagged_for = -1;  // ... after which an overdue (late) QRS was flagged
    double timing_episode_after = -1; // the R wave after which the timing rules began the episode (-1: they did not)
    QrsLatencyWindow qrs_latency;     // recent QRS' decision time - R wave (overdue_latency_beats)
  };
  void OnQrs(const EcgWaveEvent& wave);
  // Enough RR intervals to judge a beat's timing against.
  bool Judged() const;
  // An RR above this is a late beat (against the median and the last RR), s.
  double LateRrS(double median) const;
  // The shortest RR after the last beat that is late or a sudden change, s.
  double LateOrSuddenRrS(double median) const;
  void EnterF(double now_s, Irregularity cause, const std::string& reason);
  static double Median(const std::deque<double>& v) { return UpperMedian({v.begin(), v.end()}); }

  CardiacStateConfig config_;
  RevisableState<Beat> beat_;
  // The valve events since the last R wave (-1: none), and whether a sensor gives them at all.
  double aortic_opens_ = -1, aortic_closes_ = -1, mitral_opens_ = -1;
  bool valve_sensor_ = false;
};

}  // namespace beatsync::safety
