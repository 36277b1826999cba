// The cardiac phase from the detected ECG waves (no DDS, explicit time): after a QRS the
// ventricles contract isovolumically (A), then eject (B) until the end of the T wave, relax
// isovolumically (C), fill (D), and the atria contract after the P wave (E). A beat whose RR
// departs from the running median by more than a tolerance is an irregularity (F). The phase
// boundaries are the waves plus fixed durations; the detector reports waves ~100 ms late, so
// the phase is known that late too (the full state machine comes with the safety drills).
#pragma once

#include <deque>
#include <string>

#include "beatsync/common/cardiac_phase.hpp"
#include "beatsync/common/config.hpp"
#include "beatsync/common/ecg_wave.hpp"
#include "beatsync/common/qrs_revision.hpp"

namespace beatsync::safety {

using beatsync::CardiacPhase;  // paper 002 Fig. 8 (beatsync/common/cardiac_phase.hpp)

struct CardiacPhaseConfig {
  double isovolumic_contraction_s = 0.05;  // A: from the R wave
  double t_wave_end_s = 0.08;              // B ends this long after the T wave's peak
  double isovolumic_relaxation_s = 0.08;   // C: after B
  double rr_tolerance = 0.2;               // |RR - median| / median above this: irregular
  int rr_history = 8;                      // beats in the running median
  static void Describe(config::Schema<CardiacPhaseConfig>& s);
};

class CardiacPhaseTracker {
 public:
  explicit CardiacPhaseTracker(const CardiacPhaseConfig& config = {}) : config_(config) {}
  void OnWave(const EcgWaveEvent& wave);
  // The phase at time t (>= the last wave's time).
  CardiacPhase PhaseAt(double t_s) const;
  double rr_s() const { return beat_->rr_s; }
  double heart_rate_bpm() const { return beat_->rr_s > 0 ? 60.0 / beat_->rr_s : 0.0; }
  bool irregular() const { return beat_->irregular; }

 private:
  CardiacPhaseConfig config_;
  // What the R waves say: undone with the QRS the detector revises (qrs_revision.hpp).
  struct Beat {
    double last_r = -1, rr_s = 0;
    bool irregular = false;
    std::deque<double> rr;
  };
  RevisableState<Beat> beat_;
  double last_t_ = -1, last_p_ = -1;
};

}  // namespace beatsync::safety
