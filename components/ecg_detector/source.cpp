// beatsync-ecg-source: streams a PhysioNet WFDB record (e.g. an MIT-BIH record) onto
// ecg/samples in real time (or faster), in blocks, so the live system can run on real ECG.
#include <algorithm>
#include <cmath>

#include "beatsync/common/clock.hpp"
#include "beatsync/common/dds/health.hpp"
#include "beatsync/common/dds/participant.hpp"
#include "beatsync/common/dds/writer.hpp"
#include "beatsync/common/logging.hpp"
#include "beatsync/common/node.hpp"
#include "beatsync/common/run_clock.hpp"
#include "beatsync/ecg_detector/wfdb.hpp"
#include "beatsync/idl/EcgPubSubTypes.h"
#include "beatsync/idl/topics.hpp"

namespace beatsync {
namespace {

struct EcgSourceConfig {
  double block_s = 0.02;     // duration of one published block
  double speed = 1.0;        // 1: real time; 2: twice as fast
  double start_s = 0.0;      // where in the record to start
  bool loop = false;         // start over at the end of the record

  static void Describe(config::Schema<EcgSourceConfig>& s) {
    s.Field("block_s", &EcgSourceConfig::block_s, "duration of one block, s", config::InRange(0.001, 1.0));
    s.Field("speed", &EcgSourceConfig::speed, "playback speed (1: real time)", config::InRange(0.01, 1000.0));
    s.Field("start_s", &EcgSourceConfig::start_s, "start this far into the record, s", config::InRange(0.0, 1e6));
    s.Field("loop", &EcgSourceConfig::loop, "start over at the end");
  }
};

int FindSignal(const wfdb::Record& rec, const std::string& record_base, const std::string& name) {
  for (int i = 0; i < rec.header.num_signals; ++i)
    if (rec.header.signals[static_cast<std::size_t>(i)].description == name || std::to_string(i) == name) return i;
  throw InputError(record_base + ".hea: no signal named or numbered '" + name + "'");
}

int Run(const NodeOptions& node, const EcgSourceConfig& cfg, const std::string& record_base, const std::string& lead_name,
        const std::string& second_name) {
  const wfdb::Record rec = wfdb::ReadRecord(record_base, "");
  int lead = 0;  // default: the signal named MLII, else signal 0
  if (!lead_name.empty()) {
    lead = FindSignal(rec, record_base, lead_name);
  } else {
    for (int i = 0; i < rec.header.num_signals; ++i)
      if (rec.header.signals[static_cast<std::size_t>(i)].description == "MLII") lead = i;
  }
  int second = -1;
  if (!second_name.empty()) {
    second = second_name == "other" ? (lead == 0 ? 1 : 0) : FindSignal(rec, record_base, second_name);
    if (second >= rec.header.num_signals || second == lead)
      throw InputError(record_base + ".hea: --second-lead '" + second_name + "' names no signal besides lead " +
                       std::to_string(lead));
  }
  const auto& samples = rec.samples[static_cast<std::size_t>(lead)];
  const double fs = rec.header.sampling_frequency;
  const std::size_t block = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(cfg.block_s * fs)));
  std::size_t index = static_cast<std::size_t>(cfg.start_s * fs);
  if (index >= samples.size()) throw InputError(record_base + ": --set start_s=" + std::to_string(cfg.start_s) + " is past the record's end");

  RealClock clock;
  RunClock run(clock);
  auto participant = dds::Participant::Create(dds::ParticipantOptionsFor(node));
  dds::HealthPublisher health(*participant, node.name);
  dds::Writer<idl::EcgSamplesPubSubType> writer(*participant, topics::kEcgSamples, clock, {node.name, "", {}});
  spdlog::info("record {} lead {} ('{}'){}, {} Hz, {:.0f} s, at {}x in blocks of {}", rec.header.record, lead,
               rec.header.signals[static_cast<std::size_t>(lead)].description,
               second >= 0 ? fmt::format(" and {} ('{}')", second, rec.header.signals[static_cast<std::size_t>(second)].description)
                           : std::string(),
               fs, static_cast<double>(samples.size()) / fs, cfg.speed, block);
  health.Set(dds::NodeStatus::kOk, "streaming " + rec.header.record);
  std::uint64_t published = 0;  // samples published: the stream's own index, continuous over loops
  while (!Shutdown::Requested()) {
    if (index >= samples.size()) {
      if (!cfg.loop) break;
      index = 0;
    }
    const std::size_t n = std::min(block, samples.size() - index);
    // Sample i of the stream is acquired at run time i / (fs * speed); a block goes out when
    // its last sample has been.
    const double t_first = static_cast<double>(published) / (fs * cfg.speed);
    run.SleepUntil(static_cast<double>(published + n) / (fs * cfg.speed));
    idl::EcgSamples b;
    b.header().stamp_acquired_ns(run.ToSystemNs(t_first));
    b.sample_rate_hz(fs * cfg.speed);
    b.first_sample_index(published);
    b.lead(static_cast<std::uint16_t>(lead));
    std::vector<float> mv(n);
    for (std::size_t i = 0; i < n; ++i) mv[i] = static_cast<float>(rec.Physical(lead, index + i));
    b.samples_mv(std::move(mv));
    if (second >= 0) {
      std::vector<float> mv2(n);
      for (std::size_t i = 0; i < n; ++i) mv2[i] = static_cast<float>(rec.Physical(second, index + i));
      b.second_lead(static_cast<std::uint16_t>(second));
      b.second_lead_mv(std::move(mv2));
    }
    writer.Write(b);
    index += n;
    published += n;
  }
  spdlog::info("published {} samples ({:.1f} s of record)", published, static_cast<double>(published) / fs);
  return 0;
}

}  // namespace
}  // namespace beatsync

int main(int argc, char** argv) {
  using namespace beatsync;
  CLI::App app{"beatsync-ecg-source: a WFDB record onto ecg/samples in real time"};
  NodeOptions node;
  std::string record, lead, second_lead;
  AddNodeOptions(app, node, "ecg-source");
  app.add_option("--record", record, "Record base path, e.g. data/mitdb/100 (reads 100.hea and its signal file)")->required();
  app.add_option("--lead", lead, "Signal name (e.g. MLII, V5) or number (default MLII, else signal 0)");
  app.add_option("--second-lead", second_lead,
                 "Also stream this signal (name, number, or 'other': the record's other one) in each block");
  return RunProgram("beatsync-ecg-source", app, [&] {
    app.parse(argc, argv);
    StartNode(node);
    const auto node_config = LoadNodeConfig<EcgSourceConfig>(node);
    if (PrintConfigIfAsked(node, node_config)) return 0;
    return Run(node, node_config, record, lead, second_lead);
  });
}
