// beatsync-live: the whole system live on this machine (a deploy/ manifest, by default
// single-host), then the run's report from its recording: the tracking table (the bench's
// metrics, truth vs robot) beside the bench's for the same scenario and seed, the latency of
// each pipeline stage, DDS latency, deadline misses and losses per topic, CPU per node, and
// PNG plots. --json writes the summary. Exits non-zero if any node died.
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "beatsync/bench/simulated_site.hpp"
#include "beatsync/bench/track.hpp"
#include "beatsync/common/fault_injection.hpp"
#include "beatsync/common/node.hpp"
#include "beatsync/common/process.hpp"
#include "beatsync/launcher/launcher.hpp"
#include "beatsync/recorder/run_report.hpp"
#include "beatsync/simulator/scenario.hpp"

namespace beatsync {
namespace {

struct LiveOptions {
  std::string scenario = "bowthorpe2016-us";
  double duration_s = 30;
  std::int64_t seed = -1;
  std::string method;  // method file (empty: the scenario's system's)
  // Deployment manifests, run as one (the two carts on one machine: each role under its command).
  std::vector<std::string> manifests = {std::string(BEATSYNC_SOURCE_DIR) + "/deploy/manifests/single-host.yaml"};
  std::vector<std::string> role_commands;  // ROLE=COMMAND (launcher.hpp, ParseRoleCommand)
  std::vector<std::string> clock_offsets;  // ROLE=MS: the role's nodes' clocks MS ahead (tests; a fault plan)
  std::string output_dir;
  std::string json_path;
  bool json_hop_samples = false;
  bool plots = true;
  bool bench = true;
  std::vector<std::string> vars;
  std::string config_dir = DefaultConfigDir();
};

std::string Timestamp() {
  const std::time_t now = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", std::localtime(&now));
  return buf;
}

struct BenchSameSeed {
  ErrorMetrics metrics;
  std::string csv;
};

// The bench's closed loop for the same scenario, seed, method and window.
BenchSameSeed RunBench(const sim::Scenario& sc, const std::string& config_dir, const std::string& method_file, double t0,
                       double t1, const std::string& csv_path) {
  const bench::TrackTrace trace = bench::RunTrackLikeTheLiveRun(sc, config_dir, method_file);
  std::vector<double> e;
  std::ofstream csv(csv_path);
  csv << "# bench " << system::LoadMethod(method_file, config_dir).label << " | " << sc.name << " seed " << sc.seed << "\n";
  csv << "t_s,error_mm\n";
  for (std::size_t i = 0; i < trace.t_s.size(); ++i) {
    if (trace.t_s[i] < t0 || trace.t_s[i] > t1) continue;
    e.push_back(trace.error_mm[i]);
    csv << trace.t_s[i] << "," << trace.error_mm[i] << "\n";
  }
  return {ComputeErrorMetrics(e), csv_path};
}

int Run(const LiveOptions& o) {
  // The scenario is loaded here first, so a bad name or file fails before anything starts.
  sim::Scenario sc = sim::LoadScenario(o.scenario, o.config_dir, {}, o.seed);
  const system::SystemConfig sys = system::LoadSystem(sc.system, o.config_dir);
  const std::string method_file = o.method.empty() ? sys.method : o.method;
  const system::MethodConfig method = system::LoadMethod(method_file, o.config_dir);
  if (o.duration_s <= sys.loop.tracking_start_s)
    throw InputError("--duration " + config::FormatDouble(o.duration_s) + " s: must exceed the warm-up of system '" + sys.name +
                     "' (loop.tracking_start_s = " + config::FormatDouble(sys.loop.tracking_start_s) + " s)");
  const std::string dir = o.output_dir.empty() ? "runs/" + sc.name + "-" + Timestamp() : o.output_dir;
  std::filesystem::create_directories(dir);
  const std::string recording = dir + "/recording.sqlite";
  // The simulated world runs a little past the end so that no stream ends inside the run.
  const double sim_duration = std::ceil(o.duration_s + 15.0);

  const launch::Manifest manifest = launch::LoadManifests(o.manifests);
  launch::LaunchOptions lo;
  for (const auto& rc : o.role_commands) lo.role_command.insert(launch::ParseRoleCommand(rc, "--role-command"));
  lo.duration_s = o.duration_s;
  lo.diagnostics_dir = dir;
  // A host whose clock disagrees, for tests: each beatsync node of the role gets a fault plan
  // (beatsync/common/fault_injection.hpp) whose clock step comes before the run's start.
  for (const auto& co : o.clock_offsets) {
    const auto eq = co.find('=');
    if (eq == std::string::npos || eq == 0) throw InputError("--clock-offset '" + co + "': expected ROLE=MS");
    const std::string role = co.substr(0, eq), ms_text = co.substr(eq + 1);
    char* end = nullptr;
    const double ms = std::strtod(ms_text.c_str(), &end);
    if (end == ms_text.c_str() || *end != '\0' || !std::isfinite(ms) || ms == 0 || std::fabs(ms) > 1e6)
      throw InputError("--clock-offset " + co + ": '" + ms_text + "' is not a non-zero number of milliseconds");
    FaultPlan plan;
    FaultStep step;
    step.at_s = -3600;
    step.fault = FaultKind::kClockStep;
    step.step_ms = ms;
    plan.faults.push_back(step);
    int nodes = 0;
    std::filesystem::create_directories(dir + "/faults");
    for (const auto& n : manifest.nodes) {
      if (n.role != role || !n.pass_name) continue;
      const std::string path = std::filesystem::absolute(dir + "/faults/" + n.name + ".yaml").string();
      std::ofstream(path) << "# beatsync-live --clock-offset " << co << "\n" << config::ToYaml(plan);
      lo.extra_args[n.name].push_back("--faults");
      lo.extra_args[n.name].push_back(path);
      ++nodes;
    }
    if (nodes == 0) throw InputError("--clock-offset " + co + ": no beatsync node of the manifests has role '" + role + "'");
  }
  lo.vars = bench::SimulatedSiteVars(sc, o.config_dir, method_file, dir);
  lo.vars["SCENARIO"] = o.scenario;
  lo.vars["SIM_DURATION"] = std::to_string(static_cast<int>(sim_duration));
  lo.vars["RECORDING"] = recording;
  for (const auto& v : o.vars) lo.vars.insert_or_assign(launch::ParseAssignment(v, "--var").first, launch::ParseAssignment(v, "--var").second);
  std::fprintf(stderr, "live: %s seed %lld for %.0f s, system '%s', method '%s' (%s); recording %s\n", sc.name.c_str(),
               static_cast<long long>(sc.seed), o.duration_s, sys.name.c_str(), method.label.c_str(), method_file.c_str(),
               recording.c_str());
  const launch::LaunchResult launched = launch::RunManifest(manifest, lo);
  if (Shutdown::Requested()) std::fprintf(stderr, "live: interrupted; reporting what was recorded\n");

  recorder::ReportOptions ro;
  ro.tracking_start_s = sys.loop.tracking_start_s;
  ro.end_s = o.duration_s;
  const recorder::RunReport report = recorder::AnalyseRecording(recording, ro);
  std::cout << recorder::FormatReport(report);

  std::optional<BenchSameSeed> bench;
  if (o.bench) {
    sim::Scenario bsc = sim::LoadScenario(o.scenario, o.config_dir, {"duration_s=" + std::to_string(sim_duration)}, sc.seed);
    bench = RunBench(bsc, o.config_dir, method_file, report.window_start_s, report.window_end_s, dir + "/bench_error.csv");
    std::printf("\nBench, same scenario, seed, method and window: MAE %.3f  ISE %.3f  peak %.3f  RMS %.3f mm;"
                " live / bench MAE = %.2f\n",
                bench->metrics.mae, bench->metrics.ise, bench->metrics.peak, bench->metrics.rms,
                report.tracking.mae / std::max(bench->metrics.mae, 1e-12));
  }
  std::vector<std::string> plots;
  if (o.plots) {
    SpawnOptions p;
    p.executable = PlottingPython();
    p.args = {std::string(BEATSYNC_SOURCE_DIR) + "/scripts/plot_live.py", recording, dir};
    if (bench) {
      p.args.push_back("--bench-csv");
      p.args.push_back(bench->csv);
    }
    p.capture_output = false;
    std::fflush(stdout);
    auto child = ChildProcess::Spawn(p);
    const auto st = child->WaitFor(std::chrono::milliseconds(120000));
    if (st && st->Success()) plots = {dir + "/tracking.png", dir + "/latency.png"};
    else std::fprintf(stderr, "live: plotting failed (%s); the report above stands\n", st ? st->Describe().c_str() : "timed out");
  }
  const auto died = launched.died();
  for (const auto& n : died) std::fprintf(stderr, "live: node %s died during the run\n", n.c_str());

  nlohmann::json j;
  j["scenario"] = sc.name;
  j["seed"] = sc.seed;
  j["system"] = sys.name;
  j["method"] = method.label;
  j["method_file"] = method_file;
  j["duration_s"] = o.duration_s;
  j["window_s"] = {report.window_start_s, report.window_end_s};
  j["tracking"] = {{"mae_mm", report.tracking.mae}, {"ise_mm2", report.tracking.ise}, {"peak_mm", report.tracking.peak},
                   {"rms_mm", report.tracking.rms}, {"samples", report.tracking.count}};
  if (bench)
    j["bench_same_seed"] = {{"mae_mm", bench->metrics.mae}, {"ise_mm2", bench->metrics.ise},
                            {"peak_mm", bench->metrics.peak}, {"rms_mm", bench->metrics.rms}};
  j["hops"] = nlohmann::json::array();
  for (const auto& h : report.hops)
    j["hops"].push_back({{"hop", h.hop}, {"p50_ms", h.ms.p50}, {"p99_ms", h.ms.p99}, {"max_ms", h.ms.max},
                         {"n", h.ms.count}, {"spans", h.measures}});
  // Each interval, for pooling several runs' hops (scripts/console_cost.sh): a run's p99 is its
  // 1 % slowest, which one host stall can move more than the cost being measured.
  if (o.json_hop_samples)
    for (std::size_t i = 0; i < report.hops.size(); ++i) j["hops"][i]["samples_ms"] = report.hops[i].samples_ms;
  j["deadline_misses"] = nlohmann::json::object();
  j["topics"] = nlohmann::json::array();
  j["deadline_misses_in_host_stalls"] = nlohmann::json::object();
  j["deadline_misses_before_start"] = nlohmann::json::object();
  for (const auto& t : report.topics) {
    j["deadline_misses"][t.topic] = t.deadline_misses;
    j["deadline_misses_in_host_stalls"][t.topic] = t.deadline_misses_in_host_stalls;
    j["deadline_misses_before_start"][t.topic] = t.deadline_misses_before_start;
    j["topics"].push_back({{"topic", t.topic}, {"samples", t.samples}, {"rate_hz", t.rate_hz}, {"lost", t.lost},
                           {"transport_p50_ms", t.transport_ms.p50}, {"transport_p99_ms", t.transport_ms.p99}});
  }
  j["cpu_percent"] = nlohmann::json::object();
  for (const auto& c : report.cpu) j["cpu_percent"][c.node] = {{"mean", c.mean_percent}, {"max", c.max_percent}};
  j["nodes_died"] = died;
  j["nodes"] = nlohmann::json::array();
  for (const auto& n : launched.nodes) {
    j["nodes"].push_back({{"name", n.name}, {"ended", n.ended}, {"clean", n.clean}});
    if (!n.clean) j["nodes"].back()["last_stderr"] = n.last_stderr;
  }
  j["samples_lost"] = report.samples_lost;
  j["retracting_states"] = report.retracting_states;
  j["approaching_states"] = report.approaching_states;
  j["holding_states"] = report.holding_states;
  j["states_without_truth"] = report.states_without_truth;
  j["command_sources"] = report.command_sources;
  j["security_events"] = nlohmann::json::array();
  for (const auto& e : report.security_events)
    j["security_events"].push_back({{"t_s", e.t_s}, {"source", e.source}, {"kind", e.kind}, {"topic", e.topic}, {"detail", e.detail}});
  j["tool_past_tissue"] = {{"max_mm", report.max_past_tissue_mm}, {"t_s", report.max_past_tissue_t_s}};
  j["deadline_misses_unexplained"] = report.deadline_misses_unexplained();
  j["safety_retractions"] = report.safety_retractions;
  j["safety_retractions_in_host_stalls"] = report.safety_retractions_in_host_stalls;
  j["host_probe"] = report.host_probe;
  j["clock_offsets_ms"] = nlohmann::json::object();
  for (const auto& [host, o] : report.clock_offsets) j["clock_offsets_ms"][host] = 1e-6 * static_cast<double>(o.first);
  j["host_stalls"] = nlohmann::json::array();
  for (const auto& st : report.host_stalls) j["host_stalls"].push_back({{"t_s", st.t_s}, {"ms", st.ms}});
  j["tracking_following"] = {{"mae_mm", report.tracking_following.mae}, {"rms_mm", report.tracking_following.rms},
                             {"peak_mm", report.tracking_following.peak}, {"samples", report.tracking_following.count}};
  // The safety monitor's own view: every mode change with its reason (a stream it saw late, a
  // recovery), which the recorder's reader may not have seen the same way.
  j["safety_changes"] = nlohmann::json::array();
  for (const auto& c : report.safety) j["safety_changes"].push_back({{"t_s", c.t_s}, {"mode", c.mode}, {"reason", c.reason}});
  j["recording"] = recording;
  j["plots"] = plots;
  j["launch_exit_code"] = launched.exit_code;
  if (!o.json_path.empty()) {
    std::ofstream out(o.json_path);
    if (!out) throw InputError("--json '" + o.json_path + "': cannot write");
    out << j.dump(2) << "\n";
  }
  std::fprintf(stderr, "live: recording, plots and bench_error.csv in %s\n", dir.c_str());
  return launched.exit_code != 0 || !died.empty() ? 1 : 0;
}

}  // namespace
}  // namespace beatsync

