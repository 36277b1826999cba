// Between the cores' plain types and the IDL types, once for every node: the cardiac phase,
// the ECG wave kinds and events (with the run clock's seconds for the stamps).
#pragma once

#include "beatsync/common/cardiac_phase.hpp"
#include "beatsync/common/ecg_wave.hpp"
#include "beatsync/common/run_clock.hpp"
#include "beatsync/idl/Ecg.h"

namespace beatsync::idl {

inline CardiacStateKind ToIdl(CardiacPhase p) {
  switch (p) {
    case CardiacPhase::kUnknown: return CARDIAC_UNKNOWN;
    case CardiacPhase::kIsovolumicContraction: return CARDIAC_A_ISOVOLUMIC_CONTRACTION;
    case CardiacPhase::kEjection: return CARDIAC_B_EJECTION;
    case CardiacPhase::kIsovolumicRelaxation: return CARDIAC_C_ISOVOLUMIC_RELAXATION;
    case CardiacPhase::kVentricularFilling: return CARDIAC_D_VENTRICULAR_FILLING;
    case CardiacPhase::kAtrialSystole: return CARDIAC_E_ATRIAL_SYSTOLE;
    case CardiacPhase::kIrregularity: return CARDIAC_F_IRREGULARITY;
  }
  return CARDIAC_UNKNOWN;
}

inline EcgWaveKind ToIdl(beatsync::EcgWaveKind k) {
  switch (k) {
    case beatsync::EcgWaveKind::kP: return WAVE_P;
    case beatsync::EcgWaveKind::kQrs: return WAVE_QRS;
    case beatsync::EcgWaveKind::kT: return WAVE_T;
  }
  return WAVE_QRS;
}

inline beatsync::EcgWaveKind FromIdl(EcgWaveKind k) {
  switch (k) {
    case WAVE_P: return beatsync::EcgWaveKind::kP;
    case WAVE_QRS: return beatsync::EcgWaveKind::kQrs;
    case WAVE_T: return beatsync::EcgWaveKind::kT;
  }
  return beatsync::EcgWaveKind::kQrs;
}

// An ecg/wave sample as the cores take it: its stamps in seconds of the run clock, on this
// node's clock (the writer's clock is `source_offset_ns` ahead of it: dds::ClockSync).
inline EcgWaveEvent FromIdl(const EcgWave& w, const RunClock& run, std::int64_t source_offset_ns) {
  EcgWaveEvent e;
  e.kind = FromIdl(w.kind());
  e.wave_time_s = run.ToSeconds(w.wave_time_ns() - source_offset_ns);
  e.detected_s = run.ToSeconds(w.detected_ns() - source_offset_ns);
  e.rr_s = w.rr_s();
  e.amplitude = w.amplitude();
  e.width_s = w.width_s();
  e.template_match = w.template_match();
  e.revises_previous = w.revises_previous();
  return e;
}

// The wave's own fields of ecg/wave (the header is the writer's).
inline void ToIdl(const EcgWaveEvent& e, const RunClock& run, EcgWave* out) {
  out->kind(ToIdl(e.kind));
  out->wave_time_ns(run.ToSystemNs(e.wave_time_s));
  out->detected_ns(run.ToSystemNs(e.detected_s));
  out->rr_s(e.rr_s);
  out->amplitude(e.amplitude);
  out->width_s(e.width_s);
  out->template_match(e.template_match);
  out->revises_previous(e.revises_previous);
}

}  // namespace beatsync::idl
