// beatsync-motion-predictor: us/poi (delayed, slow) and ecg/wave -> the estimator of the
// method -> motion/predicted at the control rate: the POI now and over the controller's
// horizon. The method is a method file (config/methods/, the system's by default), resolved in
// the system as the bench resolves it (system::EstimatorFor, system::LawFor).
#include <algorithm>
#include <mutex>

#include "beatsync/common/clock.hpp"
#include "beatsync/common/dds/health.hpp"
#include "beatsync/common/dds/participant.hpp"
#include "beatsync/common/dds/reader.hpp"
#include "beatsync/common/dds/writer.hpp"
#include "beatsync/common/logging.hpp"
#include "beatsync/common/node.hpp"
#include "beatsync/common/periodic.hpp"
#include "beatsync/common/run_clock.hpp"
#include "beatsync/common/stats.hpp"
#include "beatsync/idl/EcgPubSubTypes.h"
#include "beatsync/idl/ImagingPubSubTypes.h"
#include "beatsync/idl/MotionPubSubTypes.h"
#include "beatsync/idl/convert.hpp"
#include "beatsync/idl/topics.hpp"
#include "beatsync/motion_predictor/coast_limit.hpp"
#include "beatsync/system/method.hpp"
#include "beatsync/system/options.hpp"

namespace beatsync {
namespace {

struct PredictorConfig {
  int horizon_steps = 0;       // predicted control periods after now (0: the law's horizon + 2 publication periods)
  double rate_hz = 0.0;        // publication rate (0: the control rate); the controller interpolates between
  double lead_s = 0.002;       // publish this long before each control tick (at most 40% of a period)
  // The prediction is valid only this long after the last valid us/poi arrived: longer than
  // the safety monitor's us/poi gap line (0.15 s) and 6x the longest gap between valid frames
  // in a 10-minute run (51 ms at 34 Hz), shorter than the drift of a forecast left alone.
  double max_coast_s = 0.3;

