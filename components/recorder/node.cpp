// beatsync-recorder: every topic into one SQLite file (one table per topic, the decoded fields
// as columns plus the stamps and the CDR sample; docs/recording.md), the QoS events it sees
// (deadline missed, liveliness, matched) into `events`, the run's facts into `run`, and, when
// it stops, the samples lost on each topic (by sequence number, per writer) into `topic_stats`.
// Samples are copied out in Fast DDS's callback and written by the store's own thread.
#include <unistd.h>

#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>

#include "beatsync/common/clock.hpp"
#include "beatsync/common/dds/health.hpp"
#include "beatsync/common/dds/participant.hpp"
#include "beatsync/common/dds/reader.hpp"
#include "beatsync/common/host_stall_probe.hpp"
#include "beatsync/common/logging.hpp"
#include "beatsync/common/node.hpp"
#include "beatsync/common/run_clock.hpp"
#include "beatsync/recorder/recorder_tables.hpp"
#include "beatsync/recorder/sequence_loss.hpp"
#include "beatsync/recorder/sqlite_store.hpp"
#include "beatsync/recorder/topics.hpp"
#include "beatsync/idl/topics.hpp"

namespace beatsync {
namespace {

struct RecorderConfig {
  std::vector<std::string> topics;   // topics to record (empty: every topic but ping)
  std::vector<std::string> exclude;  // topics not to record
  std::vector<std::string> bulk_topics = {topics::kUsFrame.name};  // topics received on a participant of their own
  int bulk_priority = 32;            // real-time (SCHED_RR) priority of that participant's threads (when real-time)
  bool host_probe = true;            // record the host's stalls (HostStallProbe) into host_stalls
  int host_probe_priority = 90;      // the probe thread's SCHED_FIFO priority, above every node's
  double host_stall_ms = 2.0;        // a probe wake-up this late is a host stall, ms

