// The states of the cardiac cycle of paper 002 Fig. 8 (Bebek & Cavusoglu 2007): the simulated
// heart's truth and the safety monitor's estimate from the ECG are both one of these.
#pragma once

namespace beatsync {

enum class CardiacPhase {
  kUnknown,
  kIsovolumicContraction,  // A: from the R wave, the ventricles contract with the valves closed
  kEjection,               // B: until the end of the T wave
  kIsovolumicRelaxation,   // C
  kVentricularFilling,     // D
  kAtrialSystole,          // E: from the P wave
  kIrregularity,           // F: waves out of sequence, missing, or an RR out of bounds
};

inline const char* ToString(CardiacPhase p) {
  switch (p) {
    case CardiacPhase::kUnknown: return "unknown";
    case CardiacPhase::kIsovolumicContraction: return "A isovolumic contraction";
    case CardiacPhase::kEjection: return "B ejection";
    case CardiacPhase::kIsovolumicRelaxation: return "C isovolumic relaxation";
    case CardiacPhase::kVentricularFilling: return "D ventricular filling";
    case CardiacPhase::kAtrialSystole: return "E atrial systole";
    case CardiacPhase::kIrregularity: return "F irregularity";
  }
  return "?";
}

}  // namespace beatsync
