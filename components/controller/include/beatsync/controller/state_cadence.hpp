// The control periods between the robot states a law acts on, from the states' own stamps.
//
// The robot ticks on the run's 10 ms grid; a tick that a host stall holds up is served late
// and the next one right after it (common/periodic.hpp), so two states can come a millisecond
// apart after a gap of three or four periods. A law that takes every state as one period then
// runs two cycles on one measurement after having run one over the gap: its observer's
// velocity is off by the gap's length, and the next commands swing between the input limits
// (docs/results.md, "A robot's stalled ticks": the tool past the tissue). So a state less
// than half a period after the one last acted on brings nothing new and gets no cycle, and one
// n periods after it is one cycle over n periods (LawInputs::periods). A gap longer than
// `max_periods` (beyond the robot's watchdog, when it no longer holds the last command but the
// tool on its own loop) counts as one period, as before: the observer's correction takes it.
#pragma once

#include <cstdint>
#include <optional>

namespace beatsync::control {

class StateCadence {
 public:
  // dt_s: the control period; max_periods: the longest gap propagated as held input (>= 1).
  StateCadence(double dt_s, int max_periods);
  // A state acquired at t_ns: 0 if it comes less than half a period after the last state acted
  // on (no cycle for it), else the periods since that one (1 for the first state, and for a
  // gap above max_periods). A state stamped before the last one acted on is 0 as well.
  int PeriodsAt(std::int64_t t_ns);
  // States given 0 so far.
  std::uint64_t skipped() const { return skipped_; }

 private:
  double dt_s_;
  int max_periods_;
  std::optional<std::int64_t> last_ns_;
  std::uint64_t skipped_ = 0;
};

}  // namespace beatsync::control
