// beatsync-bench: the deterministic bench on simulated time.
//   scenario show NAME|FILE           the fully resolved scenario, every field with its default
//   predict --scenario NAME|FILE      open-loop prediction of every estimator vs truth
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <iostream>

#include "beatsync/common/json_output.hpp"
#include "beatsync/bench/image.hpp"
#include "beatsync/bench/predict.hpp"
#include "beatsync/bench/track.hpp"
#include "beatsync/common/process.hpp"
#include "beatsync/common/node.hpp"
#include "beatsync/simulator/scenario.hpp"
#include "live_latency.hpp"

namespace beatsync::bench {
namespace {

struct ScenarioArgs {
  std::string scenario;
  std::vector<std::string> sets;
  std::int64_t seed = -1;
  double duration_s = 0;
  std::string config_dir = DefaultConfigDir();
  std::string json_path;
  std::vector<std::string> own_sets;  // overrides of our estimator's config (predict, track)
  std::vector<std::string> system_sets;  // overrides of the scenario's system (loop, sensor timing)

  void AddOwnSet(CLI::App* cmd) {
    cmd->add_option("--own-set", own_sets,
                    "Override one field of our estimator's config: path=value, e.g. beat_template.forgetting=0.9 "
                    "(repeatable; the papers' rows are fixed)");
  }

