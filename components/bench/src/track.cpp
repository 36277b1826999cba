#include "beatsync/bench/track.hpp"

#include <chrono>
#include <cmath>

#include "beatsync/bench/model_oracle.hpp"
#include "beatsync/controller/feedback.hpp"
#include "beatsync/controller/feedback_only.hpp"
#include "beatsync/controller/prediction.hpp"
#include "beatsync/haptic_master/surgeon_script.hpp"
#include "beatsync/motion_predictor/hermite.hpp"
#include "beatsync/motion_predictor/signal_history.hpp"
#include "beatsync/safety_monitor/cardiac_state.hpp"
#include "beatsync/simulator/sensor.hpp"

namespace beatsync::bench {

TrackRow RunTrack(const World& world, const robot::PlantConfig& plant, const TrackMethod& method, TrackTrace* trace,
                  const robot::PlantConfig* design_plant) {
  const sim::Scenario& sc = world.scenario;
  const robot::PlantConfig& design = design_plant ? *design_plant : plant;
  const double dt = 1.0 / world.system.loop.control_rate_hz;
  const auto ticks = static_cast<long>(sc.duration_s / dt);
  const haptic::SurgeonScript surgeon(sc.surgeon);
  robot::SimulatedRobot robot(plant, static_cast<std::uint64_t>(sc.seed), 1e-3 * sim::ToolStartMm(world.heart, sc));

  std::unique_ptr<motion::MotionEstimator> estimator;
  if (method.model_oracle) {
    ModelOracleConfig oracle;
    oracle.noise_mm = sc.sensor.noise_mm;
    oracle.knows_breathing = method.oracle_knows_breathing;
    estimator = std::make_unique<ModelOracleEstimator>(world.heart, oracle);
  } else if (!method.exact_reference) {
    estimator = motion::MakeEstimator(method.estimator);
  }
  auto* external = dynamic_cast<motion::PipelineEstimator*>(estimator.get());
  if (external && method.estimator.pipeline.upsampling != motion::Upsampling::kExternal) external = nullptr;

  // Sensing for the Smith predictors: the delayed distance, upsampled by cubic interpolation.
  const double slow = 1.0 / sc.sensor.rate_hz;
  const double lag = sc.sensor.delay_s + 2.0 * slow;
  motion::HermiteUpsampler distance_up, poi_up;
  motion::SignalHistory robot_history(10.0);  // true tool position, mm (the encoder is real-time)
  sim::SensorModel distance_sensor(sc.sensor, sc.seed);
  std::vector<sim::SensorSample> distance_queue;

  control::TrackingLaw law(method.law, plant, design, dt, robot.position_m());

  std::size_t next_meas = 0, next_wave = 0;
  std::vector<double> errors, inputs, errors_fo, errors_tracking;
  // The safety monitor's cardiac state machine on the same waves (bench_safety_monitor): in F,
  // the law holds the surgeon's offset from the nearest approach of the measured POI, as the
  // live controllers do in FEEDBACK_ONLY (controller/feedback_only.hpp).
  safety::CardiacStateMachine cardiac;
  control::FeedbackOnlyReference held_poi;
  bool was_fo = false;
  double max_past = -1e300;
  TrackRow row;
  int saturated = 0;
  // The prediction the law reads, filled at every tick as the live predictor publishes it
  // (motion/predicted) and read through the same class as the live controller reads it.
  control::PredictionHorizon prediction{dt, std::vector<double>(static_cast<std::size_t>(law.reference_steps()) + 1)};

  for (long k = 0; k < ticks; ++k) {
    const double t = static_cast<double>(k) * dt;
    const double tool_mm = robot.position_m() * 1e3;
    robot_history.Add(t, tool_mm);

    // Sensor data available now.
    if (method.sensing == Sensing::kRegisteredPoi) {
      while (next_meas < world.poi_measurements.size() && world.poi_measurements[next_meas].t_available_s <= t) {
        const auto& m = world.poi_measurements[next_meas++];
        if (estimator) estimator->AddMeasurement({m.t_acquired_s, m.value_mm, m.valid});
        if (m.valid) poi_up.Add(m.t_acquired_s, m.value_mm);
        if (m.valid) held_poi.Add(m.t_acquired_s, m.value_mm);
      }
    } else {
      // A frame is taken at t_acq: the image shows the tool and the POI at that instant.
      while (distance_sensor.AcquisitionTime(distance_sensor.next_frame()) <= t) {
        const double ta = distance_sensor.AcquisitionTime(distance_sensor.next_frame());
        const double d = robot_history.At(ta).value_or(tool_mm) - world.heart.PoiMm(ta);
        distance_queue.push_back(distance_sensor.MeasureNext(d));
      }
      while (!distance_queue.empty() && distance_queue.front().t_available_s <= t) {
        const auto& m = distance_queue.front();
        if (m.valid) distance_up.Add(m.t_acquired_s, m.value_mm);
        distance_queue.erase(distance_queue.begin());
      }
    }
    while (next_wave < world.waves.size() && world.waves[next_wave].detected_s <= t) {
      if (estimator) estimator->AddWave(world.waves[next_wave]);
      if (sc.bench_safety_monitor) cardiac.OnWave(world.waves[next_wave]);
      ++next_wave;
    }
    if (sc.bench_safety_monitor) cardiac.Tick(t);
    const std::optional<double> held = held_poi.Held();
    const bool feedback_only = sc.bench_safety_monitor && cardiac.irregular() && held &&
                               method.sensing == Sensing::kRegisteredPoi && !method.exact_reference;
    // The delayed, upsampled distance D^- (tau = t - lag) and, for Approach 2, the delayed POI.
    const double tau = t - lag;
    std::optional<double> delayed_distance;
    if (method.sensing == Sensing::kDistance) {
      delayed_distance = distance_up.At(tau);
      if (delayed_distance && external) {
        if (auto r = robot_history.At(tau)) external->AddFastSample(tau, *r - *delayed_distance, dt);
      }
    } else if (auto p = poi_up.At(tau)) {
      if (auto r = robot_history.At(tau)) delayed_distance = *r - *p;
    }
    if (estimator) estimator->Advance(t, dt);

    const double s_mm = surgeon.OffsetMm(t);
    control::LawInputs in;
    in.measured_position_m = robot.MeasuredPosition();
    in.surgeon_offset_m = 1e-3 * s_mm;
    for (std::size_t j = 0; j < prediction.values.size(); ++j) {
      const double tj = t + static_cast<double>(j) * dt;
      prediction.values[j] = feedback_only          ? *held
                             : method.exact_reference ? world.heart.PoiMm(tj)
                                                      : estimator->EstimateAt(tj);
    }
    in.poi_m = [&](double offset_s) { return 1e-3 * prediction.At(offset_s); };
    if (delayed_distance) in.delayed_distance_m = 1e-3 * *delayed_distance;
    const double u = law.Update(in);
    if (std::fabs(u) >= plant.input_limit - 1e-12) ++saturated;

    const double poi_mm = world.heart.PoiMm(t);
    const double error = (tool_mm - poi_mm) - s_mm;
    if (t >= world.system.loop.tracking_start_s) {
      errors.push_back(error);
      inputs.push_back(u);
      (feedback_only ? errors_fo : errors_tracking).push_back(error);
      if (tool_mm - poi_mm > max_past) {
        max_past = tool_mm - poi_mm;
        row.max_past_tissue_t_s = t;
      }
      if (feedback_only) {
        row.max_past_feedback_only_mm = std::max(row.max_past_feedback_only_mm, tool_mm - poi_mm);
        row.feedback_only_s += dt;
        if (!was_fo) ++row.feedback_only_entries;
        if (row.first_feedback_only_s < 0) row.first_feedback_only_s = t;
      }
      was_fo = feedback_only;
    }
    if (trace) {
      trace->t_s.push_back(t);
      trace->surgeon_mm.push_back(s_mm);
      trace->distance_mm.push_back(tool_mm - poi_mm);
      trace->error_mm.push_back(error);
      trace->poi_mm.push_back(poi_mm);
      trace->tool_mm.push_back(tool_mm);
      trace->input.push_back(u);
      trace->feedback_only.push_back(feedback_only);
    }
    robot.Step(u, dt);
  }
  row.method = method.label;
  row.safety_monitor = sc.bench_safety_monitor;
  row.error_feedback_only = ComputeErrorMetrics(errors_fo);
  row.error_tracking = ComputeErrorMetrics(errors_tracking);
  row.max_past_tissue_mm = max_past;
  row.paper_method = method.paper_method;
  row.exact_reference = method.exact_reference;
  row.model_oracle = method.model_oracle;
  row.oracle_knows_breathing = method.oracle_knows_breathing;
  row.paper_ref = method.paper_ref;
  row.paper = method.paper;
  row.error = ComputeErrorMetrics(errors);
  double sq = 0;
  for (double v : inputs) sq += v * v;
  row.input_rms = inputs.empty() ? 0 : std::sqrt(sq / static_cast<double>(inputs.size()));
  row.saturated_steps = saturated;
  return row;
}

std::vector<TrackMethod> ModelOracleMethods(const std::vector<TrackMethod>& methods) {
  std::vector<TrackMethod> out;
  for (const TrackMethod& m : methods) {
    if (m.paper_method || m.exact_reference || m.model_oracle) continue;
    TrackMethod o = m;
    o.label = m.label.substr(0, m.label.find(", ")) + ", model oracle";
    o.model_oracle = true;
    out.push_back(o);
    o.label += ", breathing estimated";
    o.oracle_knows_breathing = false;
    out.push_back(o);
  }
  return out;
}

TrackReport RunTrackBench(const World& world, const robot::PlantConfig& plant, const std::vector<TrackMethod>& methods,
                          std::vector<TrackTrace>* traces, const robot::PlantConfig* design) {
  const auto start = std::chrono::steady_clock::now();
  TrackReport r;
  r.scenario = world.scenario.name;
  r.seed = static_cast<long>(world.scenario.seed);
  r.duration_s = world.scenario.duration_s;
  r.plant = plant.name;
  if (traces) traces->assign(methods.size(), {});
  for (std::size_t i = 0; i < methods.size(); ++i)
    r.rows.push_back(RunTrack(world, plant, methods[i], traces ? &(*traces)[i] : nullptr, design));
  r.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace beatsync::bench
