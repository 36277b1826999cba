#include "beatsync/bench/track.hpp"

#include <chrono>
#include <cmath>
#include <limits>

#include "beatsync/bench/model_oracle.hpp"
#include "beatsync/bench/predict.hpp"
#include "beatsync/controller/feedback.hpp"
#include "beatsync/controller/prediction.hpp"
#include "beatsync/haptic_master/surgeon_script.hpp"
#include "beatsync/motion_predictor/hermite.hpp"
#include "beatsync/motion_predictor/signal_history.hpp"
#include "beatsync/simulator/sensor.hpp"

namespace beatsync::bench {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

motion::EstimatorConfig Pipeline(const World& world, motion::Upsampling up, motion::Prediction pr) {
  motion::EstimatorConfig c;
  for (const auto& m : PredictionMethods(world, {}))
    if (m.config.kind == motion::EstimatorKind::kPipeline && m.config.pipeline.upsampling == up &&
        m.config.pipeline.prediction == pr && !m.config.pipeline.frequency_from_motion)
      c = m.config;
  return c;
}

// Paper 002's RHMPC as the paper rows run it: the loop's horizon, Q2 = 1e7 per m^2 against R = 1
// per A^2 (or N^2), the weights of our own LQ-MPC files: on seed 99's exact-reference row both
// plants track to 0.02-0.05 mm with no saturation; ten times more halves that error again but
// saturates the actuator (docs/results.md).
control::RhmpcConfig PaperRhmpc(int horizon) {
  control::RhmpcConfig r;
  r.horizon = horizon;
  r.q_output = 1e7;
  r.q_rest = 0.0;
  r.r = 1.0;
  return r;
}
}  // namespace

TrackMethod OwnTrackMethod(const World& world, const system::MethodConfig& method, const std::vector<std::string>& own_sets) {
  TrackMethod m;
  m.label = method.label;
  m.estimator = system::EstimatorFor(method, world.system.sensor);
  for (const auto& s : own_sets) config::ApplyOverride(m.estimator, s, "--own-set");
  m.law = system::LawFor(method, world.system);
  return m;
}

