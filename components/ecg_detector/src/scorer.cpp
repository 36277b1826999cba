#include "beatsync/ecg_detector/scorer.hpp"

#include "beatsync/common/qrs_revision.hpp"

#include <algorithm>
#include <cmath>

namespace beatsync::ecg {

void BeatScore::Add(const BeatScore& o) {
  tp += o.tp;
  fn += o.fn;
  fp += o.fp;
  latency_s.insert(latency_s.end(), o.latency_s.begin(), o.latency_s.end());
}

namespace {
// Greedy matching in time order: each reference event takes the nearest free detection in
// the window. Returns, per detection, the index of the reference it matched (-1 if none).
std::vector<long> Match(const std::vector<double>& ref, const std::vector<double>& det, double window_s) {
  std::vector<long> owner(det.size(), -1);
  std::size_t lo = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    while (lo < det.size() && det[lo] < ref[i] - window_s) ++lo;
    long best = -1;
    double best_d = window_s + 1e-12;
    for (std::size_t j = lo; j < det.size() && det[j] <= ref[i] + window_s; ++j) {
      if (owner[j] >= 0) continue;
      const double d = std::fabs(det[j] - ref[i]);
      if (d < best_d) {
        best_d = d;
        best = static_cast<long>(j);
      }
    }
    if (best >= 0) owner[static_cast<std::size_t>(best)] = static_cast<long>(i);
  }
  return owner;
}
}  // namespace

BeatScore ScoreBeats(const std::vector<double>& reference, const std::vector<EcgWaveEvent>& detections,
                     double window_s, double start_s, double end_s, const std::vector<Interval>& excluded) {
  auto counted = [&](double t) {
    if (t < start_s || t > end_s) return false;
    for (const Interval& x : excluded)
      if (t >= x.begin_s && t <= x.end_s) return false;
    return true;
  };
  QrsSequence<const EcgWaveEvent*> qrs;  // a revision replaces the QRS it revises
  for (const auto& e : detections)
    if (e.kind == EcgWaveKind::kQrs) qrs.Add(&e, e.revises_previous);
  const std::vector<const EcgWaveEvent*> events(qrs.begin(), qrs.end());
  std::vector<double> det;
  for (const EcgWaveEvent* e : events) det.push_back(e->wave_time_s);
  // The detector reports in decision order; match in time order.
  std::vector<std::size_t> order(det.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return det[a] < det[b]; });
  std::vector<double> sorted(det.size());
  for (std::size_t i = 0; i < order.size(); ++i) sorted[i] = det[order[i]];
  const auto owner = Match(reference, sorted, window_s);
  BeatScore s;
  std::vector<bool> ref_matched(reference.size(), false);
  for (std::size_t j = 0; j < sorted.size(); ++j) {
    if (owner[j] >= 0) {
      const double r = reference[static_cast<std::size_t>(owner[j])];
      ref_matched[static_cast<std::size_t>(owner[j])] = true;
      if (counted(r)) {
        ++s.tp;
        s.latency_s.push_back(events[order[j]]->detected_s - r);
      }
    } else if (counted(sorted[j])) {
      ++s.fp;
      s.fp_times_s.push_back(sorted[j]);
    }
  }
  for (std::size_t i = 0; i < reference.size(); ++i)
    if (!ref_matched[i] && counted(reference[i])) {
      ++s.fn;
      s.fn_times_s.push_back(reference[i]);
    }
  return s;
}

WaveScore ScoreWaves(const std::vector<double>& truth, const std::vector<EcgWaveEvent>& detections, EcgWaveKind kind,
                     double window_s, double start_s, double end_s) {
  std::vector<double> det;
  for (const auto& e : detections)
    if (e.kind == kind) det.push_back(e.wave_time_s);
  std::sort(det.begin(), det.end());
  const auto owner = Match(truth, det, window_s);
  WaveScore s;
  for (double t : truth)
    if (t >= start_s && t <= end_s) ++s.truth;
  for (std::size_t j = 0; j < det.size(); ++j) {
    if (owner[j] >= 0) {
      const double t = truth[static_cast<std::size_t>(owner[j])];
      if (t >= start_s && t <= end_s) {
        ++s.matched;
        s.timing_error_s.push_back(det[j] - t);
      }
    } else if (det[j] >= start_s && det[j] <= end_s) {
      ++s.extra;
    }
  }
  return s;
}

