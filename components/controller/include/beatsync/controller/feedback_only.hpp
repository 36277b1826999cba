// What the tool tracks in FEEDBACK_ONLY (the safety monitor's answer to an irregular rhythm,
// paper 002: the feedforward, the prediction, off): the POI's nearest approach toward the tool
// over the last window_s of measurements, held. Tracking the delayed measurement itself follows
// the heart 170 ms late and pushes the tool into the tissue (on the bench's record-119 scenario
// in FEEDBACK_ONLY: 5.6 mm past it with LQ-MPC); holding the surgeon's offset from the nearest
// the tissue came keeps the tool off it (2.7 mm at the closest) through the irregular beats, at
// the cost of not following them. The window slides, so slow drifts (breathing) are followed.
// The tool approaches from below (tool - POI > 0 is past the tissue surface), so the nearest
// approach is the window's minimum.
#pragma once

#include <deque>
#include <optional>
#include <utility>

namespace beatsync::control {

class FeedbackOnlyReference {
 public:
  explicit FeedbackOnlyReference(double window_s = 2.0) : window_s_(window_s) {}
  // A valid POI measurement acquired at t_s (any one unit).
  void Add(double t_s, double poi);
  // The held POI: the minimum over the measurements acquired in (newest - window_s, newest].
  std::optional<double> Held() const;

 private:
  double window_s_;
  std::deque<std::pair<double, double>> window_;  // (t, poi), increasing t; a monotone queue of minima
};

}  // namespace beatsync::control
