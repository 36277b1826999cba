// How long the predictor has forecast without a valid POI measurement. Its prediction is valid
// only while that stays within max_coast_s: a frozen or corrupted image stream (every frame
// invalid) ends in a retraction, not in a forecast that drifts from the heart for ever. Time is
// the arrival time of the measurements on the predictor's clock, s.
#pragma once

#include <optional>

namespace beatsync::motion {

class CoastLimit {
 public:
  // max_coast_s 0: no limit.
  explicit CoastLimit(double max_coast_s) : max_coast_s_(max_coast_s) {}

  void OnMeasurement(double arrival_s, bool valid) {
    if (valid) last_valid_s_ = arrival_s;
  }
  // Coasting since the last valid measurement's arrival (0 before the first: the estimator
  // is not ready then anyway).
  double coasting_s(double now_s) const { return last_valid_s_ ? now_s - *last_valid_s_ : 0.0; }
  bool Exceeded(double now_s) const { return max_coast_s_ > 0 && coasting_s(now_s) > max_coast_s_; }
  double max_coast_s() const { return max_coast_s_; }

 private:
  double max_coast_s_;
  std::optional<double> last_valid_s_;
};

}  // namespace beatsync::motion
