// The R-wave clock: which beat a time falls in, and where the next R wave will be.
#include "beatsync/motion_predictor/beat_template.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace beatsync::motion {

bool BeatTemplateEstimator::BeatAround(double t, double* r_k, double* r_next, double rr_shift, bool latency_bound) const {
  if (r_waves_.empty() || t < r_waves_.front()) return false;
  auto it = std::upper_bound(r_waves_.begin(), r_waves_.end(), t);
  *r_k = *(it - 1);
  if (it != r_waves_.end()) {
    *r_next = *it;
    return true;
  }
  if (rr_->predicted <= 0) return false;
  // Past the last detected R wave: later R waves come at the predicted RR, the first of them
  // no earlier than the detector's latency allows (a late beat stretches diastole). The bound
  // moves with now, so the estimate slides rather than jumps.
  const double first =
      std::max({rr_->predicted + rr_shift, 0.5 * rr_->predicted,
                latency_bound ? EarliestUndetectedR() - *r_k : -std::numeric_limits<double>::infinity()});
  if (*r_k + first > t) {
    *r_next = *r_k + first;
    return true;
  }
  double r = *r_k + first;
  while (r + rr_->predicted <= t) r += rr_->predicted;
  *r_k = r;
  *r_next = r + rr_->predicted;
  return true;
}

double BeatTemplateEstimator::EarliestUndetectedR() const {
  if (config_.overdue_latency_beats <= 0 || qrs_latency_.empty()) return -std::numeric_limits<double>::infinity();
  return now_ - qrs_latency_.Longest();
}

}  // namespace beatsync::motion
