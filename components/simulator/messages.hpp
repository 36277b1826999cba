// The simulator node's samples from the simulated world's values: the truth, and (with
// poi_source: direct) the sensor model's measurement as us/poi.
#pragma once

#include "beatsync/common/run_clock.hpp"
#include "beatsync/idl/ImagingPubSubTypes.h"
#include "beatsync/idl/SimPubSubTypes.h"
#include "beatsync/idl/convert.hpp"
#include "beatsync/simulator/heart.hpp"
#include "beatsync/simulator/sensor.hpp"

namespace beatsync {

inline idl::SimTruth ToSimTruth(const sim::HeartTruth& h, double t_s, const RunClock& run) {
  idl::SimTruth s;
  s.header().stamp_acquired_ns(run.ToSystemNs(t_s));
  s.poi_m(1e-3 * h.poi_mm);
  s.heartbeat_m(1e-3 * h.heartbeat_mm);
  s.breathing_m(1e-3 * h.breathing_mm);
  s.beat_phase(h.beat_phase);
  s.rr_s(h.rr_s);
  s.last_r_wave_ns(run.ToSystemNs(h.last_r_s));
  s.cardiac_state(idl::ToIdl(h.state));
  s.arrhythmia(h.arrhythmia);
  return s;
}

// The measurement as a sonomicrometer (or any direct POI sensor) reports it; the tool where
// robot/state says it was at the measurement's time.
inline idl::PoiMeasurement ToPoiMeasurement(const sim::SensorSample& m, double tool_mm, const RunClock& run) {
  idl::PoiMeasurement p;
  p.header().stamp_acquired_ns(run.ToSystemNs(m.t_acquired_s));
  p.frame_seq(m.frame);
  p.valid(m.valid);
  p.confidence(m.valid ? 1.0f : 0.0f);
  p.reason(m.valid ? "" : "dropped by the sensor model");
  p.poi_position_m(1e-3 * m.value_mm);
  p.tool_tip_position_m(1e-3 * tool_mm);
  p.tool_poi_distance_m(1e-3 * (tool_mm - m.value_mm));
  return p;
}

}  // namespace beatsync
