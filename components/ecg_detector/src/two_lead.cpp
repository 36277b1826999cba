#include "beatsync/ecg_detector/two_lead.hpp"

#include "beatsync/common/stats.hpp"

#include <algorithm>
#include <cmath>

namespace beatsync::ecg {

namespace {
constexpr std::size_t kRrIntervals = 8;

bool AnyWithin(const QrsSequence<double>& times, double t, double window) {
  for (double x : times)
    if (std::fabs(x - t) <= window) return true;
  return false;
}
}  // namespace

void TwoLeadOptions::Describe(config::Schema<TwoLeadOptions>& s) {
  s.Field("decide_after_s", &TwoLeadOptions::decide_after_s,
          "a second-lead QRS is decided this long after it, s (the primary's reports come by then)",
          config::InRange(0.0, 2.0));
  s.Field("match_s", &TwoLeadOptions::match_s, "QRS of the two leads this close are one beat, s",
          config::InRange(0.01, 0.3));
  s.Field("max_wait_rr", &TwoLeadOptions::max_wait_rr,
          "a second-lead QRS waits for the primary's next beat at most this many RR", config::InRange(0.5, 5.0));
  s.Field("min_rr_fraction", &TwoLeadOptions::min_rr_fraction,
          "a filled beat lies at least this fraction of RR from every beat reported", config::InRange(0.1, 1.0));
  s.Field("rhythm_tolerance", &TwoLeadOptions::rhythm_tolerance,
          "... and within this fraction of RR of one RR after the last beat before it", config::InRange(0.0, 2.0));
  s.Field("min_precision", &TwoLeadOptions::min_precision,
          "fraction of the second lead's recent QRS the primary also had, while beating", config::InRange(0.0, 1.0));
  s.Field("size_ratio", &TwoLeadOptions::size_ratio,
          "a filled QRS is within this factor of the second lead's typical QRS size (0: any size)",
          config::InRange(0.0, 100.0));
  s.Field("quality_beats", &TwoLeadOptions::quality_beats,
          "the second lead's agreement is judged over this many primary beats", config::IntInRange(1, 1000));
  s.Field("min_agreement", &TwoLeadOptions::min_agreement,
          "fraction of those the second lead must have seen before it may fill a beat", config::InRange(0.0, 1.0));
}

TwoLeadDetector::TwoLeadDetector(double sample_rate_hz, const DetectorOptions& detector, const TwoLeadOptions& options)
    : options_(options),
      sample_rate_hz_(sample_rate_hz),
      primary_(sample_rate_hz, detector),
      secondary_(sample_rate_hz, detector) {}

void TwoLeadDetector::Push(const float* primary, const float* secondary, std::size_t n, double t_first_s,
                           std::vector<EcgWaveEvent>* out) {
  if (n == 0) return;
  scratch_.clear();
  primary_.Push(primary, n, t_first_s, &scratch_);
  OnPrimary(scratch_, out);
  scratch_.clear();
  secondary_.Push(secondary, n, t_first_s, &scratch_);
  OnSecondary(scratch_);
  const double now = t_first_s + static_cast<double>(n - 1) / sample_rate_hz_;
  JudgeAgreement(now);
  Decide(now, out);
}

void TwoLeadDetector::OnPrimary(const std::vector<EcgWaveEvent>& waves, std::vector<EcgWaveEvent>* out) {
  for (EcgWaveEvent e : waves) {
    if (e.kind == EcgWaveKind::kQrs) {
      // A revised QRS that was judged already is judged again.
      if (primary_qrs_.Add(e.wave_time_s, e.revises_previous))
        primary_judged_ = std::min(primary_judged_, primary_qrs_.size() - 1);
      primary_judged_ -= std::min(primary_judged_, primary_qrs_.dropped_oldest());
      // The revised QRS is still the last one reported unless a filled beat came after it;
      // then the revision cannot be expressed and the new QRS is reported as a beat of its own.
      if (e.revises_previous && !last_reported_primary_) e.revises_previous = false;
      Report(e, out);
      last_reported_primary_ = true;
    } else {
      out->push_back(e);
    }
  }
}

void TwoLeadDetector::OnSecondary(const std::vector<EcgWaveEvent>& waves) {
  for (const EcgWaveEvent& e : waves) {
    if (e.kind != EcgWaveKind::kQrs) continue;
    // The revised QRS, if still undecided, is not a beat to fill.
    if (e.revises_previous && !secondary_qrs_.empty() && !pending_.empty() &&
        pending_.back().wave_time_s == secondary_qrs_.back())
      pending_.pop_back();
    secondary_qrs_.Add(e.wave_time_s, e.revises_previous);
    pending_.push_back(e);
  }
}

void TwoLeadDetector::JudgeAgreement(double now) {
  // A primary beat is judged once the second lead has had the time to report it.
  while (primary_judged_ < primary_qrs_.size() && primary_qrs_[primary_judged_] + options_.decide_after_s <= now) {
    Judge(&agreement_, AnyWithin(secondary_qrs_, primary_qrs_[primary_judged_], options_.match_s));
    ++primary_judged_;
  }
}

void TwoLeadDetector::Judge(std::deque<bool>* record, bool good) const {
  record->push_back(good);
  while (static_cast<int>(record->size()) > options_.quality_beats) record->pop_front();
}

bool TwoLeadDetector::Reliable(const std::deque<bool>& record, double min_fraction) const {
  if (static_cast<int>(record.size()) < options_.quality_beats) return min_fraction <= 0;
  const auto good = std::count(record.begin(), record.end(), true);
  return static_cast<double>(good) >= min_fraction * static_cast<double>(record.size());
}

double TwoLeadDetector::Rr() const {
  // The median of the last intervals between the beats reported, in time order.
  if (reported_.size() < 2) return 0;
  std::vector<double> t(reported_.begin(), reported_.end());
  std::sort(t.begin(), t.end());
  std::vector<double> rr;
  for (std::size_t i = t.size() > kRrIntervals + 1 ? t.size() - kRrIntervals - 1 : 0; i + 1 < t.size(); ++i)
    rr.push_back(t[i + 1] - t[i]);
  return UpperMedian(std::move(rr));
}

void TwoLeadDetector::Report(const EcgWaveEvent& qrs, std::vector<EcgWaveEvent>* out) {
  reported_.Add(qrs.wave_time_s, qrs.revises_previous);
  out->push_back(qrs);
}

void TwoLeadDetector::Decide(double now, std::vector<EcgWaveEvent>* out) {
  while (!pending_.empty()) {
    // Wait until the primary has decided this stretch: its own latency, a candidate it still
    // holds, and its search-back, which looks for a missed beat (searchback_rr - 1) RR after it.
    const double rr_now = Rr();
    const double wait =
        std::max(options_.decide_after_s, (primary_.options().searchback_rr - 1.0) * rr_now + options_.match_s);
    if (pending_.front().wave_time_s + wait > now) break;
    const auto held = primary_.held_time_s();
    if (held && *held <= pending_.front().wave_time_s + options_.match_s) break;
    // ... and until its next beat has come (or clearly will not), to see the gap around this one.
    const bool next_known = !primary_qrs_.empty() && primary_qrs_.back() > pending_.front().wave_time_s + options_.match_s;
    if (!next_known && pending_.front().wave_time_s + options_.max_wait_rr * rr_now > now) break;
    EcgWaveEvent c = pending_.front();
    pending_.pop_front();
    const double rr = rr_now;
    if (AnyWithin(primary_qrs_, c.wave_time_s, options_.match_s)) {  // the primary has it
      Judge(&precision_, true);
      matched_amplitude_.push_back(c.amplitude);
      while (static_cast<int>(matched_amplitude_.size()) > options_.quality_beats) matched_amplitude_.pop_front();
      continue;
    }
    // A second-lead QRS the primary does not have while the primary is beating around it
    // (a beat within 1.5 RR on either side) is mostly the second lead's false detection.
    bool before = false, after = false;
    for (double p : primary_qrs_) {
      before = before || (p < c.wave_time_s && p > c.wave_time_s - 1.5 * rr);
      after = after || (p > c.wave_time_s && p < c.wave_time_s + 1.5 * rr);
    }
    const bool precise_enough = Reliable(precision_, options_.min_precision);
    if (before && after) Judge(&precision_, false);
    if (!Reliable(agreement_, options_.min_agreement) || !precise_enough || rr <= 0) continue;
    // ... and it looks like the second lead's beats: of their size within size_ratio (a
    // noise burst or a T wave taken for a QRS rarely is).
    if (options_.size_ratio > 0 && !matched_amplitude_.empty()) {
      const double typical = UpperMedian({matched_amplitude_.begin(), matched_amplitude_.end()});
      if (c.amplitude < typical / options_.size_ratio || c.amplitude > typical * options_.size_ratio) continue;
    }
    // In a gap: no beat reported within min_rr_fraction of the RR on either side.
    bool crowded = false;
    for (double r : reported_)
      if (std::fabs(r - c.wave_time_s) < options_.min_rr_fraction * rr) crowded = true;
    if (crowded) continue;
    // ... and where the rhythm puts a beat: about one RR after the last beat before it.
    double last_before = -1e9;
    for (double r : reported_)
      if (r < c.wave_time_s) last_before = std::max(last_before, r);
    if (std::fabs(c.wave_time_s - last_before - rr) > options_.rhythm_tolerance * rr) continue;
    c.detected_s = now;
    c.rr_s = rr;
    c.revises_previous = false;
    Report(c, out);
    last_reported_primary_ = false;
    ++filled_;
  }
}

}  // namespace beatsync::ecg
