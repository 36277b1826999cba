// The P and T waves: pairs of maxima at W_{2^4}/W_{2^5} in the windows after each QRS.
#include "beatsync/ecg_detector/detector.hpp"

#include <algorithm>
#include <cmath>

#include "detector_scales.hpp"

namespace beatsync::ecg {

using namespace detail;

void EcgDetector::DetectPT(const Maximum& m) {
  if (!rhythm_->last_qrs_t) return;
  const bool in_t = m.t > *rhythm_->last_qrs_t + 0.1 && m.t <= t_window_end_;
  const bool in_p = !p_found_ && m.t >= p_window_start_ && m.t <= p_window_end_;
  if (!in_t && !in_p) {
    pt_window_.clear();
    return;
  }
  // A P or T wave is a pair of maxima of opposite sign and similar size (its rising and
  // falling edge); the pair's strength is the weaker of the two.
  const Maximum* partner = nullptr;
  for (const Maximum& a : pt_window_) {
    if (a.value * m.value >= 0 || m.t - a.t > kPtPairWindowS) continue;
    // A P wave's edges both come after the T wave: at a fast rate the T window ends close to
    // the P wave, and the T wave's falling edge with the P wave's rising one is a pair too
    // (65 ms early at 120 bpm).
    if (in_p && a.t <= (t_wave_end_ > 0 ? t_wave_end_ : p_window_start_)) continue;
    if (!partner || std::fabs(a.value) > std::fabs(partner->value)) partner = &a;
  }
  if (partner) {
    Pair p{*partner, m};
    const double strength = std::min(std::fabs(partner->value), std::fabs(m.value));
    // The strongest pair of the window wins; it is decided when the window closes.
    if (in_t) {
      if (!t_best_ || strength > t_best_strength_) {
        t_best_ = p;
        t_best_strength_ = strength;
      }
    } else if (!p_best_ || strength > p_best_strength_) {
      p_best_ = p;
      p_best_strength_ = strength;
    }
  }
  pt_window_.push_back(m);
  while (!pt_window_.empty() && m.t - pt_window_.front().t > kPtPairWindowS) pt_window_.pop_front();
}

void EcgDetector::ClosePWindow(std::vector<EcgWaveEvent>* out) {
  if (p_best_ && p_best_strength_ >= options_.pt_threshold_fraction * p_level_) {
    p_level_ += options_.level_adaptation * (p_best_strength_ - p_level_);
    out->push_back({EcgWaveKind::kP, ZeroCrossingTime(*p_best_, kQrsScale), current_input_t_, rhythm_->rr_s, p_best_strength_});
  }
  p_best_.reset();
  p_found_ = true;
}

void EcgDetector::CloseTWindow(double /*now*/, std::vector<EcgWaveEvent>* out) {
  if (t_best_ && t_best_strength_ >= options_.pt_threshold_fraction * t_level_) {
    t_level_ += options_.level_adaptation * (t_best_strength_ - t_level_);
    out->push_back({EcgWaveKind::kT, ZeroCrossingTime(*t_best_, kQrsScale), current_input_t_, rhythm_->rr_s, t_best_strength_});
    t_wave_end_ = t_best_->b.t;
  }
  t_best_.reset();
  t_window_end_ = -1;
}

}  // namespace beatsync::ecg