bool IsEctopic(char label) {
  switch (label) {
    case 'A': case 'a': case 'J': case 'S':  // supraventricular ectopic (AAMI S)
    case 'V': case 'E':                      // ventricular ectopic (AAMI V)
    case 'F':                                // fusion of ventricular and normal (AAMI F)
      return true;
    default: return false;
  }
}

void RhythmScore::Add(const RhythmScore& o) {
  ectopic += o.ectopic;
  found += o.found;
  entries += o.entries;
  false_entries += o.false_entries;
  false_in_sinus += o.false_in_sinus;
  hours += o.hours;
  hours_in_f += o.hours_in_f;
  delay_s.insert(delay_s.end(), o.delay_s.begin(), o.delay_s.end());
  for (const auto& [cause, n] : o.false_by_cause) false_by_cause[cause] += n;
}

RhythmScore ScoreRhythm(const std::vector<AnnotatedBeat>& beats, const std::vector<RhythmEpisode>& episodes,
                        double duration_s, double latency_s, int clean_beats, const std::vector<Interval>& excluded) {
  RhythmScore s;
  s.hours = duration_s / 3600.0;
  s.episodes = episodes;
  // The first episode that is open at some time in [a, b], if any.
  auto open_in = [&](double a, double b) -> const RhythmEpisode* {
    auto it = std::lower_bound(episodes.begin(), episodes.end(), a,
                               [](const RhythmEpisode& e, double t) { return e.end_s <= t; });
    return it != episodes.end() && it->begin_s <= b ? &*it : nullptr;
  };
  for (std::size_t i = 0; i < beats.size(); ++i) {
    if (!IsEctopic(beats[i].label)) continue;
    const double r = beats[i].t_s;
    const double until = (i + 1 < beats.size() ? beats[i + 1].t_s : duration_s) + latency_s;
    ++s.ectopic;
    const RhythmEpisode* e = open_in(r, until);
    if (!e) {
      s.missed_s.push_back(r);
      continue;
    }
    ++s.found;
    if (e->begin_s > r) s.delay_s.push_back(e->begin_s - r);  // not open at the R wave: an entry
  }
  // The index of the nearest ectopic beat at or before each beat, and at or after it.
  std::vector<long> prev(beats.size(), -1), next(beats.size(), -1);
  long last = -1;
  for (std::size_t i = 0; i < beats.size(); ++i) {
    if (IsEctopic(beats[i].label)) last = static_cast<long>(i);
    prev[i] = last;
  }
  last = -1;
  for (std::size_t i = beats.size(); i-- > 0;) {
    if (IsEctopic(beats[i].label)) last = static_cast<long>(i);
    next[i] = last;
  }
  for (const RhythmEpisode& e : episodes) {
    ++s.entries;
    s.hours_in_f += (std::min(e.end_s, duration_s) - std::min(e.begin_s, duration_s)) / 3600.0;
    if (std::any_of(excluded.begin(), excluded.end(),
                    [&](const Interval& x) { return e.begin_s >= x.begin_s && e.begin_s < x.end_s; }))
      continue;
    // The reference beat just before the entry.
    auto it = std::upper_bound(beats.begin(), beats.end(), e.begin_s,
                               [](double t, const AnnotatedBeat& b) { return t < b.t_s; });
    if (it == beats.begin()) continue;  // before the first beat: nothing to compare
    const long k = static_cast<long>(it - beats.begin()) - 1;
    const bool near_before = prev[static_cast<std::size_t>(k)] >= 0 && k - prev[static_cast<std::size_t>(k)] < clean_beats;
    const long after = k + 1 < static_cast<long>(beats.size()) ? next[static_cast<std::size_t>(k + 1)] : -1;
    const bool near_after = after >= 0 && after - k <= clean_beats;
    if (near_before || near_after) continue;
    ++s.false_entries;
    s.false_entry_s.push_back(e.begin_s);
    ++s.false_by_cause[e.cause];
    const std::string& rhythm = beats[static_cast<std::size_t>(k)].rhythm;
    if (rhythm == "(N" || rhythm == "(SBR" || rhythm == "(P" || rhythm.empty()) ++s.false_in_sinus;
  }
  return s;
}

}  // namespace beatsync::ecg
