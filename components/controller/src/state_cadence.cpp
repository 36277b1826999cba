#include "beatsync/controller/state_cadence.hpp"

#include <algorithm>
#include <cmath>

namespace beatsync::control {

StateCadence::StateCadence(double dt_s, int max_periods) : dt_s_(dt_s), max_periods_(std::max(1, max_periods)) {}

int StateCadence::PeriodsAt(std::int64_t t_ns) {
  if (!last_ns_) {
    last_ns_ = t_ns;
    return 1;
  }
  const double periods = static_cast<double>(t_ns - *last_ns_) * 1e-9 / dt_s_;
  if (periods < 0.5) {
    ++skipped_;
    return 0;
  }
  last_ns_ = t_ns;
  const long n = std::lround(periods);
  return n > max_periods_ ? 1 : static_cast<int>(n);
}

}  // namespace beatsync::control
