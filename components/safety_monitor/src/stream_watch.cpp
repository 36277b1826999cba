#include "beatsync/safety_monitor/stream_watch.hpp"

#include <cstdio>

namespace beatsync::safety {

const char* ToString(Mode m) {
  switch (m) {
    case Mode::kTracking: return "TRACKING";
    case Mode::kFeedbackOnly: return "FEEDBACK_ONLY";
    case Mode::kRetract: return "RETRACT";
    case Mode::kEstop: return "ESTOP";
  }
  return "?";
}

namespace {
const char* Describe(StreamFault f) {
  switch (f) {
    case StreamFault::kNone: return "ok";
    case StreamFault::kDeadlineMissed: return "deadline missed";
    case StreamFault::kLivelinessLost: return "writer not alive";
    case StreamFault::kUnmatched: return "writer gone";
    case StreamFault::kInvalid: return "samples not valid";
  }
  return "?";
}
}  // namespace

StreamWatch::StreamWatch(std::vector<std::string> topics, StreamWatchOptions options)
    : topics_(std::move(topics)), options_(options) {
  for (const auto& t : topics_) streams_[t];
  Decide(0.0);
}

void StreamWatch::OnSample(const std::string& topic, double t_s, bool valid) {
  auto it = streams_.find(topic);
  if (it == streams_.end()) return;
  Stream& s = it->second;
  if (!valid) {
    if (s.started && s.fault == StreamFault::kNone) OnFault(topic, StreamFault::kInvalid, t_s);
    return;
  }
  s.started = true;
  if (s.gap_open) {  // the stream is back within the ride-through time
    s.gap_open = false;
    ++ridden_through_;
    char what[128];
    std::snprintf(what, sizeof what, "; rode through a %.0f ms gap in %s at t = %.3f s", (t_s - s.last_sample_t) * 1e3,
                  topic.c_str(), s.last_sample_t);
    last_ride_ = what;
  }
  s.last_sample_t = t_s;
  if (s.fault != StreamFault::kNone) {  // a sample: alive and in deadline again
    s.last_fault = s.fault;
    s.last_fault_t = s.fault_t;
    s.clean_since = t_s;
    s.fault = StreamFault::kNone;
  }
  Decide(t_s);
}

void StreamWatch::Tick(double t_s) {
  // A gap that outlasted the ride-through time is the missed deadline it began as.
  for (auto& [topic, s] : streams_)
    if (s.gap_open && t_s - s.last_sample_t > RideThrough(topic)) {
      s.gap_open = false;
      s.fault = StreamFault::kDeadlineMissed;
      s.fault_t = t_s;
    }
  Decide(t_s);
}

void StreamWatch::OnFault(const std::string& topic, StreamFault fault, double t_s) {
  auto it = streams_.find(topic);
  if (it == streams_.end() || !it->second.started) return;  // a stream that never started is "waiting"
  Stream& s = it->second;
  if (fault == StreamFault::kDeadlineMissed && s.fault == StreamFault::kNone && RideThrough(topic) > 0) {
    s.gap_open = true;
    Tick(t_s);  // a fault only if the gap is already longer than the ride-through time
    return;
  }
  if ((fault == StreamFault::kLivelinessLost || fault == StreamFault::kUnmatched) && s.fault == StreamFault::kNone &&
      t_s - s.last_sample_t <= options_.alive_evidence_s)
    return;
  s.gap_open = false;
  s.fault = fault;
  s.fault_t = t_s;
  Decide(t_s);
}

void StreamWatch::Decide(double t_s) {
  if (latched_) {
    decision_ = *latched_;
    return;
  }
  std::string waiting;
  for (const auto& t : topics_) {
    const Stream& s = streams_.at(t);
    if (s.started && s.fault != StreamFault::kNone) {
      char when[32];
      std::snprintf(when, sizeof when, " at t = %.3f s", s.fault_t);
      decision_ = {Mode::kRetract, t + ": " + Describe(s.fault) + when, t};
      if (tracked_ && options_.latch) latched_ = decision_;
      return;
    }
    if (!s.started) waiting += (waiting.empty() ? "" : ", ") + t;
  }
  {
    for (const auto& t : topics_) {
      const Stream& s = streams_.at(t);
      if (t_s - s.clean_since < options_.recovery_s) {
        char what[96];
        std::snprintf(what, sizeof what, " at t = %.3f s; clean since t = %.3f s", s.last_fault_t, s.clean_since);
        decision_ = {Mode::kRetract, "recovering: " + t + ": " + Describe(s.last_fault) + what, t};
        return;
      }
    }
  }
  if (!waiting.empty()) {
    decision_ = {Mode::kRetract, "waiting for " + waiting, ""};
    return;
  }
  decision_ = {Mode::kTracking, "every stream alive and in deadline" + last_ride_, ""};
  tracked_ = true;
}

}  // namespace beatsync::safety
