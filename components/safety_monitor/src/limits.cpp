#include "beatsync/safety_monitor/limits.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace beatsync::safety {

const char* ToString(LimitFault f) {
  switch (f) {
    case LimitFault::kNone: return "none";
    case LimitFault::kNotFinite: return "value not finite";
    case LimitFault::kFutureStamp: return "stamp from the future";
    case LimitFault::kStaleSample: return "stale sample";
    case LimitFault::kOutOfOrder: return "sample out of order";
    case LimitFault::kToolTissue: return "tool past the tissue surface";
    case LimitFault::kTrackingError: return "tracking error";
    case LimitFault::kCommandMagnitude: return "command magnitude";
    case LimitFault::kCommandSlew: return "command slew";
    case LimitFault::kUnauthorisedWriter: return "unauthorised writer";
  }
  return "?";
}

void LimitsConfig::Describe(config::Schema<LimitsConfig>& s) {
  s.Field("max_future_s", &LimitsConfig::max_future_s, "a stamp this far after now is from the future, s",
          config::InRange(0.0, 10.0));
  s.Field("max_age_s", &LimitsConfig::max_age_s, "a sample acquired longer ago is stale, s", config::InRange(0.001, 60.0));
  s.Field("tissue_margin_m", &LimitsConfig::tissue_margin_m, "the tool may not pass the predicted POI by more, m",
          config::InRange(0.0, 0.05));
  s.Field("max_tracking_error_m", &LimitsConfig::max_tracking_error_m,
          "|tool - (POI + surgeon offset)| above this while tracking is a fault, m", config::InRange(0.0001, 1.0));
  s.Field("tracking_error_after_s", &LimitsConfig::tracking_error_after_s,
          "the tracking-error bound applies once tracking has lasted this long, s", config::InRange(0.0, 600.0));
  s.Field("max_current_a", &LimitsConfig::max_current_a, "|command current| above this is a fault, A",
          config::InRange(0.0, 1000.0));
  s.Field("max_slew_a_per_s", &LimitsConfig::max_slew_a_per_s,
          "command change faster than this is a fault, A/s (0: off; the laws here step rail to rail in a period)",
          config::InRange(0.0, 1e9));
  s.Field("min_slew_interval_s", &LimitsConfig::min_slew_interval_s,
          "the slew is measured over at least this (the control period), s", config::InRange(1e-4, 1.0));
}

std::optional<LimitViolation> Limits::OnSample(const std::string& topic, const std::string& writer, double now_s,
                                               double stamp_s, unsigned long long seq, std::initializer_list<double> values) {
  char why[200];
  auto fault = [&](LimitFault f) { return LimitViolation{f, topic, topic + ": " + ToString(f) + ": " + why, now_s}; };
  int i = 0;
  for (double v : values) {
    if (!std::isfinite(v)) {
      std::snprintf(why, sizeof why, "value %d of seq %llu from '%s' is %g", i, seq, writer.c_str(), v);
      return fault(LimitFault::kNotFinite);
    }
    ++i;
  }
  if (stamp_s > now_s + config_.max_future_s) {
    std::snprintf(why, sizeof why, "seq %llu from '%s' acquired %.1f ms after now", seq, writer.c_str(), (stamp_s - now_s) * 1e3);
    return fault(LimitFault::kFutureStamp);
  }
  if (now_s - stamp_s > config_.max_age_s) {
    std::snprintf(why, sizeof why, "seq %llu from '%s' acquired %.1f ms ago (limit %.0f ms)", seq, writer.c_str(),
                  (now_s - stamp_s) * 1e3, config_.max_age_s * 1e3);
    return fault(LimitFault::kStaleSample);
  }
  Last& last = last_[topic + "\n" + writer];
  // A writer that started again (a restarted node) counts from 0 with newer stamps: a new run of
  // its sequence, not samples out of order.
  const bool restarted = seq < last.seq && stamp_s > last.stamp_s;
  if (last.stamp_s > -1e299 && !restarted && (seq <= last.seq || stamp_s < last.stamp_s)) {
    std::snprintf(why, sizeof why, "seq %llu stamped %.6f s from '%s' after seq %llu stamped %.6f s", seq, stamp_s,
                  writer.c_str(), last.seq, last.stamp_s);
    return fault(LimitFault::kOutOfOrder);
  }
  last = {seq, stamp_s};
  return std::nullopt;
}

void Limits::SetTracking(bool tracking, double now_s) {
  if (tracking && !tracking_) tracking_since_ = now_s;
  tracking_ = tracking;
}

std::optional<LimitViolation> Limits::OnToolPosition(double now_s, double stamp_s, double position_m) {
  if (!poi_at_) return std::nullopt;
  // No prediction covers the state (its horizon ended: the predictor is silent, and its
  // stream's line has retracted): nothing to check against.
  const std::optional<double> predicted = poi_at_(stamp_s);
  if (!predicted) return std::nullopt;
  const double poi = *predicted;
  char why[200];
  const double past = position_m - poi;
  if (past > config_.tissue_margin_m) {
    std::snprintf(why, sizeof why, "robot/state: tool at %.2f mm is %.2f mm past the predicted POI (margin %.2f mm)",
                  position_m * 1e3, past * 1e3, config_.tissue_margin_m * 1e3);
    return LimitViolation{LimitFault::kToolTissue, "robot/state", std::string(ToString(LimitFault::kToolTissue)) + ": " + why, now_s};
  }
  if (tracking_ && offset_m_ && now_s - tracking_since_ >= config_.tracking_error_after_s) {
    const double error = position_m - (poi + *offset_m_);
    if (std::fabs(error) > config_.max_tracking_error_m) {
      std::snprintf(why, sizeof why, "robot/state: tool %.2f mm from POI + offset (limit %.2f mm)", error * 1e3,
                    config_.max_tracking_error_m * 1e3);
      return LimitViolation{LimitFault::kTrackingError, "robot/state",
                            std::string(ToString(LimitFault::kTrackingError)) + ": " + why, now_s};
    }
  }
  return std::nullopt;
}

std::optional<LimitViolation> Limits::OnCommand(const std::string& writer, double now_s, double stamp_s, double current_a) {
  char why[200];
  auto fault = [&](LimitFault f) {
    return LimitViolation{f, "robot/command", "robot/command: " + std::string(ToString(f)) + ": " + why, now_s};
  };
  if (std::fabs(current_a) > config_.max_current_a) {
    std::snprintf(why, sizeof why, "%.3f A from '%s' (limit %.3f A)", current_a, writer.c_str(), config_.max_current_a);
    last_command_[writer] = {stamp_s, current_a};
    return fault(LimitFault::kCommandMagnitude);
  }
  auto it = last_command_.find(writer);
  if (config_.max_slew_a_per_s > 0 && it != last_command_.end() && stamp_s > it->second.stamp_s) {
    const double slew = std::fabs(current_a - it->second.current_a) /
                        std::max(stamp_s - it->second.stamp_s, config_.min_slew_interval_s);
    if (slew > config_.max_slew_a_per_s) {
      std::snprintf(why, sizeof why, "%.3f -> %.3f A in %.1f ms from '%s': %.0f A/s (limit %.0f A/s)", it->second.current_a,
                    current_a, (stamp_s - it->second.stamp_s) * 1e3, writer.c_str(), slew, config_.max_slew_a_per_s);
      last_command_[writer] = {stamp_s, current_a};
      return fault(LimitFault::kCommandSlew);
    }
  }
  last_command_[writer] = {stamp_s, current_a};
  return std::nullopt;
}

}  // namespace beatsync::safety
