// The safety monitor node's limits on each sample it receives (safety/limits.hpp): which of an
// IDL sample's fields are its stamp and values, and what the loop's own values (the tool's
// position, the command, the prediction, the surgeon's offset) are checked against; and the
// forecasts and measurements the forecast watch compares (safety/forecast_watch.hpp).
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <type_traits>

#include "beatsync/common/clock.hpp"
#include "beatsync/common/run_clock.hpp"
#include "beatsync/controller/prediction.hpp"
#include "beatsync/idl/EcgPubSubTypes.h"
#include "beatsync/idl/ImagingPubSubTypes.h"
#include "beatsync/idl/MotionPubSubTypes.h"
#include "beatsync/idl/RobotPubSubTypes.h"
#include "beatsync/idl/TeleopPubSubTypes.h"
#include "beatsync/safety_monitor/forecast_watch.hpp"
#include "beatsync/safety_monitor/limits.hpp"

namespace beatsync {

class SampleLimits {
 public:
  // The tool-tissue check reads the newest valid motion/predicted, kept by `forecast`.
  SampleLimits(safety::Limits& limits, safety::ForecastWatch& forecast, const RunClock& run)
      : limits_(limits), forecast_(forecast), run_(run) {
    limits_.SetPrediction([this](double t_s) { return forecast_.NewestAt(t_s); });
  }

  // A sample of `topic` received at `now` (run seconds), written on a clock `source_offset_ns`
  // ahead of this node's (dds::ClockSync): the fault it shows, if any.
  template <typename Sample>
  std::optional<safety::LimitViolation> Check(const Sample& s, const std::string& topic, double now,
                                              std::int64_t source_offset_ns) {
    auto local_s = [&](std::int64_t ns) { return run_.ToSeconds(ns - source_offset_ns); };
    const auto& h = s.header();
    auto check = [&](double stamp_s, std::initializer_list<double> values) {
      return limits_.OnSample(topic, h.source_id(), now, stamp_s, h.seq(), values);
    };
    const double stamp = local_s(h.stamp_acquired_ns());
    if constexpr (std::is_same_v<Sample, idl::RobotState>) {
      if (auto v = check(stamp, {s.position_m(), s.velocity_m_s(), s.current_a(), s.command_current_a()})) return v;
      return forecast_.has_forecast() ? limits_.OnToolPosition(now, stamp, s.position_m()) : std::nullopt;
    } else if constexpr (std::is_same_v<Sample, idl::RobotCommand>) {
      if (auto v = check(stamp, {s.current_a(), s.reference_m()})) return v;
      return limits_.OnCommand(h.source_id(), now, stamp, s.current_a());
    } else if constexpr (std::is_same_v<Sample, idl::PredictedMotion>) {
      for (double x : s.poi_m())
        if (!std::isfinite(x)) return check(stamp, {x});
      if (auto v = check(stamp, {s.dt_s()})) return v;
      if (s.valid() && !s.poi_m().empty() && s.dt_s() > 0)
        forecast_.OnForecast(local_s(s.t0_ns()), control::PredictionHorizon{s.dt_s(), s.poi_m()});
      return std::nullopt;
    } else if constexpr (std::is_same_v<Sample, idl::SurgeonCommand>) {
      if (auto v = check(stamp, {s.offset_m(), s.offset_velocity_m_s()})) return v;
      limits_.SetSurgeonOffset(s.offset_m());
      return std::nullopt;
    } else if constexpr (std::is_same_v<Sample, idl::PoiMeasurement>) {
      if (!s.valid()) return check(stamp, {});
      if (auto v = check(stamp, {s.poi_position_m(), s.tool_poi_distance_m()})) return v;
      forecast_.OnMeasurement(stamp, s.poi_position_m(), now);
      return std::nullopt;
    } else if constexpr (std::is_same_v<Sample, idl::EcgWave>) {
      // A wave is stamped with its own time, which the detector decides up to a second later:
      // its decision time is the sample's acquisition.
      return check(local_s(s.detected_ns()), {s.rr_s(), s.amplitude()});
    } else {
      return check(stamp, {});
    }
  }

 private:
  safety::Limits& limits_;
  safety::ForecastWatch& forecast_;
  const RunClock& run_;
};

}  // namespace beatsync