  static void Describe(config::Schema<RecorderConfig>& s) {
    auto known = [](const std::vector<std::string>& list) -> std::string {
      const auto all = recorder::AllTopics();
      for (const auto& t : list)
        if (std::find(all.begin(), all.end(), t) == all.end()) return "'" + t + "' is not a topic of the system";
      return {};
    };
    s.Field("topics", &RecorderConfig::topics, "topics to record (empty: all but ping)");
    s.Check("topics", [known](const RecorderConfig& c) { return known(c.topics); });
    s.Field("exclude", &RecorderConfig::exclude, "topics not to record");
    s.Check("exclude", [known](const RecorderConfig& c) { return known(c.exclude); });
    s.Field("bulk_topics", &RecorderConfig::bulk_topics,
            "topics received on a second participant (every topic of a participant arrives through one "
            "shared-memory reception thread: a frame's copies there would hold up the 100 Hz streams)");
    s.Check("bulk_topics", [known](const RecorderConfig& c) { return known(c.bulk_topics); });
    s.Field("bulk_priority", &RecorderConfig::bulk_priority,
            "Real-time (SCHED_RR) priority of the bulk participant's threads when the recorder runs real-time (below "
            "the control loop's: a frame's copy must not delay the robot)",
            config::InRange(1, 99));
    s.Field("host_probe", &RecorderConfig::host_probe, "record the host's stalls into the host_stalls table");
    s.Field("host_probe_priority", &RecorderConfig::host_probe_priority,
            "SCHED_FIFO priority of the stall probe (0: the recorder's scheduling)", config::InRange(0, 99));
    s.Field("host_stall_ms", &RecorderConfig::host_stall_ms, "a probe wake-up this late is a host stall, ms",
            config::InRange(1.0, 1000.0));
  }
};

int Run(const NodeOptions& node, const RecorderConfig& cfg, const std::string& output,
        const std::vector<std::string>& meta) {
  RealClock clock;
  RunClock run(clock);
  recorder::SqliteStore store(output);
  auto participant = dds::Participant::Create(dds::ParticipantOptionsFor(node));
  std::set<std::string> wanted(cfg.topics.begin(), cfg.topics.end());
  for (const auto& t : cfg.exclude) wanted.erase(t);
  auto records = [&](const std::string& topic) {
    return cfg.topics.empty() ? (topic != topics::kPing.name && !std::count(cfg.exclude.begin(), cfg.exclude.end(), topic))
                              : wanted.count(topic) > 0;
  };
  auto bulk = [&](const std::string& topic) {
    return std::count(cfg.bulk_topics.begin(), cfg.bulk_topics.end(), topic) > 0;
  };
  std::unique_ptr<dds::Participant> bulk_participant;
  const auto all_topics = recorder::AllTopics();
  if (std::any_of(all_topics.begin(), all_topics.end(), [&](const std::string& t) { return records(t) && bulk(t); })) {
    auto options = dds::ParticipantOptionsFor(node);
    options.name += ".bulk";
    const ScopedRtPriority priority(cfg.bulk_priority);  // its threads start now and inherit it
    bulk_participant = dds::Participant::Create(options);
  }
  // The recorder measures every other host's clock: the run report corrects their stamps by it.
  dds::ClockSyncOptions clock_sync;
  clock_sync.measure_every_host = true;
  dds::HealthPublisher health(*participant, node.name, 2.0, clock_sync);
  using recorder::Column;
  using recorder::ColumnType;
  const int events_table = store.AddTable(recorder::kEventsTable, recorder::EventsColumns());
  const int run_table = store.AddTable(recorder::kRunTable, recorder::RunColumns());
  const int stats_table = store.AddTable(recorder::kTopicStatsTable, recorder::TopicStatsColumns());
  const int stalls_table = store.AddTable(recorder::kHostStallsTable, recorder::HostStallsColumns());
  auto put = [&](const std::string& k, const std::string& v) { store.Enqueue({run_table, {k, v}}); };
  put("epoch_ns", std::to_string(run.epoch_ns()));
  put("epoch_from", run.from_environment() ? "BEATSYNC_RUN_EPOCH_NS" : "recorder start");
  put("started_ns", std::to_string(clock.SystemNowNs()));
  put("recorder", node.name);
  put("host", health.clocks().host());  // the run report puts other hosts' stamps on this host's clock
  put("dds_profile", node.dds_profile);
  put("domain", std::to_string(node.domain));
  for (const auto& m : meta) {
    const auto eq = m.find('=');
    if (eq == std::string::npos || eq == 0) throw InputError("--meta '" + m + "': expected KEY=VALUE");
    put(m.substr(0, eq), m.substr(eq + 1));
  }

  std::mutex seq_mutex;
  recorder::SequenceCounts seqs;
  std::map<std::string, std::uint64_t> counts;
  std::vector<std::shared_ptr<void>> readers;
  std::vector<std::string> recorded;
  recorder::ForEachTopic([&](auto binding) {
    using Binding = decltype(binding);
    const std::string topic = binding.topic;
    if (!records(topic)) return;
    const int table = store.AddTable(binding.table(), binding.Columns());
    dds::ReaderOptions<typename Binding::PubSub> options;
    options.profile = "recorder/" + topic;
    options.on_sample = [&, binding, table, topic](const typename Binding::Sample& s, const dds::ReceiveInfo& info) {
      const std::int64_t received = info.reception_ns != 0 ? info.reception_ns : clock.SystemNowNs();
      store.Enqueue({table, binding.Values(s, received)});
      std::lock_guard<std::mutex> lock(seq_mutex);
      seqs[{topic, s.header().source_id()}].Add(s.header().seq());
      ++counts[topic];
    };
    options.on_event = [&, topic](const dds::StreamEvent& e) {
      store.Enqueue({events_table, {e.steady_ns, clock.SystemNowNs(), topic, std::string(dds::ToString(e.kind)),
                                    std::string(e.on_reader ? "reader" : "writer"), std::int64_t{e.total_count},
                                    std::int64_t{e.count_change}, std::int64_t{e.alive_count}, std::int64_t{e.matched_count}}});
      if (e.kind == dds::StreamEventKind::kDeadlineMissed || e.kind == dds::StreamEventKind::kSampleLost ||
          e.kind == dds::StreamEventKind::kIncompatibleQos)
        spdlog::warn("{}", e.Describe());
    };
    readers.push_back(std::make_shared<dds::Reader<typename Binding::PubSub>>(
        bulk(topic) ? *bulk_participant : *participant, topic, options));
    recorded.push_back(topic);
  });
  put("topics", [&] {
    std::string all;
    for (const auto& t : recorded) all += (all.empty() ? "" : ",") + t;
    return all;
  }());
  spdlog::info("recording {} topics into {}", recorded.size(), output);
  health.Set(dds::NodeStatus::kOk, "recording " + output);
  // One probe per CPU: a VM can freeze one vCPU while the other runs on.
  std::vector<std::unique_ptr<HostStallProbe>> probes;
  if (cfg.host_probe) {
    std::string described;
    for (int cpu : AllowedCpus()) {
      probes.push_back(std::make_unique<HostStallProbe>(
          clock,
          HostStallProbeOptions{.period_s = 0.001, .threshold_s = cfg.host_stall_ms / 1e3,
                                .priority = cfg.host_probe_priority, .cpu = cpu},
          [&store, stalls_table](const HostStall& st) {
            store.Enqueue({stalls_table, {st.due_system_ns, st.late_ms, static_cast<std::int64_t>(st.cpu)}});
          }));
      described += (described.empty() ? "" : "; ") + probes.back()->description();
    }
    put("host_probe", described);
    spdlog::info("host stall probes: {}", described);
  }
  while (!Shutdown::Requested()) Shutdown::WaitFor(std::chrono::milliseconds(100));
  double max_late_ms = 0;
  for (auto& p : probes) {
    p->Stop();
    max_late_ms = std::max(max_late_ms, p->max_late_ms());
  }
  if (!probes.empty()) put("host_probe_max_late_ms", fmt::format("{:.3f}", max_late_ms));

  // Stop taking samples first, then write what is queued, then the summary.
  const std::int64_t stopped = clock.SystemNowNs();
  readers.clear();
  put("stopped_ns", std::to_string(stopped));
  std::uint64_t lost_total = 0;
  {
    std::lock_guard<std::mutex> lock(seq_mutex);
    for (const auto& [key, c] : seqs) {
      store.Enqueue({stats_table, {key.first, key.second, static_cast<std::int64_t>(c.total_received()),
                                   static_cast<std::int64_t>(c.first), static_cast<std::int64_t>(c.last),
                                   static_cast<std::int64_t>(c.lost())}});
      lost_total += c.lost();
      if (c.lost() > 0) spdlog::warn("{} from '{}': {} samples lost (by sequence number)", key.first, key.second, c.lost());
    }
    for (const auto& t : recorded) spdlog::info("{:<18} {:>8} samples", t, counts[t]);
  }
  store.Flush();
  if (store.rows_failed() > 0) {
    spdlog::error("{}: {} rows could not be written ({}); the other {} are", output, store.rows_failed(), store.last_error(),
                  store.rows_written());
    return 1;
  }
  spdlog::info("{} rows written to {}; {} samples lost by sequence number", store.rows_written(), output, lost_total);
  return 0;
}

}  // namespace
}  // namespace beatsync

int main(int argc, char** argv) {
  using namespace beatsync;
  CLI::App app{"beatsync-recorder: every topic into one SQLite file"};
  NodeOptions node;
  std::string output;
  std::vector<std::string> meta;
  AddNodeOptions(app, node, "recorder");
  app.add_option("--output,-o", output, "The recording to write (SQLite; replaced if it exists)")->required();
  app.add_option("--meta", meta, "A fact about the run for the run table: KEY=VALUE (repeatable)");
  return RunProgram("beatsync-recorder", app, [&] {
    app.parse(argc, argv);
    StartNode(node);
    const auto node_config = LoadNodeConfig<RecorderConfig>(node);
    if (PrintConfigIfAsked(node, node_config)) return 0;
    return Run(node, node_config, output, meta);
  });
}
