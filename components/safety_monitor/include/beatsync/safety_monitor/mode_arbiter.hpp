// The safety monitor's mode (no DDS, explicit time), from what its three cores say, the most
// severe first:
//   ESTOP          a violation that must never resume by itself: the tool past the tissue
//                  surface (LimitFault::kToolTissue), or the robot's measured position not a
//                  number (its sensor failed). Latched until the monitor is restarted.
//   RETRACT        a stream fault that cannot be ridden through (StreamWatch), or any other
//                  limit fault (Limits: a bad, stale, out-of-order or future-stamped sample, the
//                  tracking error, the command's magnitude or slew). A limit fault holds RETRACT
//                  for the streams' recovery time after its last violation (unless latched).
//   FEEDBACK_ONLY  the cardiac state machine is in F (irregularity), or the motion broke from its
//                  forecast (ForecastWatch, armed while TRACKING): the controllers track the
//                  measured POI without prediction, until the machine's recovery beats or the
//                  forecast's recovery.
//   TRACKING       otherwise.
// After a RETRACT that followed tracking, TRACKING (or FEEDBACK_ONLY) comes back only once every
// input is healthy again and resume_beats QRS have come since: the loop re-engages on a beat it
// has seen, not in the middle of one it missed (where no QRS has ever come, a site without
// ECG, there is nothing to wait for).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "beatsync/safety_monitor/cardiac_state.hpp"
#include "beatsync/safety_monitor/forecast_watch.hpp"
#include "beatsync/safety_monitor/limits.hpp"
#include "beatsync/safety_monitor/stream_watch.hpp"

namespace beatsync::safety {

class ModeArbiter {
 public:
  ModeArbiter(std::vector<std::string> topics, const StreamWatchOptions& streams, const CardiacStateConfig& cardiac,
              const LimitsConfig& limits, int resume_beats = 2, const ForecastWatchConfig& forecast = {});

  StreamWatch& streams() { return streams_; }
  CardiacStateMachine& cardiac() { return cardiac_; }
  Limits& limits() { return limits_; }
  ForecastWatch& forecast() { return forecast_; }

  // A limit fault at v.t_s: ESTOP or RETRACT, as above.
  void OnViolation(const LimitViolation& v);
  // The mode now (also tells Limits whether tracking with prediction is on).
  const Decision& Decide(double now_s);
  const Decision& decision() const { return decision_; }
  // Whether a violation is an ESTOP one.
  static bool IsEstop(const LimitViolation& v);
  long violations() const { return violations_; }

 private:
  StreamWatch streams_;
  CardiacStateMachine cardiac_;
  Limits limits_;
  ForecastWatch forecast_;
  double recovery_s_;
  bool latch_;
  std::optional<Decision> estop_;
  std::optional<LimitViolation> last_violation_;
  Decision decision_;
  long violations_ = 0;
  int resume_beats_;
  bool retracted_after_tracking_ = false;
  bool ever_followed_ = false;
  std::optional<std::int64_t> healthy_at_beat_;  // the beat count when every input was healthy again
};

}  // namespace beatsync::safety
