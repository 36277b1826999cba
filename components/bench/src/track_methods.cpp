// The tracking table's rows: the papers' baselines as the papers configure them (with their
// published figures) and our own method files, each resolved in the world's system.
#include <cmath>
#include <limits>

#include "beatsync/bench/predict.hpp"
#include "beatsync/bench/track.hpp"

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

std::vector<TrackMethod> TrackMethods(const World& world, const std::vector<system::MethodConfig>& own,
                                      const std::vector<std::string>& own_sets) {
  using motion::Prediction;
  using motion::Upsampling;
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

}  // namespace beatsync::bench