  void Add(CLI::App* cmd, bool positional) {
    if (positional)
      cmd->add_option("scenario", scenario, "Scenario name (config/scenarios/NAME.yaml) or YAML file")->required();
    else
      cmd->add_option("--scenario", scenario, "Scenario name (config/scenarios/NAME.yaml) or YAML file")->required();
    cmd->add_option("--set", sets, "Override one scenario field: path.to.field=value (repeatable)");
    cmd->add_option("--system-set", system_sets,
                    "Override one field of the scenario's system: path.to.field=value, e.g. loop.horizon_steps=10 (repeatable)");
    cmd->add_option("--seed", seed, "Random seed (overrides the scenario's)")->check(CLI::NonNegativeNumber);
    cmd->add_option("--duration", duration_s, "Simulated duration, s (overrides the scenario's)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--config-dir", config_dir, "Root of config/")->capture_default_str();
  }
  sim::Scenario Load() const {
    std::vector<std::string> all = sets;
    if (duration_s > 0) all.push_back("duration_s=" + std::to_string(duration_s));
    return sim::LoadScenario(scenario, config_dir, all, seed);
  }
  World LoadWorld() const { return bench::LoadWorld(Load(), config_dir, system_sets); }
};

nlohmann::json MetricsJson(const ErrorMetrics& m) {
  return {{"mae_mm", m.mae}, {"ise_mm2", m.ise}, {"peak_mm", m.peak}, {"rms_mm", m.rms}};
}

int RunPredict(const ScenarioArgs& args) {
  const World world = args.LoadWorld();
  const sim::Scenario& sc = world.scenario;
  std::fprintf(stderr, "predict: %s seed %lld, %.0f s simulated\n", sc.name.c_str(), static_cast<long long>(sc.seed),
               sc.duration_s);
  const PredictReport r = RunPredictBench(world, PredictionMethods(world, OwnMethods(world, args.config_dir), args.own_sets));
  const bool to_stdout = args.json_path == "-";
  std::FILE* out = to_stdout ? stderr : stdout;
  std::fprintf(out, "\nOpen-loop prediction, %s (seed %ld): error of the POI estimate vs truth, mm\n", r.scenario.c_str(),
               r.seed);
  std::fprintf(out, "estimate made now, from data available now; and at the horizon (%d steps of %.4g s)\n",
               world.system.loop.horizon_steps, 1.0 / world.system.loop.control_rate_hz);
  std::fprintf(out, "%-14s %-6s | %8s %8s %8s %8s | %8s %8s\n", "method", "paper", "MAE", "ISE", "peak", "RMS", "MAE@H",
               "RMS@H");
  for (const auto& row : r.rows)
    std::fprintf(out, "%-14s %-6s | %8.3f %8.3f %8.3f %8.3f | %8.3f %8.3f\n", row.method.c_str(),
                 row.paper_method ? "yes" : "ours", row.now.mae, row.now.ise, row.now.peak, row.now.rms, row.horizon.mae,
                 row.horizon.rms);
  std::fprintf(out, "(%.2f s wall for %.0f s simulated)\n", r.elapsed_s, r.duration_s);
  nlohmann::json j = {{"scenario", r.scenario}, {"seed", r.seed}, {"duration_s", r.duration_s}, {"elapsed_s", r.elapsed_s}};
  j["rows"] = nlohmann::json::array();
  for (const auto& row : r.rows) {
    nlohmann::json jr = MetricsJson(row.now);
    jr["method"] = row.method;
    jr["paper_method"] = row.paper_method;
    jr["horizon"] = MetricsJson(row.horizon);
    j["rows"].push_back(jr);
  }
  WriteJson(args.json_path, j);
  return 0;
}

nlohmann::json Num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::string Fig(double v) {
  char buf[32];
  if (!std::isfinite(v)) return "   -   ";
  std::snprintf(buf, sizeof buf, "%7.3f", v);
  return buf;
}

bool HasFeedbackOnly(const TrackTrace& t) { return t.feedback_only.size() == t.t_s.size() && !t.t_s.empty(); }

void WritePlots(const std::string& dir, const TrackReport& r, const std::vector<TrackTrace>& traces) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  std::vector<std::string> files;
  for (std::size_t i = 0; i < traces.size(); ++i) {
    std::string slug = r.rows[i].method;
    for (char& c : slug)
      if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    const std::string csv = dir + "/" + r.scenario + "_" + slug + ".csv";
    std::ofstream out(csv);
    if (!out) throw InputError("cannot write '" + csv + "'");
    out << "# " << r.rows[i].method << " | " << r.scenario << " seed " << r.seed << "\n";
    out << "t_s,surgeon_mm,distance_mm,error_mm,poi_mm,tool_mm,input" << (HasFeedbackOnly(traces[i]) ? ",feedback_only" : "") << "\n";
    const TrackTrace& t = traces[i];
    for (std::size_t k = 0; k < t.t_s.size(); ++k) {
      out << t.t_s[k] << ',' << t.surgeon_mm[k] << ',' << t.distance_mm[k] << ',' << t.error_mm[k] << ','
          << t.poi_mm[k] << ',' << t.tool_mm[k] << ',' << t.input[k];
      if (HasFeedbackOnly(t)) out << ',' << (t.feedback_only[k] ? 1 : 0);
      out << '\n';
    }
    files.push_back(csv);
  }
  const std::string script = std::string(BEATSYNC_SOURCE_DIR) + "/scripts/plot_track.py";
  SpawnOptions o;
  o.executable = PlottingPython();
  o.args = {script};
  o.args.insert(o.args.end(), files.begin(), files.end());
  o.capture_output = false;
  auto p = ChildProcess::Spawn(o);
  auto st = p->WaitFor(std::chrono::milliseconds(120000));
  if (!st || !st->Success()) throw std::runtime_error("plotting with " + script + " failed");
  std::fprintf(stderr, "track: plots written to %s\n", dir.c_str());
}

int RunTrackCommand(const ScenarioArgs& args, const std::string& plot_dir, const std::string& plant_override,
                    const std::string& design_plant, bool model_oracle) {
  const World world = args.LoadWorld();
  const sim::Scenario& sc = world.scenario;
  const robot::PlantConfig plant =
      robot::LoadPlant(plant_override.empty() ? world.system.loop.plant : plant_override, args.config_dir);
  std::fprintf(stderr, "track: %s seed %lld, %.0f s simulated, plant %s\n", sc.name.c_str(),
               static_cast<long long>(sc.seed), sc.duration_s, plant.name.c_str());
  std::vector<TrackTrace> traces;
  std::optional<robot::PlantConfig> design;
  if (!design_plant.empty()) design = robot::LoadPlant(design_plant, args.config_dir);
  std::vector<TrackMethod> methods = TrackMethods(world, OwnMethods(world, args.config_dir), args.own_sets);
  if (model_oracle) {
    const std::vector<TrackMethod> oracles = ModelOracleMethods(methods);
    methods.insert(methods.end(), oracles.begin(), oracles.end());
  }
  const TrackReport r = RunTrackBench(world, plant, methods, plot_dir.empty() ? nullptr : &traces,
                                      design ? &*design : nullptr);
  std::FILE* out = args.json_path == "-" ? stderr : stdout;
  std::fprintf(out, "\nClosed-loop tracking, %s (seed %ld, plant %s): error = (tool - POI) - surgeon offset, mm\n",
               r.scenario.c_str(), r.seed, r.plant.c_str());
  int width = 24;
  for (const auto& row : r.rows) width = std::max(width, static_cast<int>(row.method.size()));
  std::fprintf(out, "%-*s %-5s | %7s %7s %7s %7s | %7s %7s %7s %7s | %s\n", width, "method", "paper", "MAE", "ISE", "peak",
               "RMS", "MAE*", "ISE*", "peak*", "RMS*", "(* the paper's figure)");
  for (const auto& row : r.rows) {
    const PaperFigures p = row.paper.value_or(PaperFigures{NAN, NAN, NAN, NAN});
    std::fprintf(out, "%-*s %-5s | %7.3f %7.3f %7.3f %7.3f | %s %s %s %s | %s\n", width, row.method.c_str(),
                 row.exact_reference ? "floor"
                 : row.model_oracle  ? (row.oracle_knows_breathing ? "bound" : "model")
                 : (row.paper_method ? "yes" : "ours"),
                 row.error.mae, row.error.ise,
                 row.error.peak, row.error.rms, Fig(p.mae_mm).c_str(), Fig(p.ise_mm2).c_str(), Fig(p.peak_mm).c_str(),
                 Fig(p.rms_mm).c_str(), row.paper_ref.c_str());
  }
  std::fprintf(out, "(%.2f s wall for %.0f s simulated)\n", r.elapsed_s, r.duration_s);
  if (!r.rows.empty() && r.rows.front().safety_monitor) {
    std::fprintf(out, "\nThe safety monitor's cardiac state machine on the detected waves: FEEDBACK_ONLY (prediction off: "
                      "the surgeon's offset from the POI's nearest approach in 2 s, held) while it is in F\n");
    std::fprintf(out, "%-*s | %8s %7s %8s | %9s %9s %9s | %9s %8s %9s\n", width, "method", "FO s", "entries", "first s",
                 "MAE TRK", "MAE FO", "peak FO", "past mm", "at s", "in FO");
    for (const auto& row : r.rows)
      std::fprintf(out, "%-*s | %8.1f %7ld %8.2f | %9.3f %9.3f %9.3f | %9.3f %8.2f %9.3f\n", width, row.method.c_str(),
                   row.feedback_only_s, row.feedback_only_entries, row.first_feedback_only_s, row.error_tracking.mae,
                   row.error_feedback_only.mae, row.error_feedback_only.peak, row.max_past_tissue_mm,
                   row.max_past_tissue_t_s, row.max_past_feedback_only_mm);
    std::fprintf(out, "(past mm: the furthest the tool came past the POI, tool - POI; above 0 is beyond the tissue surface)\n");
  }
  nlohmann::json j = {{"scenario", r.scenario}, {"seed", r.seed}, {"duration_s", r.duration_s},
                      {"plant", r.plant},       {"elapsed_s", r.elapsed_s}};
  j["rows"] = nlohmann::json::array();
  for (const auto& row : r.rows) {
    nlohmann::json jr = MetricsJson(row.error);
    jr["method"] = row.method;
    jr["paper_method"] = row.paper_method;
    jr["exact_reference"] = row.exact_reference;
    jr["model_oracle"] = row.model_oracle;
    if (row.model_oracle) jr["oracle_knows_breathing"] = row.oracle_knows_breathing;
    jr["input_rms"] = row.input_rms;
    jr["saturated_steps"] = row.saturated_steps;
    jr["max_past_tissue_mm"] = row.max_past_tissue_mm;
    jr["max_past_tissue_t_s"] = row.max_past_tissue_t_s;
    if (row.safety_monitor)
      jr["safety_monitor"] = {{"feedback_only_s", row.feedback_only_s},
                              {"feedback_only_entries", row.feedback_only_entries},
                              {"first_feedback_only_s", row.first_feedback_only_s},
                              {"max_past_tissue_feedback_only_mm", row.max_past_feedback_only_mm},
                              {"tracking", MetricsJson(row.error_tracking)},
                              {"feedback_only", MetricsJson(row.error_feedback_only)}};
    if (row.paper)
      jr["paper"] = {{"mae_mm", Num(row.paper->mae_mm)}, {"ise_mm2", Num(row.paper->ise_mm2)},
                     {"peak_mm", Num(row.paper->peak_mm)}, {"rms_mm", Num(row.paper->rms_mm)}, {"ref", row.paper_ref}};
    else
      jr["paper"] = nullptr;
    j["rows"].push_back(jr);
  }
  WriteJson(args.json_path, j);
  if (!plot_dir.empty()) WritePlots(plot_dir, r, traces);
  return 0;
}

int RunImageCommand(const ScenarioArgs& args, const std::string& tracker_file) {
  const sim::Scenario sc = args.Load();
  const imaging::TrackerConfig tc =
      tracker_file.empty() ? imaging::TrackerConfig{} : config::LoadFile<imaging::TrackerConfig>(tracker_file);
  std::fprintf(stderr, "image: %s seed %lld, %.0f s of %dx%d frames at %.0f Hz\n", sc.name.c_str(),
               static_cast<long long>(sc.seed), sc.duration_s, sc.image.width, sc.image.height, sc.sensor.rate_hz);
  const ImageReport r = RunImageBench(sc, tc);
  std::FILE* out = args.json_path == "-" ? stderr : stdout;
  std::fprintf(out, "\nPOI tracker on synthetic B-mode frames, %s (seed %ld): %d frames, %d in contact, %d invalid, %d re-acquisitions\n",
               r.scenario.c_str(), r.seed, r.frames, r.contact_frames, r.invalid_frames, r.reacquisitions);
  std::fprintf(out, "%-22s | %8s %8s %8s | %6s\n", "error vs truth, mm", "MAE", "p95", "max", "frames");
  auto row = [&](const char* name, const ErrorStats& e) {
    std::fprintf(out, "%-22s | %8.3f %8.3f %8.3f | %6zu\n", name, e.mae, e.p95, e.max, e.n);
  };
  row("POI, all", r.poi);
  row("POI, contact", r.poi_contact);
  row("POI, no contact", r.poi_free);
  row("tool tip, all", r.tip);
  row("tool tip, contact", r.tip_contact);
  row("tool tip, no contact", r.tip_free);
  std::fprintf(out, "processing per frame: median %.2f ms, p99 %.2f ms, max %.2f ms (one core)\n", r.ms_median, r.ms_p99,
               r.ms_max);
  WriteJson(args.json_path, {{"scenario", r.scenario},
                             {"seed", r.seed},
                             {"frames", r.frames},
                             {"contact_frames", r.contact_frames},
                             {"poi_mae_mm", r.poi.mae},
                             {"poi_p95_mm", r.poi.p95},
                             {"poi_contact_mae_mm", r.poi_contact.mae},
                             {"poi_no_contact_mae_mm", r.poi_free.mae},
                             {"tip_mae_mm", r.tip.mae},
                             {"tip_contact_mae_mm", r.tip_contact.mae},
                             {"tip_no_contact_mae_mm", r.tip_free.mae},
                             {"ms_median", r.ms_median},
                             {"ms_p99", r.ms_p99},
                             {"invalid_frames", r.invalid_frames}});
  return 0;
}

}  // namespace
}  // namespace beatsync::bench

