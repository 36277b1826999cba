#include "beatsync/safety_monitor/cardiac_phase.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace beatsync::safety {

void CardiacPhaseConfig::Describe(config::Schema<CardiacPhaseConfig>& s) {
  s.Field("isovolumic_contraction_s", &CardiacPhaseConfig::isovolumic_contraction_s, "A after the R wave, s",
          config::InRange(0.0, 0.3));
  s.Field("t_wave_end_s", &CardiacPhaseConfig::t_wave_end_s, "ejection ends this long after the T peak, s",
          config::InRange(0.0, 0.3));
  s.Field("isovolumic_relaxation_s", &CardiacPhaseConfig::isovolumic_relaxation_s, "C duration, s",
          config::InRange(0.0, 0.3));
  s.Field("rr_tolerance", &CardiacPhaseConfig::rr_tolerance, "irregular above this relative RR deviation",
          config::InRange(0.01, 1.0));
  s.Field("rr_history", &CardiacPhaseConfig::rr_history, "beats in the running median", config::IntInRange(1, 100));
}

void CardiacPhaseTracker::OnWave(const EcgWaveEvent& w) {
  switch (w.kind) {
    case EcgWaveKind::kQrs: {
      // A QRS older than the last one (a beat filled from a second lead, decided late) says
      // nothing about the current beat.
      if (!w.revises_previous && beat_->last_r >= 0 && w.wave_time_s <= beat_->last_r) break;
      beat_.BeforeQrs(w.revises_previous);  // a revision forgets the QRS it replaces
      Beat& b = *beat_;
      if (b.last_r >= 0) {
        const double rr = w.wave_time_s - b.last_r;
        if (!b.rr.empty()) {
          std::vector<double> sorted(b.rr.begin(), b.rr.end());
          std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
          const double median = sorted[sorted.size() / 2];
          b.irregular = std::fabs(rr - median) > config_.rr_tolerance * median;
        }
        b.rr.push_back(rr);
        while (static_cast<int>(b.rr.size()) > config_.rr_history) b.rr.pop_front();
        b.rr_s = rr;
      }
      b.last_r = w.wave_time_s;
      last_t_ = -1;
      last_p_ = -1;
      break;
    }
    case EcgWaveKind::kT:
      if (beat_->last_r >= 0 && w.wave_time_s > beat_->last_r) last_t_ = w.wave_time_s;
      break;
    case EcgWaveKind::kP:
      if (beat_->last_r >= 0 && w.wave_time_s > beat_->last_r) last_p_ = w.wave_time_s;
      break;
  }
}

CardiacPhase CardiacPhaseTracker::PhaseAt(double t) const {
  if (beat_->last_r < 0 || beat_->rr_s <= 0) return CardiacPhase::kUnknown;
  if (beat_->irregular) return CardiacPhase::kIrregularity;
  if (last_p_ >= 0 && t >= last_p_) return CardiacPhase::kAtrialSystole;
  if (t < beat_->last_r + config_.isovolumic_contraction_s) return CardiacPhase::kIsovolumicContraction;
  if (last_t_ < 0) return CardiacPhase::kEjection;  // the T wave not (yet) seen
  const double ejection_end = last_t_ + config_.t_wave_end_s;
  if (t < ejection_end) return CardiacPhase::kEjection;
  if (t < ejection_end + config_.isovolumic_relaxation_s) return CardiacPhase::kIsovolumicRelaxation;
  return CardiacPhase::kVentricularFilling;
}

}  // namespace beatsync::safety
