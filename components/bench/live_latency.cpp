#include "live_latency.hpp"

#include "beatsync/bench/simulated_site.hpp"
#include "beatsync/system/system.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "beatsync/common/error.hpp"
#include "beatsync/common/node.hpp"
#include "beatsync/common/stats.hpp"
#include "beatsync/launcher/launcher.hpp"
#include "beatsync/recorder/run_report.hpp"
#include "beatsync/recorder/sqlite_store.hpp"
#include "beatsync/simulator/scenario.hpp"

namespace beatsync::bench {

namespace {

launch::Manifest SingleHost() {
  return launch::LoadManifest(std::string(BEATSYNC_SOURCE_DIR) + "/deploy/manifests/single-host.yaml");
}

// Lateness of the robot's ticks (stamp_acquired - its slot k dt on the run clock), us.
Summary LoopJitter(const std::string& recording, std::int64_t epoch_ns, double rate_hz, std::int64_t* ticks) {
  recorder::SqliteReader db(recording);
  const double dt_ns = 1e9 / rate_hz;
  std::vector<double> late;
  db.Query("SELECT stamp_acquired_ns FROM robot_state ORDER BY stamp_acquired_ns", [&](const std::vector<recorder::Value>& v) {
    const double rel = static_cast<double>(std::get<std::int64_t>(v[0]) - epoch_ns);
    if (rel < 0) return;
    late.push_back(1e-3 * (rel - std::floor(rel / dt_ns) * dt_ns));
  });
  *ticks = static_cast<std::int64_t>(late.size());
  return Summarize(late);
}

nlohmann::json HopsJson(const recorder::RunReport& r) {
  nlohmann::json hops = nlohmann::json::array();
  for (const auto& h : r.hops) hops.push_back({{"hop", h.hop}, {"p50_ms", h.ms.p50}, {"p99_ms", h.ms.p99}, {"n", h.ms.count}});
  return hops;
}

}  // namespace

int RunLiveLatency(const LiveLatencyArgs& a) {
  namespace fs = std::filesystem;
  fs::create_directories(a.output_dir);
  nlohmann::json j;

  // 1. The real chain (bowthorpe2016-us) with Fast DDS's own ping-pong beside it, same run,
  //    same load, same priority as the controllers.
  {
    const sim::Scenario sc = sim::LoadScenario("bowthorpe2016-us", DefaultConfigDir());
    const system::SystemConfig sys = system::LoadSystem(sc.system, DefaultConfigDir());
    launch::Manifest m = SingleHost();
    const std::string pingpong_json = fs::absolute(a.output_dir + "/pingpong.json").string();
    launch::NodeEntry echo;
    echo.name = "ping-echo";
    echo.executable = "beatsync-ping";
    echo.args = {"echo"};
    echo.rt_priority = 38;
    launch::NodeEntry pinger = echo;
    pinger.name = "ping-pong";
    pinger.args = {"pingpong", "--json", pingpong_json, "--set", "rate_hz=100"};
    m.nodes.insert(m.nodes.begin() + 1, echo);
    m.nodes.push_back(pinger);  // stops first, writes its summary
    launch::LaunchOptions lo;
    lo.duration_s = a.duration_s;
    const std::string rec = fs::absolute(a.output_dir + "/chain.sqlite").string();
    lo.vars = SimulatedSiteVars(sc, DefaultConfigDir(), "", a.output_dir + "/chain");
    lo.vars["RECORDING"] = rec;
    lo.vars["SIM_DURATION"] = std::to_string(static_cast<int>(a.duration_s + 15));
    std::fprintf(stderr, "live-latency: the chain (bowthorpe2016-us) with a ping-pong pair, %.0f s\n", a.duration_s);
    const auto launched = launch::RunManifest(m, lo);
    if (launched.exit_code != 0) throw std::runtime_error("the chain run failed (a node died); see its output above");
    recorder::ReportOptions ro;
    ro.tracking_start_s = sys.loop.tracking_start_s;
    ro.end_s = a.duration_s;
    const auto report = recorder::AnalyseRecording(rec, ro);
    std::ifstream pp(pingpong_json);
    if (!pp) throw std::runtime_error("no ping-pong summary at " + pingpong_json);
    const auto ping = nlohmann::json::parse(pp);
    const double ping_p50 = ping["one_way_us_p50"].get<double>() * 1e-3, ping_p99 = ping["one_way_us_p99"].get<double>() * 1e-3;
    std::printf("\nLive latency on this host: the pipeline's hops and Fast DDS's own ping-pong (one way = round trip / 2), ms\n");
    std::printf("  %-11s %8s %8s %8s  %s\n", "hop", "p50", "p99", "p99/pp", "spans");
    std::printf("  %-11s %8.3f %8.3f %8s  %s\n", "ping-pong", ping_p50, ping_p99, "1.00", "ping -> echo -> back, halved (64 B, 100 Hz)");
    for (const auto& h : report.hops)
      std::printf("  %-11s %8.3f %8.3f %8.2f  %s\n", h.hop.c_str(), h.ms.p50, h.ms.p99, h.ms.p99 / ping_p99, h.measures.c_str());
    std::printf("\n  CPU per node, %% of one core: ");
    for (const auto& c : report.cpu) std::printf("%s %.1f  ", c.node.c_str(), c.mean_percent);
    std::printf("\n  deadline misses: ");
    std::int64_t misses = 0;
    for (const auto& t : report.topics) misses += t.deadline_misses;
    std::printf("%lld in all; samples lost %lld\n", static_cast<long long>(misses), static_cast<long long>(report.samples_lost));
    j["chain"] = {{"duration_s", a.duration_s}, {"pingpong_one_way_ms", {{"p50", ping_p50}, {"p99", ping_p99}}},
                  {"hops", HopsJson(report)}, {"deadline_misses", misses}, {"samples_lost", report.samples_lost}};
    j["chain"]["cpu_percent"] = nlohmann::json::object();
    for (const auto& c : report.cpu) j["chain"]["cpu_percent"][c.node] = c.mean_percent;
  }

  // 2. The 2 kHz loop of bebek2007-ecg (sonomicrometry: the POI straight from the sensor
  //    model), the rates the loop does not need at 2 kHz lowered.
  if (a.loop_duration_s > 0) {
    const sim::Scenario sc = sim::LoadScenario("bebek2007-ecg", DefaultConfigDir());
    const system::SystemConfig sys = system::LoadSystem(sc.system, DefaultConfigDir());
    launch::Manifest m = SingleHost();
    launch::LaunchOptions lo;
    lo.duration_s = a.loop_duration_s;
    const std::string rec = fs::absolute(a.output_dir + "/loop-2khz.sqlite").string();
    lo.vars = SimulatedSiteVars(sc, DefaultConfigDir(), "", a.output_dir + "/loop-2khz");
    lo.vars.insert_or_assign("RECORDING", rec);
    lo.vars.insert_or_assign("POI_SOURCE", "direct");
    lo.vars.insert_or_assign("TRUTH_RATE_HZ", "1000");
    lo.vars.insert_or_assign("PREDICTION_RATE_HZ", "500");
    lo.vars.insert_or_assign("SURGEON_RATE_HZ", "100");
    lo.vars.insert_or_assign("SIM_DURATION", std::to_string(static_cast<int>(a.loop_duration_s + 15)));
    std::fprintf(stderr, "live-latency: the 2 kHz loop (bebek2007-ecg), %.0f s\n", a.loop_duration_s);
    const auto launched = launch::RunManifest(m, lo);
    recorder::ReportOptions ro;
    ro.tracking_start_s = sys.loop.tracking_start_s;
    ro.end_s = a.loop_duration_s;
    const auto report = recorder::AnalyseRecording(rec, ro);
    std::int64_t ticks = 0;
    const Summary jitter = LoopJitter(rec, report.epoch_ns, sys.loop.control_rate_hz, &ticks);
    const double expected = (report.last_s - std::max(0.0, report.first_s)) * sys.loop.control_rate_hz;
    std::printf("\n2 kHz loop, bebek2007-ecg, %.0f s: robot ticks %lld of %.0f (%.1f %%); tick lateness p50 %.0f us, p99 %.0f us, max %.0f us\n",
                a.loop_duration_s, static_cast<long long>(ticks), expected, 100.0 * static_cast<double>(ticks) / std::max(expected, 1.0),
                jitter.p50, jitter.p99, jitter.max);
    std::printf("  %-18s %9s\n", "topic", "deadline");
    nlohmann::json misses = nlohmann::json::object();
    for (const auto& t : report.topics) {
      std::printf("  %-18s %9lld\n", t.topic.c_str(), static_cast<long long>(t.deadline_misses));
      misses[t.topic] = t.deadline_misses;
    }
    std::printf("  tracking MAE %.3f mm (RMS %.3f); robot retracting in %d states; nodes died: %zu\n", report.tracking.mae,
                report.tracking.rms, report.retracting_states, launched.died().size());
    j["loop_2khz"] = {{"duration_s", a.loop_duration_s}, {"ticks", ticks}, {"expected_ticks", expected},
                      {"jitter_us", {{"p50", jitter.p50}, {"p99", jitter.p99}, {"max", jitter.max}}},
                      {"deadline_misses", misses}, {"hops", HopsJson(report)}, {"tracking_mae_mm", report.tracking.mae},
                      {"retracting_states", report.retracting_states}, {"nodes_died", launched.died()}};
  }
  if (!a.json_path.empty()) {
    std::ofstream out(a.json_path);
    if (!out) throw InputError("--json '" + a.json_path + "': cannot write");
    out << j.dump(2) << "\n";
  }
  return 0;
}

}  // namespace beatsync::bench
