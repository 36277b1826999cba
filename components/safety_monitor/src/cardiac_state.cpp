#include "beatsync/safety_monitor/cardiac_state.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

namespace beatsync::safety {

const char* ToString(ValveEvent v) {
  switch (v) {
    case ValveEvent::kMitralCloses: return "mitral valve closes";
    case ValveEvent::kAorticOpens: return "aortic valve opens";
    case ValveEvent::kAorticCloses: return "aortic valve closes";
    case ValveEvent::kMitralOpens: return "mitral valve opens";
  }
  return "?";
}

const char* ToString(Irregularity i) {
  switch (i) {
    case Irregularity::kNone: return "none";
    case Irregularity::kRrOutOfBounds: return "RR out of bounds";
    case Irregularity::kPrematureBeat: return "premature beat";
    case Irregularity::kLateBeat: return "late beat";
    case Irregularity::kSuddenRrChange: return "sudden RR change";
    case Irregularity::kWideQrs: return "wide QRS";
    case Irregularity::kAbnormalQrs: return "abnormal QRS";
    case Irregularity::kMissingQrs: return "missing QRS";
    case Irregularity::kOutOfSequence: return "out of sequence";
  }
  return "?";
}

void CardiacStateConfig::Describe(config::Schema<CardiacStateConfig>& s) {
  s.Field("isovolumic_contraction_s", &CardiacStateConfig::isovolumic_contraction_s,
          "A -> B this long after the R wave without an aortic-valve sensor, s", config::InRange(0.0, 0.3));
  s.Field("t_wave_end_s", &CardiacStateConfig::t_wave_end_s, "B -> C this long after the T peak without a sensor, s",
          config::InRange(0.0, 0.3));
  s.Field("isovolumic_relaxation_s", &CardiacStateConfig::isovolumic_relaxation_s,
          "C -> D after this without a mitral-valve sensor, s", config::InRange(0.0, 0.3));
  s.Field("rr_history", &CardiacStateConfig::rr_history, "beats in the running median RR", config::IntInRange(3, 100));
  s.Field("min_rr_s", &CardiacStateConfig::min_rr_s, "a shorter RR is out of bounds, s", config::InRange(0.1, 2.0));
  s.Field("max_rr_s", &CardiacStateConfig::max_rr_s, "a longer RR is out of bounds, s", config::InRange(0.5, 10.0));
  s.Check("max_rr_s", [](const CardiacStateConfig& c) -> std::string {
    return c.max_rr_s > c.min_rr_s ? "" : "must exceed min_rr_s";
  });
  s.Field("premature_fraction", &CardiacStateConfig::premature_fraction,
          "premature: RR below (1 - this) x the median RR", config::InRange(0.01, 0.9));
  s.Field("late_fraction", &CardiacStateConfig::late_fraction, "late: RR above (1 + this) x the median RR",
          config::InRange(0.01, 5.0));
  s.Field("rr_change_fraction", &CardiacStateConfig::rr_change_fraction,
          "sudden change: |RR - previous RR| above this x the median RR", config::InRange(0.01, 5.0));
  s.Field("wide_qrs_ratio", &CardiacStateConfig::wide_qrs_ratio,
          "a QRS this many times the median regular width is ventricular (0: off)", config::InRange(0.0, 10.0));
  s.Field("min_template_match", &CardiacStateConfig::min_template_match,
          "a QRS correlating less with the dominant beat's shape is abnormal (-1: off)", config::InRange(-1.0, 1.0));
  s.Field("missing_qrs_rr", &CardiacStateConfig::missing_qrs_rr,
          "no QRS for this many median RR: a missing beat (0: off)", config::InRange(0.0, 10.0));
  s.Field("overdue_latency_beats", &CardiacStateConfig::overdue_latency_beats,
          "a beat without a QRS by the late limit plus the longest latency of this many recent QRS (and "
          "overdue_margin_s) is late now (0: judged at its QRS only)",
          config::IntInRange(0, 1000));
  s.Field("overdue_margin_s", &CardiacStateConfig::overdue_margin_s, "... plus this margin, s",
          config::InRange(0.0, 2.0));
  s.Field("cancel_when_qrs_regular", &CardiacStateConfig::cancel_when_qrs_regular,
          "an episode begun by an overdue or missing QRS ends when that QRS comes and is regular (its QRS was late, "
          "not the beat)");
  s.Field("t_required", &CardiacStateConfig::t_required, "a QRS before the last beat's T wave is out of sequence");
  s.Field("p_required", &CardiacStateConfig::p_required, "a QRS without a P wave since the T wave is out of sequence");
  s.Field("settle_beats", &CardiacStateConfig::settle_beats,
          "regular beats in a row, at a rate other than before the episode, that end F", config::IntInRange(1, 1000));
  s.Field("recovery_beats", &CardiacStateConfig::recovery_beats, "regular beats in a row that end F",
          config::IntInRange(1, 100));
}

CardiacStateMachine::CardiacStateMachine(const CardiacStateConfig& config) : config_(config) {
  beat_->qrs_latency = QrsLatencyWindow(static_cast<std::size_t>(std::max(0, config_.overdue_latency_beats)));
}

double CardiacStateMachine::median_rr_s() const { return Median(beat_->rr); }

void CardiacStateMachine::EnterF(double now_s, Irregularity cause, const std::string& reason) {
  Beat& b = *beat_;
  b.regular_run = 0;
  b.settled_run = 0;
  if (b.irregular) return;  // already there: the episode keeps its first reason
  b.irregular = true;
  b.reason = reason;
  b.cause = cause;
  b.irregular_since_s = now_s;
  b.rr_at_entry = Median(b.rr);
  ++b.entries;
}

void CardiacStateMachine::OnWave(const EcgWaveEvent& w) {
  Beat& b = *beat_;
  char why[160];
  switch (w.kind) {
    case EcgWaveKind::kQrs: OnQrs(w); return;
    case EcgWaveKind::kT:
      if (b.last_r < 0 || w.wave_time_s <= b.last_r) return;  // before the beat the machine knows
      if (b.t_seen) {
        std::snprintf(why, sizeof why, "out of sequence: a second T wave at t = %.3f s in one beat", w.wave_time_s);
        EnterF(w.detected_s, Irregularity::kOutOfSequence, why);
      }
      b.t_seen = true;
      b.t_time = w.wave_time_s;
      return;
    case EcgWaveKind::kP:
      if (b.last_r < 0 || w.wave_time_s <= b.last_r) return;
      if (config_.t_required && !b.t_seen) {
        std::snprintf(why, sizeof why, "out of sequence: a P wave at t = %.3f s before the T wave", w.wave_time_s);
        EnterF(w.detected_s, Irregularity::kOutOfSequence, why);
      }
      b.p_seen = true;
      b.p_time = w.wave_time_s;
      return;
  }
}

void CardiacStateMachine::OnQrs(const EcgWaveEvent& w) {
  if (!w.revises_previous && beat_->last_r >= 0 && w.wave_time_s <= beat_->last_r) return;
  beat_.BeforeQrs(w.revises_previous);  // a revision restores the state from before the QRS it replaces
  Beat& b = *beat_;
  ++b.beats;
  const double now = w.detected_s;
  b.qrs_latency.Add(w);
  aortic_opens_ = aortic_closes_ = mitral_opens_ = -1;
  if (b.last_r < 0) {  // the first beat: nothing to compare
    b.last_r = w.wave_time_s;
    if (w.width_s > 0) b.width.push_back(w.width_s);
    return;
  }
  const double rr = w.wave_time_s - b.last_r;
  const double median = Median(b.rr);
  const bool judged = Judged();
  // The QRS the timing rules were waiting for when they began this episode.
  const bool awaited = b.irregular && b.timing_episode_after == b.last_r;
  b.timing_episode_after = -1;
  // The first test the beat fails names the irregularity.
  Irregularity cause = Irregularity::kNone;
  char why[200] = "";
  const double width_median = Median(b.width);
  if (rr < config_.min_rr_s || rr > config_.max_rr_s) {
    cause = Irregularity::kRrOutOfBounds;
    std::snprintf(why, sizeof why, "RR %.3f s out of bounds [%.3f, %.3f] s at t = %.3f s", rr, config_.min_rr_s,
                  config_.max_rr_s, w.wave_time_s);
  } else if (judged && rr < (1 - config_.premature_fraction) * median &&
             (b.rr_s <= 0 || rr < (1 - 0.5 * config_.premature_fraction) * b.rr_s)) {
    cause = Irregularity::kPrematureBeat;
    std::snprintf(why, sizeof why, "premature beat at t = %.3f s: RR %.3f s against a median %.3f s", w.wave_time_s, rr,
                  median);
  } else if (judged && rr > LateRrS(median)) {
    cause = Irregularity::kLateBeat;
    std::snprintf(why, sizeof why, "late beat at t = %.3f s: RR %.3f s against a median %.3f s", w.wave_time_s, rr, median);
  } else if (judged && b.rr_s > 0 && std::fabs(rr - b.rr_s) > config_.rr_change_fraction * median) {
    cause = Irregularity::kSuddenRrChange;
    std::snprintf(why, sizeof why, "sudden RR change at t = %.3f s: %.3f s after %.3f s", w.wave_time_s, rr, b.rr_s);
  } else if (config_.wide_qrs_ratio > 0 && w.width_s > 0 && b.width.size() >= 3 &&
             w.width_s > config_.wide_qrs_ratio * width_median) {
    cause = Irregularity::kWideQrs;
    std::snprintf(why, sizeof why, "wide QRS at t = %.3f s: %.0f ms against a median %.0f ms", w.wave_time_s,
                  w.width_s * 1e3, width_median * 1e3);
  } else if (w.template_match < config_.min_template_match) {
    cause = Irregularity::kAbnormalQrs;
    std::snprintf(why, sizeof why, "abnormal QRS at t = %.3f s: its shape correlates %.2f with the dominant beat's",
                  w.wave_time_s, w.template_match);
  } else if (config_.t_required && !b.t_seen) {
    cause = Irregularity::kOutOfSequence;
    std::snprintf(why, sizeof why, "out of sequence: a QRS at t = %.3f s without the last beat's T wave", w.wave_time_s);
  } else if (config_.p_required && !b.p_seen) {
    cause = Irregularity::kOutOfSequence;
    std::snprintf(why, sizeof why, "out of sequence: a QRS at t = %.3f s without a P wave", w.wave_time_s);
  }
  if (rr >= config_.min_rr_s && rr <= config_.max_rr_s) {
    b.rr.push_back(rr);
    while (static_cast<int>(b.rr.size()) > config_.rr_history) b.rr.pop_front();
  }
  b.rr_s = rr;
  b.last_r = w.wave_time_s;
  b.t_seen = b.p_seen = false;
  b.t_time = b.p_time = -1;
  if (cause != Irregularity::kNone) {
    EnterF(now, cause, why);
    return;
  }
  if (w.width_s > 0) {
    b.width.push_back(w.width_s);
    while (static_cast<int>(b.width.size()) > 2 * config_.rr_history) b.width.pop_front();
  }
  if (awaited && judged && config_.cancel_when_qrs_regular) {
    // It came after all, on time and regular: the rhythm never changed, only its QRS was late.
    b.irregular = false;
    b.reason.clear();
    b.cause = Irregularity::kNone;
    ++b.cancelled;
    return;
  }
  // In F, a beat counts toward leaving it if its RR is that of the rhythm before the episode;
  // a new rhythm (a tachycardia, an ectopic atrial rhythm) is accepted only after
  // settle_beats regular beats.
  const bool as_before = !b.irregular || b.rr_at_entry <= 0 ||
                         (rr >= (1 - config_.premature_fraction) * b.rr_at_entry &&
                          rr <= (1 + config_.late_fraction) * b.rr_at_entry);
  if (as_before) ++b.regular_run;
  ++b.settled_run;
  if (b.irregular && (b.regular_run >= config_.recovery_beats || b.settled_run >= config_.settle_beats)) {
    b.irregular = false;
    b.reason.clear();
    b.cause = Irregularity::kNone;
  }
}

void CardiacStateMachine::OnValve(ValveEvent valve, double t_s) {
  valve_sensor_ = true;
  switch (valve) {
    case ValveEvent::kMitralCloses: break;  // contraction begins: A, which the R wave starts too
    case ValveEvent::kAorticOpens: aortic_opens_ = t_s; break;
    case ValveEvent::kAorticCloses: aortic_closes_ = t_s; break;
    case ValveEvent::kMitralOpens: mitral_opens_ = t_s; break;
  }
}

bool CardiacStateMachine::Judged() const {
  return static_cast<int>(beat_->rr.size()) >= std::min(3, config_.rr_history);
}

double CardiacStateMachine::LateRrS(double median) const {
  const double last = beat_->rr_s;
  return std::max((1 + config_.late_fraction) * median, last > 0 ? (1 + 0.5 * config_.late_fraction) * last : 0.0);
}

double CardiacStateMachine::LateOrSuddenRrS(double median) const {
  const double last = beat_->rr_s;
  return last > 0 ? std::min(LateRrS(median), last + config_.rr_change_fraction * median) : LateRrS(median);
}

void CardiacStateMachine::Tick(double now_s) {
  Beat& b = *beat_;
  if (b.last_r < 0 || b.rr.empty()) return;
  const double median = Median(b.rr);
  if (config_.overdue_latency_beats > 0 && Judged() && b.overdue_flagged_for != b.last_r) {
    // Had the beat been on time its QRS would have come by now: it is late, whatever comes.
    const double limit = LateOrSuddenRrS(median);
    const double due = limit + b.qrs_latency.Longest() + config_.overdue_margin_s;
    if (now_s - b.last_r > due) {
      char why[200];
      std::snprintf(why, sizeof why,
                    "late beat: no QRS %.3f s after the one at t = %.3f s (late from %.3f s, its QRS due by %.3f s; median RR %.3f s)",
                    now_s - b.last_r, b.last_r, limit, due, median);
      b.overdue_flagged_for = b.last_r;
      if (!b.irregular) b.timing_episode_after = b.last_r;
      EnterF(now_s, Irregularity::kLateBeat, why);
    }
  }
  if (config_.missing_qrs_rr <= 0 || b.missing_flagged_for == b.last_r) return;
  if (now_s - b.last_r > config_.missing_qrs_rr * median) {
    char why[160];
    std::snprintf(why, sizeof why, "missing QRS: none for %.3f s since t = %.3f s (median RR %.3f s)", now_s - b.last_r,
                  b.last_r, median);
    b.missing_flagged_for = b.last_r;
    if (!b.irregular) b.timing_episode_after = b.last_r;
    EnterF(now_s, Irregularity::kMissingQrs, why);
  }
}

CardiacPhase CardiacStateMachine::PhaseAt(double t) const {
  const Beat& b = *beat_;
  if (b.last_r < 0 || b.rr_s <= 0) return CardiacPhase::kUnknown;
  if (b.irregular) return CardiacPhase::kIrregularity;
  if (b.p_seen && t >= b.p_time) return CardiacPhase::kAtrialSystole;
  const double inf = std::numeric_limits<double>::infinity();
  const double b_start = valve_sensor_ ? (aortic_opens_ >= 0 ? aortic_opens_ : inf) : b.last_r + config_.isovolumic_contraction_s;
  if (t < b_start) return CardiacPhase::kIsovolumicContraction;
  const double c_start = valve_sensor_ ? (aortic_closes_ >= 0 ? aortic_closes_ : inf)
                                       : (b.t_seen ? b.t_time + config_.t_wave_end_s : inf);
  if (t < c_start) return CardiacPhase::kEjection;
  const double d_start = valve_sensor_ ? (mitral_opens_ >= 0 ? mitral_opens_ : inf) : c_start + config_.isovolumic_relaxation_s;
  if (t < d_start) return CardiacPhase::kIsovolumicRelaxation;
  return CardiacPhase::kVentricularFilling;
}

}  // namespace beatsync::safety
