// The newest prediction of the POI as the controller holds it: samples one control period apart
// from the prediction's own time t0 (motion/predicted's poi_m), read at any time within, or
// briefly past, its horizon. The live controller reads motion/predicted through this, and the
// bench's closed loop fills one from the estimator at every tick, so both run the same code.
#pragma once

#include <optional>
#include <vector>

namespace beatsync::control {

struct PredictionHorizon {
  double dt_s = 0.01;          // spacing of the samples (the control period)
  std::vector<double> values;  // the POI at t0 + j dt, j = 0 .. size - 1 (any one unit)

  // The POI at t0 + offset_s: linear between samples; before t0, the first sample; past the
  // last one, the last segment's slope continued (a stale prediction, briefly). Needs a sample.
  double At(double offset_s) const;
  // The same, but nullopt past the last sample: a stale prediction's extrapolated slope is not
  // a forecast (a dead predictor's last horizon, extrapolated 0.6 s, once put the predicted POI
  // 1.6 mm behind a retracting tool: a false ESTOP in deploy/drills/kill-predictor.yaml).
  std::optional<double> AtWithin(double offset_s) const;
};

}  // namespace beatsync::control
