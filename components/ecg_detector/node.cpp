// beatsync-ecg-detector: ecg/samples -> the streaming wavelet detector -> ecg/wave (P, QRS and
// T waves: the wave's time, when it was detected, the current RR).
#include <optional>

#include "beatsync/common/clock.hpp"
#include "beatsync/common/dds/health.hpp"
#include "beatsync/common/dds/participant.hpp"
#include "beatsync/common/dds/reader.hpp"
#include "beatsync/common/dds/writer.hpp"
#include "beatsync/common/logging.hpp"
#include "beatsync/common/node.hpp"
#include "beatsync/common/run_clock.hpp"
#include "beatsync/common/stats.hpp"
#include "beatsync/ecg_detector/detector.hpp"
#include "beatsync/ecg_detector/two_lead.hpp"
#include "beatsync/idl/EcgPubSubTypes.h"
#include "beatsync/idl/convert.hpp"
#include "beatsync/idl/topics.hpp"

namespace beatsync {
namespace {

struct EcgDetectorNodeConfig {
  int lead = -1;                   // only blocks of this lead (-1: whichever arrives first)
  bool use_second_lead = true;     // fill missed beats from a block's second lead, when it has one
  ecg::DetectorOptions detector;   // the detector's parameters
  ecg::TwoLeadOptions two_lead;    // how the second lead fills beats

  static void Describe(config::Schema<EcgDetectorNodeConfig>& s) {
    s.Field("lead", &EcgDetectorNodeConfig::lead, "lead to detect on (-1: the first that arrives)",
            config::IntInRange(-1, 15));
    s.Field("use_second_lead", &EcgDetectorNodeConfig::use_second_lead,
            "fill the beats the lead misses from the blocks' second lead, when they carry one");
    s.Group("detector", &EcgDetectorNodeConfig::detector, "wavelet detector");
    s.Group("two_lead", &EcgDetectorNodeConfig::two_lead, "two-lead detection");
  }
};

int Run(const NodeOptions& node, const EcgDetectorNodeConfig& cfg) {
  RealClock clock;
  RunClock run(clock);
  auto participant = dds::Participant::Create(dds::ParticipantOptionsFor(node));
  dds::HealthPublisher health(*participant, node.name);
  dds::Writer<idl::EcgWavePubSubType> writer(*participant, topics::kEcgWave, clock, {node.name, "", {}});
  std::optional<ecg::EcgDetector> detector;
  std::optional<ecg::TwoLeadDetector> two_lead;
  double rate = 0;
  bool with_second = false;
  int lead = cfg.lead;
  std::optional<std::uint64_t> next_index;
  std::uint64_t samples_lost = 0, blocks = 0, counts[3] = {0, 0, 0};
  std::vector<double> latency_ms;
  std::vector<EcgWaveEvent> waves;
  std::mutex mutex;

  dds::ReaderOptions<idl::EcgSamplesPubSubType> options;
  options.on_sample = [&](const idl::EcgSamples& b, const dds::ReceiveInfo&) {
    std::lock_guard<std::mutex> lock(mutex);
    if (lead < 0) lead = b.lead();
    if (b.lead() != lead) return;
    if (!(b.sample_rate_hz() > 0 && b.sample_rate_hz() <= 20000)) {
      spdlog::error("ecg/samples seq {} from '{}': sample rate {} Hz; block skipped", b.header().seq(),
                    b.header().source_id(), b.sample_rate_hz());
      return;
    }
    const bool second = cfg.use_second_lead && !b.second_lead_mv().empty();
    if (second && b.second_lead_mv().size() != b.samples_mv().size()) {
      spdlog::error("ecg/samples seq {} from '{}': {} samples of lead {} but {} of the second lead {}; block skipped",
                    b.header().seq(), b.header().source_id(), b.samples_mv().size(), b.lead(),
                    b.second_lead_mv().size(), b.second_lead());
      return;
    }
    if ((!detector && !two_lead) || b.sample_rate_hz() != rate || second != with_second) {
      if (detector || two_lead)
        spdlog::warn("ECG stream changed ({} -> {} Hz, second lead {} -> {}): detector restarted", rate,
                     b.sample_rate_hz(), with_second, second);
      rate = b.sample_rate_hz();
      with_second = second;
      detector.reset();
      two_lead.reset();
      if (second) {
        two_lead.emplace(rate, cfg.detector, cfg.two_lead);
      } else {
        detector.emplace(rate, cfg.detector);
      }
      next_index.reset();
      if (second) {
        spdlog::info("detecting on lead {} at {} Hz, filling from lead {}", lead, rate, b.second_lead());
      } else {
        spdlog::info("detecting on lead {} at {} Hz", lead, rate);
      }
    }
    if (next_index && b.first_sample_index() != *next_index) {
      if (b.first_sample_index() > *next_index) samples_lost += b.first_sample_index() - *next_index;
      spdlog::warn("ECG samples {}..{} missing", *next_index, b.first_sample_index());
    }
    next_index = b.first_sample_index() + b.samples_mv().size();
    ++blocks;
    waves.clear();
    // The ECG source's stamp on this node's clock (another host's clock may disagree).
    const double t_first = run.ToSeconds(health.clocks().ToLocalNs(b.header().source_id(), b.header().stamp_acquired_ns()));
    if (two_lead) {
      two_lead->Push(b.samples_mv().data(), b.second_lead_mv().data(), b.samples_mv().size(), t_first, &waves);
    } else {
      detector->Push(b.samples_mv().data(), b.samples_mv().size(), t_first, &waves);
    }
    for (const auto& w : waves) {
      idl::EcgWave out;
      out.header().stamp_acquired_ns(run.ToSystemNs(w.wave_time_s));
      idl::ToIdl(w, run, &out);
      writer.Write(out);
      if (!w.revises_previous) ++counts[static_cast<int>(w.kind)];  // a revision replaces a QRS counted
      if (w.kind == EcgWaveKind::kQrs) latency_ms.push_back((w.detected_s - w.wave_time_s) * 1e3);
    }
  };
  dds::Reader<idl::EcgSamplesPubSubType> reader(*participant, topics::kEcgSamples, options);
  health.Set(dds::NodeStatus::kOk, "waiting for ecg/samples");
  while (!Shutdown::Requested()) Shutdown::WaitFor(std::chrono::milliseconds(100));
  std::lock_guard<std::mutex> lock(mutex);
  const Summary lat = Summarize(latency_ms);
  spdlog::info("{} blocks, {} samples missing; waves P {} QRS {} ({} from the second lead) T {}; QRS detection latency "
               "median {:.0f} ms, p95 {:.0f} ms",
               blocks, samples_lost, counts[0], counts[1], two_lead ? two_lead->filled() : 0, counts[2], lat.p50, lat.p95);
  return 0;
}

}  // namespace
}  // namespace beatsync

int main(int argc, char** argv) {
  using namespace beatsync;
  CLI::App app{"beatsync-ecg-detector: ecg/samples -> P, QRS and T waves on ecg/wave"};
  NodeOptions node;
  AddNodeOptions(app, node, "ecg-detector");
  return RunProgram("beatsync-ecg-detector", app, [&] {
    app.parse(argc, argv);
    StartNode(node);
    const auto node_config = LoadNodeConfig<EcgDetectorNodeConfig>(node);
    if (PrintConfigIfAsked(node, node_config)) return 0;
    return Run(node, node_config);
  });
}
