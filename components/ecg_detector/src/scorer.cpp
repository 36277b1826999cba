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

}  // namespace beatsync::ecg