int main(int argc, char** argv) {
  using namespace beatsync;
  CLI::App app{"beatsync-bench: the deterministic bench on simulated time"};
  app.require_subcommand(1);
  auto* scenario_cmd = app.add_subcommand("scenario", "scenario files");
  scenario_cmd->require_subcommand(1);
  auto* show = scenario_cmd->add_subcommand("show", "print the fully resolved scenario as YAML");
  bench::ScenarioArgs show_args, predict_args;
  show_args.Add(show, true);
  auto* predict = app.add_subcommand("predict", "open-loop prediction of every estimator vs truth");
  predict_args.Add(predict, false);
  predict->add_option("--json", predict_args.json_path, "Write the table as JSON to PATH (- for stdout)");
  predict_args.AddOwnSet(predict);
  bench::ScenarioArgs track_args;
  std::string plot_dir, plant_override, design_plant;
  bool model_oracle = false;
  auto* track = app.add_subcommand("track", "closed-loop tracking: the papers' tables and ours");
  track_args.Add(track, false);
  track->add_option("--json", track_args.json_path, "Write the table as JSON to PATH (- for stdout)");
  track_args.AddOwnSet(track);
  track->add_option("--plot", plot_dir, "Write a PNG per row (surgeon, tool-POI distance, error) into DIR");
  track->add_option("--plant", plant_override, "Plant file instead of the scenario's (config/plant/NAME.yaml or path)");
  track->add_option("--design-plant", design_plant, "Plant file the controllers design on (e.g. written by beatsync-sysid)");
  track->add_flag("--model-oracle", model_oracle,
                  "Also run each of our rows with the model oracle's estimate: it knows the simulated heart's model, "
                  "every R wave and the breathing, and infers only each beat's amplitude and shape (a causal bound); "
                  "and with the oracle that estimates the breathing too");
  bench::ScenarioArgs image_args;
  std::string tracker_file;
  auto* image = app.add_subcommand("image", "the ultrasound POI tracker on synthetic frames vs their truth");
  image_args.Add(image, false);
  image->add_option("--json", image_args.json_path, "Write the results as JSON to PATH (- for stdout)");
  image->add_option("--tracker", tracker_file, "Tracker parameters (YAML, as config/components/imaging.yaml's tracker)");
  bench::LiveLatencyArgs live_args;
  auto* live = app.add_subcommand("live-latency",
                                  "the DDS pipeline live on this host: hops vs Fast DDS ping-pong, CPU per node, the 2 kHz loop");
  live->add_option("--duration", live_args.duration_s, "chain run, s")->check(CLI::PositiveNumber)->capture_default_str();
  live->add_option("--loop-duration", live_args.loop_duration_s, "2 kHz loop run, s (0: skip)")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  live->add_option("--output-dir", live_args.output_dir, "recordings and summaries")->capture_default_str();
  live->add_option("--json", live_args.json_path, "Write the results as JSON to PATH");
  return RunProgram("beatsync-bench", app, [&] {
    app.parse(argc, argv);
    if (live->parsed()) {
      Shutdown::Install();
      return bench::RunLiveLatency(live_args);
    }
    if (show->parsed()) {
      std::cout << config::ToYaml(show_args.Load());
      return 0;
    }
    if (predict->parsed()) return bench::RunPredict(predict_args);
    if (track->parsed()) return bench::RunTrackCommand(track_args, plot_dir, plant_override, design_plant, model_oracle);
    if (image->parsed()) return bench::RunImageCommand(image_args, tracker_file);
    return 2;
  });
}