int main(int argc, char** argv) {
  using namespace beatsync;
  CLI::App app{"beatsync-live: the whole system live, then the report from its recording"};
  LiveOptions o;
  // The last of a repeated option counts: scripts/main.sh gives defaults that its own
  // arguments, after them, override.
  app.add_option("--scenario", o.scenario, "Scenario name (config/scenarios/NAME.yaml) or YAML file")->capture_default_str()
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app.add_option("--duration", o.duration_s, "Run time, s")->check(CLI::PositiveNumber)->capture_default_str()
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app.add_option("--seed", o.seed, "Random seed (overrides the scenario's)")->check(CLI::NonNegativeNumber)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app.add_option("--method", o.method, "Method file the predictor and controllers run: config/methods/NAME.yaml or a YAML file (default: the scenario's system's)")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app.add_option("--manifest", o.manifests, "Deployment manifest; several run as one (repeatable)")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  app.add_option("--role-command", o.role_commands,
                 "ROLE=COMMAND: start the nodes of ROLE under COMMAND, e.g. "
                 "imaging-cart='deploy/netns/two-carts.sh exec imaging' (repeatable)");
  app.add_option("--clock-offset", o.clock_offsets,
                 "ROLE=MS (tests): the nodes of ROLE run with their system clock MS ms ahead, through a fault plan (repeatable)");
  app.add_option("--output-dir", o.output_dir, "Where the recording and plots go (default runs/SCENARIO-TIME)")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app.add_option("--json", o.json_path, "Also write the summary as JSON here")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app.add_flag("--json-hop-samples", o.json_hop_samples, "With --json: every hop's intervals too, not only their summary");
  app.add_flag("!--no-plots", o.plots, "Do not write PNG plots");
  app.add_flag("!--no-bench", o.bench, "Do not run the bench for comparison");
  app.add_option("--var", o.vars, "Set a manifest variable NAME=value (repeatable)");
  app.add_option("--config-dir", o.config_dir, "Root of config/")->capture_default_str()
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  return RunProgram("beatsync-live", app, [&] {
    app.parse(argc, argv);
    Shutdown::Install();
    return Run(o);
  });
}
