#include "beatsync/safety_monitor/mode_arbiter.hpp"

#include <cstdio>

namespace beatsync::safety {

ModeArbiter::ModeArbiter(std::vector<std::string> topics, const StreamWatchOptions& streams,
                         const CardiacStateConfig& cardiac, const LimitsConfig& limits)
    : streams_(std::move(topics), streams),
      cardiac_(cardiac),
      limits_(limits),
      recovery_s_(streams.recovery_s),
      latch_(streams.latch) {
  Decide(0.0);
}

bool ModeArbiter::IsEstop(const LimitViolation& v) {
  return v.fault == LimitFault::kToolTissue || (v.fault == LimitFault::kNotFinite && v.topic == "robot/state");
}

void ModeArbiter::OnViolation(const LimitViolation& v) {
  ++violations_;
  if (IsEstop(v)) {
    if (!estop_) estop_ = Decision{Mode::kEstop, v.reason, v.topic};
  } else {
    last_violation_ = v;
  }
  Decide(v.t_s);
}

const Decision& ModeArbiter::Decide(double now_s) {
  streams_.Tick(now_s);
  if (estop_) {
    decision_ = *estop_;
  } else if (last_violation_ && (latch_ || now_s - last_violation_->t_s < recovery_s_)) {
    char when[64];
    std::snprintf(when, sizeof when, " at t = %.3f s", last_violation_->t_s);
    decision_ = {Mode::kRetract, last_violation_->reason + when, last_violation_->topic};
  } else if (streams_.decision().mode != Mode::kTracking) {
    decision_ = streams_.decision();
  } else if (cardiac_.irregular()) {
    decision_ = {Mode::kFeedbackOnly, "irregularity: " + cardiac_.reason(), "ecg/wave"};
  } else {
    decision_ = streams_.decision();
  }
  limits_.SetTracking(decision_.mode == Mode::kTracking, now_s);
  return decision_;
}

}  // namespace beatsync::safety