std::vector<TrackMethod> TrackMethods(const World& world, const robot::PlantConfig& plant,
                                      const std::vector<system::MethodConfig>& own,
                                      const std::vector<std::string>& own_sets) {
  using motion::Prediction;
  using motion::Upsampling;
  (void)plant;  // the input limits are the plant's (TrackingLaw applies them)
  std::vector<TrackMethod> rows;
  const int loop_horizon = std::max(world.system.loop.horizon_steps, 1);
  // A paper's row: its law as the paper configures it, resolved in the system as ours are.
  auto paper = [&](std::string label, std::string ref, std::optional<PaperFigures> fig, LawKind law) {
    system::MethodConfig c;
    c.label = label;
    c.law.law = law;
    c.law.rhmpc = PaperRhmpc(loop_horizon);
    TrackMethod m = OwnTrackMethod(world, c);
    m.paper_method = true;
    m.paper_ref = std::move(ref);
    m.paper = fig;
    return m;
  };
  switch (world.scenario.paper) {
    case sim::PaperTable::kBowthorpe2016: {
      auto m = paper("GPC, CI+EKF(f)", "paper 000 Table I", PaperFigures{1.27, 3.17, 7.18, kNaN}, LawKind::kGpc);
      m.estimator = Pipeline(world, Upsampling::kHermite, Prediction::kEkf);
      m.estimator.pipeline.frequency_from_motion = true;
      m.estimator.pipeline.ekf.amplitude_prior_falls_with_harmonic = true;
      rows.push_back(m);
      break;
    }
    case sim::PaperTable::kBowthorpeMultirate: {
      struct R {
        const char* label;
        LawKind law;
        Upsampling up;
        Prediction pr;
        Sensing sensing;
        PaperFigures fig;
      };
      // Paper 001 Table III (its text swaps SP I CI+PM's ISE and peak; the table is used).
      const R table[] = {
          {"P, CI+PM", LawKind::kProportional, Upsampling::kHermite, Prediction::kPreviousMotion, Sensing::kRegisteredPoi, {1.23, 2.39, 4.34, kNaN}},
          {"P, EKF+PM", LawKind::kProportional, Upsampling::kEkf, Prediction::kPreviousMotion, Sensing::kRegisteredPoi, {1.07, 1.99, 5.44, kNaN}},
          {"P, CI+EKF", LawKind::kProportional, Upsampling::kHermite, Prediction::kEkf, Sensing::kRegisteredPoi, {1.14, 2.13, 4.38, kNaN}},
          {"P, EKF+EKF", LawKind::kProportional, Upsampling::kEkf, Prediction::kEkf, Sensing::kRegisteredPoi, {0.99, 1.51, 3.62, kNaN}},
          {"SP I, CI+PM", LawKind::kSmithOne, Upsampling::kExternal, Prediction::kPreviousMotion, Sensing::kDistance, {4.46, 24.8, 11.3, kNaN}},
          {"SP I, CI+EKF", LawKind::kSmithOne, Upsampling::kExternal, Prediction::kEkf, Sensing::kDistance, {4.45, 22.7, 9.39, kNaN}},
          {"SP II, CI+PM", LawKind::kSmithTwo, Upsampling::kExternal, Prediction::kPreviousMotion, Sensing::kDistance, {3.10, 13.3, 8.36, kNaN}},
          {"SP II, CI+EKF", LawKind::kSmithTwo, Upsampling::kExternal, Prediction::kEkf, Sensing::kDistance, {1.92, 5.94, 8.36, kNaN}},
          {"SP II F, CI+EKF", LawKind::kSmithTwo, Upsampling::kHermite, Prediction::kEkf, Sensing::kRegisteredPoi, {1.65, 4.39, 6.28, kNaN}},
      };
      for (const R& r : table) {
        auto m = paper(r.label, "paper 001 Table III", r.fig, r.law);
        m.sensing = r.sensing;
        m.estimator = Pipeline(world, r.up == Upsampling::kExternal ? Upsampling::kHermite : r.up, r.pr);
        m.estimator.pipeline.upsampling = r.up;
        rows.push_back(m);
      }
      break;
    }
    case sim::PaperTable::kBebek2007: {
      // Paper 002's receding-horizon MPC is our LQ-MPC law (one label per law).
      auto exact = paper("LQ-MPC, exact reference", "paper 002 Table I (RHMPC)", PaperFigures{kNaN, kNaN, 1.732, 0.295}, LawKind::kRhmpc);
      exact.exact_reference = true;
      rows.push_back(exact);
      auto pc = paper("LQ-MPC, CI+PC", "paper 002 Table I (RHMPC)", PaperFigures{kNaN, kNaN, 3.826, 0.726}, LawKind::kRhmpc);
      pc.estimator = Pipeline(world, Upsampling::kHermite, Prediction::kPreviousCycle);
      rows.push_back(pc);
      auto ecg = paper("LQ-MPC, CI+PC+ECG", "paper 002 Table I (RHMPC)", PaperFigures{kNaN, kNaN, 3.066, 0.533}, LawKind::kRhmpc);
      ecg.estimator = Pipeline(world, Upsampling::kHermite, Prediction::kPreviousCycleEcg);
      rows.push_back(ecg);
      break;
    }
    case sim::PaperTable::kNone: {
      auto p = paper("P, EKF+EKF", "paper 001 Table III", std::nullopt, LawKind::kProportional);
      p.estimator = Pipeline(world, Upsampling::kEkf, Prediction::kEkf);
      rows.push_back(p);
      break;
    }
  }
  for (const auto& m : own) rows.push_back(OwnTrackMethod(world, m, own_sets));
  return rows;
}

TrackMethod FindTrackMethod(const std::vector<TrackMethod>& methods, const std::string& label) {
  std::string known;
  for (const auto& m : methods) {
    if (m.label == label) return m;
    known += (known.empty() ? "'" : ", '") + m.label + "'";
  }
  throw InputError("no method '" + label + "' for this scenario (there are: " + known + ")");
}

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
  std::vector<double> errors, inputs;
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
      ++next_wave;
    }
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
      prediction.values[j] = method.exact_reference ? world.heart.PoiMm(tj) : estimator->EstimateAt(tj);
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
    }
    if (trace) {
      trace->t_s.push_back(t);
      trace->surgeon_mm.push_back(s_mm);
      trace->distance_mm.push_back(tool_mm - poi_mm);
      trace->error_mm.push_back(error);
      trace->poi_mm.push_back(poi_mm);
      trace->tool_mm.push_back(tool_mm);
      trace->input.push_back(u);
    }
    robot.Step(u, dt);
  }
  TrackRow row;
  row.method = method.label;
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