  static void Describe(config::Schema<PredictorConfig>& s) {
    s.Field("horizon_steps", &PredictorConfig::horizon_steps, "predicted samples after now (0: the law's + 2)",
            config::IntInRange(0, 5000));
    s.Field("rate_hz", &PredictorConfig::rate_hz, "publication rate, Hz (0: the control rate)",
            config::InRange(0.0, 20000.0));
    s.Field("lead_s", &PredictorConfig::lead_s, "publish this long before each control tick, s",
            config::InRange(0.0, 0.1));
    s.Field("max_coast_s", &PredictorConfig::max_coast_s,
            "the prediction is valid only this long after the last valid us/poi arrived (0: no limit), s",
            config::InRange(0.0, 60.0));
  }
};

int Run(const NodeOptions& node, const PredictorConfig& cfg, const system::SystemConfig& sys,
        const system::MethodConfig& method) {
  // Samples are one control period apart; a prediction goes out every `every` periods and
  // reaches past the law's horizon by two publication periods (the controller uses the newest).
  const double dt = 1.0 / sys.loop.control_rate_hz;
  const long every = cfg.rate_hz > 0 ? std::max(1L, std::lround(sys.loop.control_rate_hz / cfg.rate_hz)) : 1L;
  const int horizon = cfg.horizon_steps > 0 ? cfg.horizon_steps
                                            : system::PredictionSteps(system::LawFor(method, sys), 2 * static_cast<int>(every));
  const double lead = std::min(cfg.lead_s, 0.4 * dt * static_cast<double>(every));
  auto estimator = motion::MakeEstimator(system::EstimatorFor(method, sys.sensor));

  RealClock clock;
  RunClock run(clock);
  auto participant = dds::Participant::Create(dds::ParticipantOptionsFor(node));
  dds::HealthPublisher health(*participant, node.name);
  dds::Writer<idl::PredictedMotionPubSubType> writer(*participant, topics::kMotionPredicted, clock, {node.name, "", {}});
  std::mutex mutex;
  std::uint64_t last_poi_seq = 0, measurements = 0, invalid = 0, waves = 0;
  double last_t_acq = -1e300;
  std::vector<double> age_ms;  // how old each measurement was when it arrived
  std::vector<double> compute_us;
  motion::CoastLimit coast(cfg.max_coast_s);
  bool coasting = false;

  dds::ReaderOptions<idl::PoiMeasurementPubSubType> poi_options;
  poi_options.on_sample = [&](const idl::PoiMeasurement& m, const dds::ReceiveInfo&) {
    // The imaging node's stamp on this node's clock (another cart's clock may disagree).
    const double t_acq = run.ToSeconds(health.clocks().ToLocalNs(m.header().source_id(), m.header().stamp_acquired_ns()));
    std::lock_guard<std::mutex> lock(mutex);
    if (t_acq <= last_t_acq) {
      spdlog::warn("us/poi seq {} from '{}' acquired at {:.4f} s, not after the last ({:.4f} s); ignored",
                   m.header().seq(), m.header().source_id(), t_acq, last_t_acq);
      return;
    }
    last_t_acq = t_acq;
    estimator->AddMeasurement({t_acq, 1e3 * m.poi_position_m(), m.valid()});
    coast.OnMeasurement(run.NowS(), m.valid());
    last_poi_seq = m.header().seq();
    ++measurements;
    invalid += m.valid() ? 0 : 1;
    age_ms.push_back((run.NowS() - t_acq) * 1e3);
  };
  dds::ReaderOptions<idl::EcgWavePubSubType> wave_options;
  wave_options.on_sample = [&](const idl::EcgWave& w, const dds::ReceiveInfo&) {
    const EcgWaveEvent e = idl::FromIdl(w, run, health.clocks().SourceOffsetNs(w.header().source_id()));
    std::lock_guard<std::mutex> lock(mutex);
    estimator->AddWave(e);
    ++waves;
  };
  dds::Reader<idl::PoiMeasurementPubSubType> poi_reader(*participant, topics::kUsPoi, poi_options);
  dds::Reader<idl::EcgWavePubSubType> wave_reader(*participant, topics::kEcgWave, wave_options);
  spdlog::info("method '{}' ({}), {} steps of {:.2f} ms ahead, published every {} control periods, {:.2f} ms before the tick",
               method.label, estimator->name(), horizon, dt * 1e3, every, lead * 1e3);

  // Ticks at t_k = k dt on the run clock (the robot's and the controller's ticks), first at t = 0.
  TickSchedule ticks(dt, every, lead);
  ticks.Start(run.NowS());
  idl::PredictedMotion out;
  out.method(method.label);
  std::vector<double> poi_mm;
  bool was_ready = false;
  long last_advanced = -1;
  health.Set(dds::NodeStatus::kStarting, "waiting for measurements");
  while (!Shutdown::Requested()) {
    const long k = ticks.k();
    const double t = ticks.t_s();
    run.SleepUntil(ticks.wake_s());
    if (Shutdown::Requested()) break;
    {
      std::lock_guard<std::mutex> lock(mutex);
      const std::int64_t c0 = clock.SteadyNowNs();
      // Every control period is an estimator step, published or not (the estimators step at dt).
      for (long j = last_advanced < 0 ? k : last_advanced + 1; j <= k; ++j) estimator->Advance(static_cast<double>(j) * dt, dt);
      last_advanced = k;
      poi_mm.resize(static_cast<std::size_t>(horizon) + 1);
      for (int j = 0; j <= horizon; ++j) poi_mm[static_cast<std::size_t>(j)] = estimator->EstimateAt(t + j * dt);
      compute_us.push_back(1e-3 * static_cast<double>(clock.SteadyNowNs() - c0));
      out.poi_seq(last_poi_seq);
      const bool over = coast.Exceeded(run.NowS());
      if (over != coasting) {
        coasting = over;
        if (over) spdlog::warn("no valid us/poi for {:.3f} s (max_coast_s {:.3f}): predictions invalid", coast.coasting_s(run.NowS()), cfg.max_coast_s);
        else spdlog::info("valid us/poi again at t = {:.3f} s: predictions valid", t);
      }
      out.valid(estimator->ready() && !over);
    }
    out.header().stamp_acquired_ns(run.ToSystemNs(t));
    out.t0_ns(run.ToSystemNs(t));
    out.dt_s(dt);
    auto& poi_m = out.poi_m();
    poi_m.resize(poi_mm.size());
    for (std::size_t j = 0; j < poi_mm.size(); ++j) poi_m[j] = 1e-3 * poi_mm[j];
    writer.Write(out);
    if (out.valid() != was_ready) {
      was_ready = out.valid();
      health.Set(was_ready ? dds::NodeStatus::kOk : dds::NodeStatus::kDegraded, was_ready ? "predicting" : "not ready");
      spdlog::info("estimator {} at t = {:.2f} s", was_ready ? "ready" : "not ready", t);
    }
    ticks.Next(run.NowS());
  }
  std::lock_guard<std::mutex> lock(mutex);
  const Summary age = Summarize(age_ms), cpu = Summarize(compute_us);
  spdlog::info("estimator compute per tick p50 {:.0f} us, p99 {:.0f} us, max {:.0f} us", cpu.p50, cpu.p99, cpu.max);
  spdlog::info("{} predictions; {} measurements ({} invalid), age on arrival median {:.1f} ms p99 {:.1f} ms; {} ECG waves",
               writer.next_seq(), measurements, invalid, age.p50, age.p99, waves);
  return 0;
}

}  // namespace
}  // namespace beatsync

int main(int argc, char** argv) {
  using namespace beatsync;
  CLI::App app{"beatsync-motion-predictor: us/poi + ecg/wave -> motion/predicted"};
  NodeOptions node;
  system::SystemOptions system_options;
  system::MethodOptions method_options;
  AddNodeOptions(app, node, "motion-predictor");
  system_options.Add(app, true);
  method_options.Add(app);
  return RunProgram("beatsync-motion-predictor", app, [&] {
    app.parse(argc, argv);
    StartNode(node);
    const auto node_config = LoadNodeConfig<PredictorConfig>(node);
    if (PrintConfigIfAsked(node, node_config)) return 0;
    const system::SystemConfig sys = *system_options.LoadIfGiven(node.config_dir);
    const system::MethodConfig method = system::LoadMethod(method_options.NameIn(sys), node.config_dir, method_options.sets);
    return Run(node, node_config, sys, method);
  });
}
