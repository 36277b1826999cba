// An ECG wave event as the detector emits it and the predictors and the safety monitor use it.
#pragma once

#include <algorithm>
#include <cstddef>
#include <deque>

namespace beatsync {

enum class EcgWaveKind { kP, kQrs, kT };

inline const char* ToString(EcgWaveKind k) {
  switch (k) {
    case EcgWaveKind::kP: return "P";
    case EcgWaveKind::kQrs: return "QRS";
    case EcgWaveKind::kT: return "T";
  }
  return "?";
}

struct EcgWaveEvent {
  EcgWaveKind kind = EcgWaveKind::kQrs;
  double wave_time_s = 0;   // estimated time of the wave's peak
  double detected_s = 0;    // when the detector decided (>= wave_time_s)
  double rr_s = 0;          // the detector's current RR estimate (0 until known)
  double amplitude = 0;     // detector-specific strength of the detection
  // QRS: the time between the two modulus maxima of opposite sign that bracket the R wave (a
  // measure of the QRS's width: a ventricular beat's is wider); 0 when not measured.
  double width_s = 0;
  // QRS: the correlation (-1..1) of its shape with the dominant beat's, the detector's running
  // template of the beats like it; a ventricular or aberrant beat matches poorly. 1 when not
  // measured (the first beat).
  double template_match = 1;
  // A QRS that replaces the detector's previous QRS: that one was another wave (a large P
  // wave before a long PR interval), and this is its beat. Consumers drop the previous QRS.
  bool revises_previous = false;
};

// How long after its R wave a QRS is known: the longest decision latency (detected_s -
// wave_time_s) of the last `beats` QRS. A QRS not known by the R wave's time plus this is
// overdue: its beat is later than that, whatever comes.
class QrsLatencyWindow {
 public:
  QrsLatencyWindow() = default;
  explicit QrsLatencyWindow(std::size_t beats) : beats_(beats) {}
  void Add(const EcgWaveEvent& qrs) {
    if (beats_ == 0) return;
    latency_.push_back(std::max(0.0, qrs.detected_s - qrs.wave_time_s));
    while (latency_.size() > beats_) latency_.pop_front();
  }
  bool empty() const { return latency_.empty(); }
  // 0 before any QRS.
  double Longest() const { return latency_.empty() ? 0.0 : *std::max_element(latency_.begin(), latency_.end()); }

 private:
  std::size_t beats_ = 64;
  std::deque<double> latency_;
};

}  // namespace beatsync
