#include "beatsync/bench/predict.hpp"

#include <chrono>

namespace beatsync::bench {

std::string EstimatorLabel(const std::string& method_label) {
  const auto comma = method_label.find(", ");
  return comma == std::string::npos ? method_label : method_label.substr(comma + 2);
}

std::vector<NamedEstimator> PredictionMethods(const World& world, const std::vector<system::MethodConfig>& own,
                                              const std::vector<std::string>& own_sets) {
  using motion::Prediction;
  using motion::Upsampling;
  const sim::Scenario& sc = world.scenario;
  motion::EstimatorConfig base;
  base.kind = motion::EstimatorKind::kPipeline;
  base.pipeline.sensor_delay_s = world.system.sensor.delay_s;
  base.pipeline.sensor_period_s = 1.0 / world.system.sensor.rate_hz;
  // "Predetermined" cycle length for previous motion: the initial rate, as measured before the run.
  base.pipeline.initial_period_s = 60.0 / sc.heart.rate_bpm;
  base.pipeline.previous_cycle.period_s = 60.0 / sc.heart.rate_bpm;
  base.pipeline.previous_cycle.horizon_steps = 50;  // paper 002: horizon 50, order 6
  base.pipeline.previous_cycle.order = 6;
  // Paper 002 splits breathing off below 1.0 Hz at a 2 Hz heart rate: half the heart rate.
  base.pipeline.previous_cycle.breathing_cutoff_hz = 0.5 * sc.heart.rate_bpm / 60.0;
  std::vector<NamedEstimator> out;
  auto add = [&](std::string label, bool paper, std::string ref, Upsampling up, Prediction pr, bool f_motion = false) {
    NamedEstimator m{{std::move(label), paper, std::move(ref)}, base};
    m.config.pipeline.upsampling = up;
    m.config.pipeline.prediction = pr;
    m.config.pipeline.frequency_from_motion = f_motion;
    // Paper 000's prior on r_l falls with the harmonic.
    m.config.pipeline.ekf.amplitude_prior_falls_with_harmonic = f_motion;
    out.push_back(std::move(m));
  };
  add("CI+PM", true, "paper 001 Table III", Upsampling::kHermite, Prediction::kPreviousMotion);
  add("EKF+PM", true, "paper 001 Table III", Upsampling::kEkf, Prediction::kPreviousMotion);
  add("CI+EKF", true, "paper 001 Table III", Upsampling::kHermite, Prediction::kEkf);
  add("EKF+EKF", true, "paper 001 Table III", Upsampling::kEkf, Prediction::kEkf);
  add("CI+EKF(f)", true, "paper 000 sec. IV-C", Upsampling::kHermite, Prediction::kEkf, true);
  add("CI+PC", true, "paper 002 sec. IV-A", Upsampling::kHermite, Prediction::kPreviousCycle);
  add("CI+PC+ECG", true, "paper 002 sec. IV-B", Upsampling::kHermite, Prediction::kPreviousCycleEcg);
  const std::size_t papers = out.size();
  for (const system::MethodConfig& m : own) {
    const std::string label = EstimatorLabel(m.label);
    bool seen = false;
    for (std::size_t i = papers; i < out.size(); ++i) seen = seen || out[i].spec.label == label;
    if (seen) continue;
    NamedEstimator e{{label, false, ""}, system::EstimatorFor(m, world.system.sensor)};
    for (const auto& s : own_sets) config::ApplyOverride(e.config, s, "--own-set");
    out.push_back(std::move(e));
  }
  return out;
}

PredictReport RunPredictBench(const World& world, const std::vector<NamedEstimator>& methods) {
  const auto wall_start = std::chrono::steady_clock::now();
  const sim::Scenario& sc = world.scenario;
  const double dt = 1.0 / world.system.loop.control_rate_hz;
  const int horizon = world.system.loop.horizon_steps;
  PredictReport report;
  report.scenario = sc.name;
  report.seed = static_cast<long>(sc.seed);
  report.duration_s = sc.duration_s;
  std::vector<std::unique_ptr<motion::MotionEstimator>> estimators;
  for (const auto& m : methods) estimators.push_back(motion::MakeEstimator(m.config));
  std::vector<std::vector<double>> err_now(methods.size()), err_h(methods.size());
  std::size_t next_meas = 0, next_wave = 0;
  const auto ticks = static_cast<long>(sc.duration_s / dt);
  for (long k = 0; k < ticks; ++k) {
    const double t = static_cast<double>(k) * dt;
    while (next_meas < world.poi_measurements.size() && world.poi_measurements[next_meas].t_available_s <= t) {
      const auto& m = world.poi_measurements[next_meas++];
      for (auto& e : estimators) e->AddMeasurement({m.t_acquired_s, m.value_mm, m.valid});
    }
    while (next_wave < world.waves.size() && world.waves[next_wave].detected_s <= t) {
      for (auto& e : estimators) e->AddWave(world.waves[next_wave]);
      ++next_wave;
    }
    const bool scored = t >= world.system.loop.tracking_start_s && t + horizon * dt <= sc.duration_s;
    const double truth_now = scored ? world.heart.PoiMm(t) : 0.0;
    const double truth_h = scored ? world.heart.PoiMm(t + horizon * dt) : 0.0;
    for (std::size_t i = 0; i < estimators.size(); ++i) {
      estimators[i]->Advance(t, dt);
      if (!scored) continue;
      err_now[i].push_back(estimators[i]->EstimateAt(t) - truth_now);
      err_h[i].push_back(estimators[i]->EstimateAt(t + horizon * dt) - truth_h);
    }
  }
  for (std::size_t i = 0; i < methods.size(); ++i) {
    PredictRow row;
    row.method = methods[i].spec.label;
    row.paper_method = methods[i].spec.paper_method;
    row.paper_ref = methods[i].spec.paper_ref;
    row.now = ComputeErrorMetrics(err_now[i]);
    row.horizon = ComputeErrorMetrics(err_h[i]);
    report.rows.push_back(row);
  }
  report.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return report;
}

}  // namespace beatsync::bench
