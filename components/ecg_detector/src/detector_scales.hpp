// The detector's fixed scales and windows, shared by its files (detector.cpp: the resampling
// and the wavelet maxima; detector_qrs.cpp: the QRS decision; detector_pt.cpp: P and T).
#pragma once

namespace beatsync::ecg::detail {
constexpr int kQrsScale = 4;   // W_{2^4}: QRS pairs, and P/T pairs
constexpr int kRScale = 2;     // W_{2^2}: R wave zero crossing
constexpr int kShapeScale = 3; // W_{2^3}: the QRS shape the beat template compares
constexpr double kLearnS = 2.0;
constexpr double kHistoryS = 4.0;
constexpr double kPtPairWindowS = 0.25;
}  // namespace beatsync::ecg::detail
