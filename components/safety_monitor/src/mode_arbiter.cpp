#include "beatsync/safety_monitor/mode_arbiter.hpp"

#include <cstdio>

namespace beatsync::safety {

ModeArbiter::ModeArbiter(std::vector<std::string> topics, const StreamWatchOptions& streams,
                         const CardiacStateConfig& cardiac, const LimitsConfig& limits, int resume_beats,
                         const ForecastWatchConfig& forecast)
    : streams_(std::move(topics), streams),
      cardiac_(cardiac),
      limits_(limits),
      forecast_(forecast),
      recovery_s_(streams.recovery_s),
      latch_(streams.latch),
      resume_beats_(resume_beats) {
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
  } else if (forecast_.broken()) {
    decision_ = {Mode::kFeedbackOnly, "motion off its forecast: " + forecast_.reason(), "us/poi"};
  } else {
    decision_ = streams_.decision();
  }
  const bool follows = decision_.mode == Mode::kTracking || decision_.mode == Mode::kFeedbackOnly;
  if (!follows) {
    if (ever_followed_) retracted_after_tracking_ = true;
    healthy_at_beat_.reset();
  } else if (retracted_after_tracking_ && cardiac_.beats() == 0) {
    retracted_after_tracking_ = false;  // no ECG at this site: no beats to wait for
  } else if (retracted_after_tracking_) {
    if (!healthy_at_beat_) healthy_at_beat_ = cardiac_.beats();
    const std::int64_t seen = cardiac_.beats() - *healthy_at_beat_;
    if (seen < resume_beats_) {
      char what[96];
      std::snprintf(what, sizeof what, "recovering: every input healthy; %lld of %d beats seen since",
                    static_cast<long long>(seen), resume_beats_);
      decision_ = {Mode::kRetract, what, "ecg/wave"};
    } else {
      retracted_after_tracking_ = false;
    }
  }
  if (decision_.mode == Mode::kTracking || decision_.mode == Mode::kFeedbackOnly) ever_followed_ = true;
  limits_.SetTracking(decision_.mode == Mode::kTracking, now_s);
  forecast_.SetArmed(decision_.mode == Mode::kTracking);
  return decision_;
}

}  // namespace beatsync::safety
