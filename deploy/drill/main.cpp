// beatsync-drill SCRIPT.yaml: runs the live system (the script's manifest and scenario) through
// the script's timed actions on its nodes, then judges what the safety monitor, the standby
// controller and the robot did, from the recording: report.md, report.json (top-level
// "verdict": "PASS" or "FAIL", one entry per criterion) and timeline.png in the output folder.
// Exits 1 when a criterion fails outside a measured host stall.
#include <nlohmann/json.hpp>

#include <cmath>
#include <algorithm>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <unistd.h>

#include "beatsync/bench/simulated_site.hpp"
#include "beatsync/common/clock.hpp"
#include "beatsync/common/dds/participant.hpp"
#include "beatsync/common/fault_injection.hpp"
#include "beatsync/idl/topics.hpp"
#include "beatsync/common/node.hpp"
#include "beatsync/common/process.hpp"
#include "beatsync/drill/judge.hpp"
#include "beatsync/drill/script.hpp"
#include "beatsync/launcher/cart_link.hpp"
#include "beatsync/launcher/launcher.hpp"
#include "beatsync/simulator/scenario.hpp"
#include "beatsync/system/system.hpp"

namespace beatsync {
namespace {

struct DrillOptions {
  std::string script;
  std::vector<std::string> sets;  // script overrides, path=value
  std::string output_dir;
  std::string json_path;
  bool plots = true;
  std::string config_dir = DefaultConfigDir();
  std::string rejudge_dir;  // judge this earlier run's recording again instead of running
};

// The steps an earlier run of the drill did, from its report.json.
std::vector<drill::DoneStep> StepsOfAnEarlierRun(const nlohmann::json& j, const std::string& path) {
  if (!j.contains("steps") || !j["steps"].is_array()) throw InputError(path + ": no array 'steps' (is it a beatsync-drill report.json?)");
  std::vector<drill::DoneStep> done;
  for (std::size_t i = 0; i < j["steps"].size(); ++i) {
    const auto& e = j["steps"][i];
    const std::string where = path + ": steps[" + std::to_string(i) + "]";
    try {
      drill::DoneStep d;
      d.t_s = e.at("t_s").get<double>();
      d.action = e.at("action").get<std::string>();
      d.node = e.at("node").get<std::string>();
      d.error = e.at("error").get<std::string>();
      d.topic = e.at("topic").get<std::string>();
      d.duration_s = e.at("duration_s").get<double>();
      d.step_ms = e.at("step_ms").get<double>();
      d.percent = e.at("percent").get<int>();
      d.delay_ms = e.value("delay_ms", 0);
      d.jitter_ms = e.value("jitter_ms", 0);
      done.push_back(d);
    } catch (const nlohmann::json::exception& x) {
      throw InputError(where + ": " + x.what());
    }
  }
  return done;
}

std::string ManifestPath(const std::string& name) {
  if (name.find('/') != std::string::npos || name.ends_with(".yaml")) return name;
  return std::string(BEATSYNC_SOURCE_DIR) + "/deploy/manifests/" + name + ".yaml";
}

nlohmann::json Number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

// The script with its overrides, and what it runs on: scenario, system, manifest, folder.
struct Prepared {
  drill::DrillScript script;
  sim::Scenario scenario;
  system::SystemConfig system;
  launch::Manifest manifest;
  std::map<std::string, std::string> standby;  // node -> the node that takes over its work
  std::string dir;                             // the run's folder
  std::string recording;                       // dir/recording.sqlite
  std::string sim_duration;                    // the simulator's --duration, s (outlives the run)
};

// What a run did: the steps as done, in time order, and the nodes that died on their own.
struct RunRecord {
  std::vector<drill::DoneStep> done;
  std::vector<std::string> died;
};

// Reads and checks the script against its manifest before anything starts.
Prepared Prepare(const DrillOptions& o) {
  Prepared p;
  p.script = config::LoadFile<drill::DrillScript>(o.script);
  drill::DrillScript& script = p.script;
  for (const auto& s : o.sets) config::ApplyOverride(script, s);
  p.scenario = sim::LoadScenario(script.scenario, o.config_dir, script.scenario_sets, script.seed);
  p.system = system::LoadSystem(p.scenario.system, o.config_dir);
  const system::SystemConfig& sys = p.system;
  if (script.duration_s <= sys.loop.tracking_start_s + 1.0)
    throw InputError(o.script + ": duration_s " + config::FormatDouble(script.duration_s) + " must exceed the warm-up of system '" +
                     sys.name + "' (" + config::FormatDouble(sys.loop.tracking_start_s) + " s) by more than 1 s");
  std::vector<std::string> manifest_paths;
  for (const auto& m : script.manifests) manifest_paths.push_back(ManifestPath(m));
  if (manifest_paths.empty()) manifest_paths.push_back(ManifestPath(script.manifest));
  p.manifest = launch::LoadManifests(manifest_paths);
  for (const auto& n : p.manifest.nodes)
    if (!n.standby.empty()) p.standby[n.name] = n.standby;
  for (std::size_t i = 0; i < script.steps.size(); ++i) {
    const auto& s = script.steps[i];
    if (s.IsLinkFault()) continue;
    bool found = false;
    for (const auto& n : p.manifest.nodes) found = found || n.name == s.node;
    if (!found)
      throw InputError(o.script + ": steps[" + std::to_string(i) + "].node: '" + s.node + "' is not a node of manifest '" +
                       p.manifest.name + "'");
    if (s.node == "recorder" && s.action != "stop" && s.action != "cont")
      throw InputError(o.script + ": steps[" + std::to_string(i) + "]: the recorder cannot be killed in a drill: the drill is judged from its recording");
  }
  p.dir = !o.rejudge_dir.empty() ? o.rejudge_dir : o.output_dir.empty() ? "runs/drill-" + script.name : o.output_dir;
  p.recording = p.dir + "/recording.sqlite";
  p.sim_duration = std::to_string(static_cast<int>(std::ceil(script.duration_s + 15.0)));
  return p;
}

// An earlier run of this script (--rejudge): its recording, and the steps its report says it did.
RunRecord ReadEarlierRun(const Prepared& p) {
  RunRecord r;
  const std::string report_path = p.dir + "/report.json";
  if (!std::filesystem::exists(p.recording)) throw InputError("--rejudge " + p.dir + ": no recording.sqlite there");
  std::ifstream in(report_path);
  if (!in) throw InputError("--rejudge " + p.dir + ": no report.json there (the steps as the run did them)");
  nlohmann::json earlier;
  try {
    earlier = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& x) {
    throw InputError(report_path + ": " + x.what());
  }
  if (earlier.value("drill", std::string()) != p.script.name)
    throw InputError(report_path + ": drill '" + earlier.value("drill", std::string()) + "', not this script's '" + p.script.name + "'");
  r.done = StepsOfAnEarlierRun(earlier, report_path);
  if (earlier.contains("nodes_died") && earlier["nodes_died"].is_array())
    for (const auto& n : earlier["nodes_died"]) r.died.push_back(n.get<std::string>());
  std::fprintf(stderr, "drill: %s: judging %s again (%zu steps done)\n", p.script.name.c_str(), p.recording.c_str(), r.done.size());
  return r;
}

// The faults the nodes do to themselves: one plan file per node (--faults), that only this
// run's node gets; the signals and restarts go to the launcher.
void PlanActions(const Prepared& p, const DrillOptions& o, launch::LaunchOptions* lo) {
  const drill::DrillScript& script = p.script;
  std::map<std::string, FaultPlan> plans;
  for (std::size_t i = 0; i < script.steps.size(); ++i) {
    const auto& s = script.steps[i];
    if (s.IsLinkFault()) continue;  // the drill's own, below
    if (!s.IsFault()) {
      lo->actions.push_back({s.at_s, s.node, launch::ParseNodeActionKind(s.action, o.script)});
      continue;
    }
    // The fault's own rules check the step (they are the node's).
    const std::string where = o.script + ": steps[" + std::to_string(i) + "]";
    FaultStep f;
    f.fault = s.action == "silence"          ? FaultKind::kSilence
              : s.action == "block_writes"   ? FaultKind::kBlockWrites
              : s.action == "clock_step"     ? FaultKind::kClockStep
              : s.action == "freeze_frames"  ? FaultKind::kFreezeFrames
              : s.action == "corrupt_frames" ? FaultKind::kCorruptFrames
                                             : FaultKind::kArrhythmia;
    f.at_s = s.at_s;
    f.topic = s.topic;
    f.duration_s = s.duration_s;
    f.step_ms = s.step_ms;
    f.corruption = s.corruption == "truncate" ? FrameCorruption::kTruncate : FrameCorruption::kNoise;
    f.record = s.record.empty() || std::filesystem::path(s.record).is_absolute()
                   ? s.record
                   : (std::filesystem::absolute(o.script).parent_path() / s.record).lexically_normal().string();
    f.record_from_s = s.record_from_s;
    config::Validate(f, where);
    if (f.fault == FaultKind::kSilence || (f.fault == FaultKind::kBlockWrites && !f.topic.empty())) {
      bool known = false;
      topics::ForEachTopic([&](const auto& t) { known = known || t.name == f.topic; });
      if (!known) throw InputError(where + ".topic: '" + f.topic + "' is not a topic of the system (beatsync/idl/topics.hpp)");
    }
    if ((f.fault == FaultKind::kFreezeFrames || f.fault == FaultKind::kCorruptFrames) && s.node != "simulator" && s.node != "imaging")
      throw InputError(where + ": " + s.action + " is done by the node that makes the frames (simulator, or imaging with its own "
                       "frame source), not '" + s.node + "'");
    if (f.fault == FaultKind::kArrhythmia && s.node != "simulator")
      throw InputError(where + ": an arrhythmia is the simulated heart's (node simulator), not '" + s.node + "'");
    if (f.fault == FaultKind::kArrhythmia)  // the record read now, not by the simulator once the run is under way
      sim::ReadRecordedBeats(f.record, f.record_from_s, f.duration_s > 0 ? f.duration_s : std::max(1.0, script.duration_s - f.at_s));
    plans[s.node].faults.push_back(f);
  }
  for (const auto& set : script.scenario_sets) {
    auto& args = lo->extra_args["simulator"];
    args.push_back("--scenario-set");
    args.push_back(set);
  }
  std::filesystem::create_directories(p.dir + "/faults");
  for (const auto& [node, plan] : plans) {
    config::Validate(plan, o.script + ": the faults of node '" + node + "'");
    const std::string path = std::filesystem::absolute(p.dir + "/faults/" + node + ".yaml").string();
    std::ofstream(path) << "# beatsync-drill " << script.name << ": the faults node " << node << " does to itself\n"
                        << config::ToYaml(plan);
    lo->extra_args[node].push_back("--faults");
    lo->extra_args[node].push_back(path);
  }
}

// The link faults (the two carts), done by this process on the run's clock (from the run's
// epoch): from its construction, before the run, to Stop() after it; done() the faults as
// they were done.
class LinkFaults {
 public:
  LinkFaults(const drill::DrillScript& script, launch::CartLink& link, std::int64_t epoch_ns) {
    for (const auto& s : script.steps) {
      if (!s.IsLinkFault()) continue;
      if (s.action == "link_loss") {
        commands_.push_back({s.at_s, {"loss", std::to_string(s.percent)}, &s});
        commands_.push_back({s.at_s + s.duration_s, {"loss", "0"}, nullptr});
      } else if (s.action == "link_delay") {
        commands_.push_back({s.at_s, {"delay", std::to_string(s.delay_ms), std::to_string(s.jitter_ms)}, &s});
        commands_.push_back({s.at_s + s.duration_s, {"delay", "off"}, nullptr});
      } else {
        commands_.push_back({s.at_s, {"partition", "on"}, &s});
        commands_.push_back({s.at_s + s.duration_s, {"partition", "off"}, nullptr});
      }
    }
    std::stable_sort(commands_.begin(), commands_.end(), [](const LinkCommand& a, const LinkCommand& b) { return a.at_s < b.at_s; });
    thread_ = std::thread([this, &link, epoch_ns] { RunCommands(link, epoch_ns); });
  }
  ~LinkFaults() { Stop(); }
  LinkFaults(const LinkFaults&) = delete;
  LinkFaults& operator=(const LinkFaults&) = delete;
  void Stop() {
    if (!thread_.joinable()) return;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  // After Stop().
  const std::vector<drill::DoneStep>& done() const { return done_; }

 private:
  struct LinkCommand {
    double at_s;
    std::vector<std::string> args;
    const drill::DrillStep* step;  // the fault it begins (null: the end of one)
  };
  void RunCommands(launch::CartLink& link, std::int64_t epoch_ns) {
    const RealClock clock;
    for (const auto& c : commands_) {
      const std::int64_t due = epoch_ns + SecondsToNs(c.at_s);
      std::unique_lock<std::mutex> lock(mutex_);
      while (!stop_ && clock.SystemNowNs() < due)
        cv_.wait_for(lock, std::chrono::nanoseconds(std::min<std::int64_t>(due - clock.SystemNowNs(), 50'000'000)));
      if (stop_) return;
      lock.unlock();
      // When it was asked for: the rule is in force some 0.1-0.4 s later (two-carts.sh runs
      // nft in a namespace); the judge takes the cut from the streams themselves.
      const double t = NsToSeconds(clock.SystemNowNs() - epoch_ns);
      const auto [rc, out] = link.Run(c.args);
      std::string words;
      for (const auto& a : c.args) words += " " + a;
      // Exit 77: the kernel cannot do it (no tc netem for a delay): a skip, said as such.
      const bool skipped = rc == 77;
      std::fprintf(stderr, "drill: t = %.3f s: two-carts.sh%s%s\n", t, words.c_str(),
                   rc == 0 ? "" : ((skipped ? " skipped: " : " failed: ") + out).c_str());
      lock.lock();
      if (c.step != nullptr) {
        drill::DoneStep d{t, c.step->action, "", "", "", c.step->duration_s, 0.0, c.step->percent, c.step->delay_ms, c.step->jitter_ms};
        if (rc != 0) d.error = (skipped ? "skipped: " : "two-carts.sh failed: ") + out;
        done_.push_back(d);
      } else if (rc != 0 && !skipped && !done_.empty()) {
        done_.back().error = "the link could not be restored: " + out;
      }
    }
  }
  std::vector<LinkCommand> commands_;
  std::vector<drill::DoneStep> done_;
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stop_ = false;
};

// The steps as done: the launcher's as it did them, the link's as this process did them, the
// nodes' own faults at their planned run time (the node's own clock did them), in time order.
std::vector<drill::DoneStep> StepsAsDone(const drill::DrillScript& script, const launch::LaunchResult& launched,
                                         const std::vector<drill::DoneStep>& link_done) {
  std::vector<drill::DoneStep> done;
  for (const auto& a : launched.actions)
    done.push_back({a.system_ns > 0 ? NsToSeconds(a.system_ns - launched.epoch_ns) : a.action.at_s, launch::NodeActionName(a.action.kind),
                    a.action.node, a.error, "", 0.0, 0.0, 0, 0, 0});
  std::size_t signals = 0;
  for (const auto& s : link_done) done.push_back(s);
  for (const auto& s : script.steps) {
    if (s.IsLinkFault()) {
      bool was_done = false;
      for (const auto& d : link_done) was_done = was_done || (d.action == s.action && std::fabs(d.t_s - s.at_s) < 1.0);
      if (!was_done)
        done.push_back({s.at_s, s.action, "", "not reached: the run ended first", "", s.duration_s, 0.0, s.percent, s.delay_ms, s.jitter_ms});
      continue;
    }
    if (!s.IsFault()) {
      if (++signals > launched.actions.size())
        done.push_back({s.at_s, s.action, s.node, "not reached: the run ended first", "", 0.0, 0.0, 0, 0, 0});
      continue;
    }
    done.push_back({s.at_s, s.action, s.node, "", s.topic, s.duration_s, s.step_ms, 0, 0, 0});
  }
  std::stable_sort(done.begin(), done.end(), [](const drill::DoneStep& a, const drill::DoneStep& b) { return a.t_s < b.t_s; });
  return done;
}

// Runs the live system through the script's steps, recording into p.recording.
RunRecord RunTheDrill(const Prepared& p, const DrillOptions& o) {
  const drill::DrillScript& script = p.script;
  std::filesystem::create_directories(p.dir);
  std::filesystem::remove(p.recording);
  launch::LaunchOptions lo;
  lo.duration_s = script.duration_s;
  lo.diagnostics_dir = p.dir;
  lo.vars = bench::SimulatedSiteVars(p.scenario, o.config_dir, p.system.method, p.dir);
  lo.vars["SCENARIO"] = script.scenario;
  lo.vars["SIM_DURATION"] = p.sim_duration;
  lo.vars["RECORDING"] = p.recording;
  PlanActions(p, o, &lo);
  // The two carts: their namespaces for this run, each cart's nodes in its own.
  std::unique_ptr<launch::CartLink> link;
  if (script.two_carts_netns) {
    link = std::make_unique<launch::CartLink>("bsdrill" + std::to_string(getpid() % 100000));
    if (!link->available()) throw InputError(o.script + ": two_carts_netns: the cart link cannot be made here: " + link->unavailable_reason());
    lo.role_command = link->RoleCommands();
    setenv(link->Env().first.c_str(), link->Env().second.c_str(), 1);  // the role commands find their namespaces by it
  }
  // The run's epoch is fixed here: the link faults are timed from it.
  lo.epoch_ns = RealClock().SystemNowNs() + SecondsToNs(p.manifest.epoch_delay_s);
  std::unique_ptr<LinkFaults> link_faults;
  if (link) link_faults = std::make_unique<LinkFaults>(script, *link, lo.epoch_ns);
  std::fprintf(stderr, "drill: %s: %s for %.0f s on %s, %zu steps; recording %s\n", script.name.c_str(), p.scenario.name.c_str(),
               script.duration_s, p.manifest.name.c_str(), script.steps.size(), p.recording.c_str());
  const launch::LaunchResult launched = launch::RunManifest(p.manifest, lo);
  std::vector<drill::DoneStep> link_done;
  if (link_faults) {
    link_faults->Stop();
    link_done = link_faults->done();
  }
  RunRecord r;
  r.done = StepsAsDone(script, launched, link_done);
  r.died = launched.died();
  return r;
}

// What the judge knows of the system beyond the recording, from the config and the profiles.
drill::SystemFacts FactsOf(const Prepared& p, const DrillOptions& o) {
  const drill::DrillScript& script = p.script;
  const system::SystemConfig& sys = p.system;
  drill::SystemFacts facts;
  facts.control_period_s = 1.0 / sys.loop.control_rate_hz;
  facts.tracking_start_s = sys.loop.tracking_start_s;
  facts.standby = p.standby;
  drill::ReadMonitorLines(o.config_dir + "/components/safety_monitor.yaml", &facts);
  bool judged_loss = false;
  for (const auto& s : script.steps) judged_loss = judged_loss || (s.action == "link_loss" && s.percent <= script.criteria.loss_judged_percent);
  if (judged_loss) {
    std::vector<std::string> sets = script.scenario_sets;
    sets.push_back("duration_s=" + p.sim_duration);
    const sim::Scenario bsc = sim::LoadScenario(script.scenario, o.config_dir, sets, p.scenario.seed);
    const bench::TrackTrace trace = bench::RunTrackLikeTheLiveRun(bsc, o.config_dir, sys.method);
    facts.bench_t_s = trace.t_s;
    facts.bench_error_mm = trace.error_mm;
  }
  drill::ReadPredictorCoast(o.config_dir + "/components/motion_predictor.yaml", &facts);
  const std::string profiles = o.config_dir + "/dds";
  for (const auto& t : facts.watched)
    if (auto d = dds::ReaderProfileDeadlineS(profiles, t)) facts.deadline_s[t] = *d;
  if (auto d = dds::ReaderProfileDeadlineS(profiles, std::string(topics::kSafetyMode.name))) facts.safety_mode_silence_s = *d;
  return facts;
}

// report.md, report.json (rejudged-* when judged again), the timeline; the exit code.
int Report(const Prepared& p, const DrillOptions& o, const RunRecord& r, const drill::DrillVerdict& v) {
  const drill::DrillScript& script = p.script;
  const bool rejudge = !o.rejudge_dir.empty();
  const std::string& dir = p.dir;
  const std::string& recording = p.recording;
  const std::vector<drill::DoneStep>& done = r.done;
  const std::vector<std::string>& died = r.died;
  for (const auto& n : died) std::fprintf(stderr, "drill: node %s died on its own during the run\n", n.c_str());

  nlohmann::json j;
  const bool pass = v.pass && died.empty();
  j["verdict"] = pass ? "PASS" : "FAIL";
  j["drill"] = script.name;
  j["scenario"] = p.scenario.name;
  j["seed"] = p.scenario.seed;
  j["manifest"] = p.manifest.name;
  j["two_carts_netns"] = script.two_carts_netns;
  j["duration_s"] = script.duration_s;
  j["recording"] = recording;
  j["steps"] = nlohmann::json::array();
  for (const auto& s : done)
    j["steps"].push_back({{"t_s", s.t_s}, {"action", s.action}, {"node", s.node}, {"error", s.error}, {"topic", s.topic},
                          {"duration_s", s.duration_s}, {"step_ms", s.step_ms}, {"percent", s.percent},
                          {"delay_ms", s.delay_ms}, {"jitter_ms", s.jitter_ms}});
  j["criteria"] = nlohmann::json::array();
  for (const auto& c : v.criteria)
    j["criteria"].push_back({{"step", c.step}, {"criterion", c.name}, {"pass", c.pass}, {"value", Number(c.value)},
                             {"limit", Number(c.limit)}, {"unit", c.unit}, {"detail", c.detail}, {"in_host_stall", c.in_host_stall}});
  j["failed"] = v.failed();
  j["failed_in_host_stalls"] = v.failed_in_host_stalls();
  j["nodes_died"] = died;
  j["safety_changes"] = nlohmann::json::array();
  for (const auto& c : v.run.safety) j["safety_changes"].push_back({{"t_s", c.t_s}, {"mode", c.mode}, {"reason", c.reason}});
  j["tracking"] = {{"mae_mm", v.run.tracking.mae}, {"peak_mm", v.run.tracking.peak}};
  j["tool_past_tissue"] = {{"max_mm", v.run.max_past_tissue_mm}, {"t_s", v.run.max_past_tissue_t_s}};
  j["host_stalls"] = v.run.host_stalls.size();
  std::string md = drill::FormatMarkdown(script, done, v);
  if (!died.empty()) {
    md += "\nNodes that died on their own (not by a step):";
    for (const auto& n : died) md += " " + n;
    md += ": the verdict is FAIL.\n";
  }
  // Judged again: beside the run's own report, which stays as it was.
  const std::string stem = rejudge ? "/rejudged-" : "/";
  std::ofstream(dir + stem + "report.md") << md;
  std::ofstream(dir + stem + "report.json") << j.dump(2) << "\n";
  if (!o.json_path.empty()) {
    std::ofstream out(o.json_path);
    if (!out) throw InputError("--json '" + o.json_path + "': cannot write");
    out << j.dump(2) << "\n";
  }
  if (o.plots) {
    SpawnOptions p;
    p.executable = PlottingPython();
    p.args = {std::string(BEATSYNC_SOURCE_DIR) + "/scripts/plot_drill.py", recording, dir + stem + "report.json", dir + stem + "timeline.png"};
    p.capture_output = false;
    std::fflush(stdout);
    auto child = ChildProcess::Spawn(p);
    const auto st = child->WaitFor(std::chrono::milliseconds(120000));
    if (!st || !st->Success()) std::fprintf(stderr, "drill: plotting failed (%s); the report stands\n", st ? st->Describe().c_str() : "timed out");
  }
  std::cout << md;
  std::fprintf(stderr, "drill: %s: %s; %sreport.md, %sreport.json, %stimeline.png in %s\n", script.name.c_str(), pass ? "PASS" : "FAIL",
               stem.c_str() + 1, stem.c_str() + 1, stem.c_str() + 1, dir.c_str());
  return pass ? 0 : 1;
}

int Run(const DrillOptions& o) {
  const Prepared p = Prepare(o);
  const RunRecord r = o.rejudge_dir.empty() ? RunTheDrill(p, o) : ReadEarlierRun(p);
  const drill::DrillVerdict v = drill::JudgeDrill(p.recording, r.done, p.script.criteria, FactsOf(p, o));
  return Report(p, o, r, v);
}

}  // namespace
}  // namespace beatsync

int main(int argc, char** argv) {
  using namespace beatsync;
  CLI::App app{"beatsync-drill: the live system through a script of faults, judged from its recording"};
  DrillOptions o;
  app.add_option("script", o.script, "Drill script (deploy/drills/*.yaml)")->required()->check(CLI::ExistingFile);
  app.add_option("--set", o.sets, "Override a field of the script: path.to.key=value, e.g. criteria.tissue_margin_mm=-0.5 (repeatable)");
  app.add_option("--output-dir", o.output_dir, "Where the recording and the report go (default runs/drill-NAME)");
  app.add_option("--json", o.json_path, "Also write report.json here");
  app.add_flag("!--no-plots", o.plots, "Do not write timeline.png");
  app.add_option("--config-dir", o.config_dir, "Root of config/")->capture_default_str();
  app.add_option("--rejudge", o.rejudge_dir,
                 "Run nothing: judge again the recording in this folder, an earlier run of the same script (its report.json "
                 "has the steps done), with the script's criteria as given now; writes rejudged-report.md/.json there")
      ->check(CLI::ExistingDirectory);
  return RunProgram("beatsync-drill", app, [&] {
    app.parse(argc, argv);
    Shutdown::Install();
    return Run(o);
  });
}
