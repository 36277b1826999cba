// beatsync-ping pub|sub: a publisher at a configured rate and a subscriber that measures what
// arrives (count, loss by sequence number, one-way latency) and reports the QoS events it sees
// (deadline missed, liveliness lost/gained), as JSON lines on stdout with --events.
#include <nlohmann/json.hpp>

#include <atomic>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <mutex>
#include <thread>

#include "beatsync/common/clock.hpp"
#include "beatsync/common/config.hpp"
#include "beatsync/common/dds/participant.hpp"
#include "beatsync/common/dds/reader.hpp"
#include "beatsync/common/dds/writer.hpp"
#include "beatsync/common/logging.hpp"
#include "beatsync/common/node.hpp"
#include "beatsync/common/stats.hpp"
#include "beatsync/idl/DiagnosticsPubSubTypes.h"
#include "beatsync/idl/topics.hpp"

namespace beatsync {
namespace {

struct PingConfig {
  double rate_hz = 100.0;
  std::int64_t payload_bytes = 64;
  double report_period_s = 1.0;
  std::int64_t wait_for_readers = 0;  // the publisher starts once this many readers matched (0: at once)
  double wait_for_readers_s = 10.0;   // ... or after this long, whichever comes first

  static void Describe(config::Schema<PingConfig>& s) {
    s.Field("rate_hz", &PingConfig::rate_hz, "publish rate, Hz", config::InRange(0.1, 20000.0));
    s.Field("payload_bytes", &PingConfig::payload_bytes, "payload size per sample, bytes",
            config::IntInRange(0, 1 << 20));
    s.Field("report_period_s", &PingConfig::report_period_s, "subscriber progress report period, s",
            config::InRange(0.05, 3600.0));
    s.Field("wait_for_readers", &PingConfig::wait_for_readers,
            "pub, pingpong: start publishing once this many readers matched (0: at once)", config::IntInRange(0, 1000));
    s.Field("wait_for_readers_s", &PingConfig::wait_for_readers_s, "pub, pingpong: ... or after this long, s",
            config::InRange(0.0, 3600.0));
  }
};


void PrintJsonLine(const nlohmann::json& j) {
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  std::cout << j.dump() << std::endl;
}

// With wait_for_readers, holds the first sample until that many readers matched (or the wait ends).
void WaitForReaders(const dds::Writer<idl::PingPubSubType>& writer, const PingConfig& cfg, Clock& clock) {
  if (cfg.wait_for_readers <= 0) return;
  const std::int64_t give_up = clock.SteadyNowNs() + SecondsToNs(cfg.wait_for_readers_s);
  while (!Shutdown::Requested() && writer.matched() < cfg.wait_for_readers && clock.SteadyNowNs() < give_up)
    Shutdown::WaitFor(std::chrono::milliseconds(10));
  if (writer.matched() < cfg.wait_for_readers)
    spdlog::warn("{} of {} readers matched after {} s; publishing anyway", writer.matched(), cfg.wait_for_readers,
                 cfg.wait_for_readers_s);
}

int RunPublisher(const NodeOptions& node, const PingConfig& cfg, double duration_s) {
  RealClock clock;
  auto participant = dds::Participant::Create(dds::ParticipantOptionsFor(node));
  dds::Writer<idl::PingPubSubType> writer(*participant, topics::kPing, clock, {node.name, "", {}});
  idl::Ping sample;
  sample.payload().assign(static_cast<std::size_t>(cfg.payload_bytes), 0xA5);
  const std::int64_t period_ns = static_cast<std::int64_t>(1e9 / cfg.rate_hz);
  WaitForReaders(writer, cfg, clock);
  const std::int64_t start = clock.SteadyNowNs();
  const std::int64_t end = duration_s > 0 ? start + SecondsToNs(duration_s) : INT64_MAX;
  spdlog::info("publishing '{}' at {} Hz, {} byte payload", topics::kPing.name, cfg.rate_hz, cfg.payload_bytes);
  std::int64_t next = start;
  while (!Shutdown::Requested() && next < end) {
    sample.header().stamp_acquired_ns(clock.SystemNowNs());
    writer.Write(sample);
    next += period_ns;
    clock.SleepUntilSteadyNs(next);
  }
  std::cout << "ping pub: published " << writer.next_seq() << " samples" << std::endl;
  return 0;
}

struct SubscriberStats {
  std::mutex mutex;
  std::vector<double> latency_us;
  std::uint64_t received = 0;
  std::uint64_t lost = 0;
  std::optional<std::uint64_t> last_seq;
  int deadline_missed = 0;
  int liveliness_lost = 0;
};

int RunSubscriber(const NodeOptions& node, const PingConfig& cfg, double duration_s, bool events,
                  const std::string& json_path) {
  RealClock clock;
  SubscriberStats stats;
  auto participant = dds::Participant::Create(dds::ParticipantOptionsFor(node));
  dds::ReaderOptions<idl::PingPubSubType> options;
  options.on_sample = [&](const idl::Ping& s, const dds::ReceiveInfo&) {
    const std::int64_t now = clock.SystemNowNs();
    std::lock_guard<std::mutex> lock(stats.mutex);
    const std::uint64_t seq = s.header().seq();
    if (stats.last_seq && seq > *stats.last_seq + 1) stats.lost += seq - *stats.last_seq - 1;
    stats.last_seq = seq;
    ++stats.received;
    stats.latency_us.push_back(static_cast<double>(now - s.header().stamp_published_ns()) * 1e-3);
  };
  options.on_event = [&](const dds::StreamEvent& e) {
    {
      std::lock_guard<std::mutex> lock(stats.mutex);
      if (e.kind == dds::StreamEventKind::kDeadlineMissed) ++stats.deadline_missed;
      if (e.kind == dds::StreamEventKind::kLivelinessLost) ++stats.liveliness_lost;
    }
    spdlog::info("{}", e.Describe());
    if (events)
      PrintJsonLine({{"event", dds::ToString(e.kind)}, {"topic", e.topic}, {"steady_ns", e.steady_ns},
                     {"total", e.total_count}, {"alive", e.alive_count}, {"matched", e.matched_count}});
  };
  dds::Reader<idl::PingPubSubType> reader(*participant, topics::kPing, options);
  spdlog::info("subscribed to '{}'", topics::kPing.name);

  const std::int64_t start = clock.SteadyNowNs();
  const std::int64_t end = duration_s > 0 ? start + SecondsToNs(duration_s) : INT64_MAX;
  const auto report = std::chrono::nanoseconds(SecondsToNs(cfg.report_period_s));
  while (!Shutdown::Requested() && clock.SteadyNowNs() < end) {
    Shutdown::WaitFor(std::min<std::chrono::nanoseconds>(report, std::chrono::nanoseconds(end - clock.SteadyNowNs())));
    if (events) {
      std::lock_guard<std::mutex> lock(stats.mutex);
      PrintJsonLine({{"report", "progress"}, {"received", stats.received}, {"lost", stats.lost},
                     {"steady_ns", clock.SteadyNowNs()}});
    }
  }

  std::lock_guard<std::mutex> lock(stats.mutex);
  const Summary lat = Summarize(stats.latency_us);
  const double elapsed = NsToSeconds(clock.SteadyNowNs() - start);
  std::printf("ping sub: %llu samples in %.1f s (%.1f Hz), %llu lost by sequence\n",
              static_cast<unsigned long long>(stats.received), elapsed, stats.received / std::max(elapsed, 1e-9),
              static_cast<unsigned long long>(stats.lost));
  std::printf("ping sub: one-way latency p50 %.1f us, p99 %.1f us, max %.1f us\n", lat.p50, lat.p99, lat.max);
  std::printf("ping sub: deadline missed %d, liveliness lost %d\n", stats.deadline_missed, stats.liveliness_lost);
  std::fflush(stdout);
  nlohmann::json summary = {{"received", stats.received},       {"lost", stats.lost},
                            {"latency_us_p50", lat.p50},         {"latency_us_p99", lat.p99},
                            {"latency_us_max", lat.max},         {"deadline_missed", stats.deadline_missed},
                            {"liveliness_lost", stats.liveliness_lost}, {"elapsed_s", elapsed}};
  if (events) PrintJsonLine({{"report", "final"}, {"summary", summary}});
  if (!json_path.empty()) {
    std::ofstream out(json_path);
    if (!out) throw InputError("cannot write --json file '" + json_path + "'");
    out << summary.dump(2) << "\n";
  }
  return 0;
}

// echo: every ping straight back on ping/echo, with the ping's own publication stamp as the
// echo's acquisition stamp, so the pinger measures the round trip on its own clock.
int RunEcho(const NodeOptions& node, double duration_s) {
  RealClock clock;
  auto participant = dds::Participant::Create(dds::ParticipantOptionsFor(node));
  dds::Writer<idl::PingPubSubType> writer(*participant, topics::kPingEcho, clock, {node.name, "", {}});
  std::mutex mutex;
  idl::Ping echo;
  dds::ReaderOptions<idl::PingPubSubType> options;
  options.on_sample = [&](const idl::Ping& s, const dds::ReceiveInfo&) {
    std::lock_guard<std::mutex> lock(mutex);
    echo.payload(s.payload());
    echo.header().stamp_acquired_ns(s.header().stamp_published_ns());
    writer.Write(echo);
  };
  dds::Reader<idl::PingPubSubType> reader(*participant, topics::kPing, options);
  const std::int64_t end = duration_s > 0 ? clock.SteadyNowNs() + SecondsToNs(duration_s) : INT64_MAX;
  while (!Shutdown::Requested() && clock.SteadyNowNs() < end) Shutdown::WaitFor(std::chrono::milliseconds(100));
  std::cout << "ping echo: echoed " << writer.next_seq() << " samples" << std::endl;
  return 0;
}

// pingpong: pings at the configured rate and times each echo: Fast DDS's own round trip,
// the reference the pipeline's hops are compared with.
int RunPingPong(const NodeOptions& node, const PingConfig& cfg, double duration_s, const std::string& json_path) {
  RealClock clock;
  auto participant = dds::Participant::Create(dds::ParticipantOptionsFor(node));
  dds::Writer<idl::PingPubSubType> writer(*participant, topics::kPing, clock, {node.name, "", {}});
  std::mutex mutex;
  std::vector<double> rtt_us;
  dds::ReaderOptions<idl::PingPubSubType> options;
  options.on_sample = [&](const idl::Ping& s, const dds::ReceiveInfo&) {
    const std::int64_t now = clock.SystemNowNs();
    std::lock_guard<std::mutex> lock(mutex);
    rtt_us.push_back(1e-3 * static_cast<double>(now - s.header().stamp_acquired_ns()));
  };
  dds::Reader<idl::PingPubSubType> reader(*participant, topics::kPingEcho, options);
  idl::Ping sample;
  sample.payload().assign(static_cast<std::size_t>(cfg.payload_bytes), 0x5A);
  const std::int64_t period_ns = static_cast<std::int64_t>(1e9 / cfg.rate_hz);
  WaitForReaders(writer, cfg, clock);
  const std::int64_t start = clock.SteadyNowNs();
  const std::int64_t end = duration_s > 0 ? start + SecondsToNs(duration_s) : INT64_MAX;
  std::int64_t next = start;
  while (!Shutdown::Requested() && next < end) {
    sample.header().stamp_acquired_ns(clock.SystemNowNs());
    writer.Write(sample);
    next += period_ns;
    clock.SleepUntilSteadyNs(next);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // the last echoes
  std::lock_guard<std::mutex> lock(mutex);
  const Summary rtt = Summarize(rtt_us);
  std::printf("ping pingpong: %zu of %llu echoed; round trip p50 %.1f us, p99 %.1f us; one way (half) p50 %.1f us, p99 %.1f us\n",
              rtt_us.size(), static_cast<unsigned long long>(writer.next_seq()), rtt.p50, rtt.p99, rtt.p50 / 2, rtt.p99 / 2);
  std::fflush(stdout);
  if (!json_path.empty()) {
    std::ofstream out(json_path);
    if (!out) throw InputError("cannot write --json file '" + json_path + "'");
    out << nlohmann::json{{"sent", writer.next_seq()}, {"echoed", rtt_us.size()}, {"rtt_us_p50", rtt.p50},
                          {"rtt_us_p99", rtt.p99}, {"rtt_us_max", rtt.max}, {"one_way_us_p50", rtt.p50 / 2},
                          {"one_way_us_p99", rtt.p99 / 2}}.dump(2)
        << "\n";
  }
  return 0;
}

}  // namespace
}  // namespace beatsync

int main(int argc, char** argv) {
  using namespace beatsync;
  CLI::App app{"beatsync-ping: DDS link probe (a publisher and a measuring subscriber)"};
  app.require_subcommand(1);
  app.fallthrough();  // common options may follow the subcommand
  NodeOptions node;
  double duration_s = 0;
  bool events = false;
  std::string json_path;
  auto* pub = app.add_subcommand("pub", "publish ping samples at the configured rate");
  auto* sub = app.add_subcommand("sub", "receive, measure and report");
  auto* echo = app.add_subcommand("echo", "send every ping back on ping/echo");
  auto* pingpong = app.add_subcommand("pingpong", "ping at the configured rate and time the echoes (round trip)");
  return RunProgram("beatsync-ping", app, [&] {
    AddNodeOptions(app, node, "ping");
    app.add_option("--duration", duration_s, "Stop after this many seconds (0: until SIGINT/SIGTERM)")
        ->check(CLI::NonNegativeNumber);
    sub->add_flag("--events", events, "Print QoS events and progress as JSON lines on stdout");
    sub->add_option("--json", json_path, "Write the final summary as JSON to this file");
    pingpong->add_option("--json", json_path, "Write the round-trip summary as JSON to this file");
    app.parse(argc, argv);
    StartNode(node);
    const PingConfig cfg = LoadNodeConfig<PingConfig>(node);
    if (PrintConfigIfAsked(node, cfg)) return 0;
    if (pub->parsed()) return RunPublisher(node, cfg, duration_s);
    if (echo->parsed()) return RunEcho(node, duration_s);
    if (pingpong->parsed()) return RunPingPong(node, cfg, duration_s, json_path);
    return RunSubscriber(node, cfg, duration_s, events, json_path);
  });
}
