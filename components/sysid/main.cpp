// beatsync-sysid: identification of the voice-coil plant's J and B.
//   fit --input FILE          output-error fit (Ceres) beside the equation-error least squares
//   discretize --J --B --Ts   the discrete transfer function (Tustin or ZOH)
//   simulate --out FILE       a simulated identification experiment (CSV)
#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <iostream>

#include "beatsync/common/json_output.hpp"
#include "beatsync/common/config.hpp"
#include "beatsync/common/node.hpp"
#include "beatsync/robot/excitation.hpp"
#include "beatsync/robot/plant.hpp"
#include "beatsync/sysid/fit.hpp"

namespace beatsync::sysid {
namespace {

std::string Coefficients(const std::vector<double>& c) {
  std::string s;
  for (std::size_t i = 0; i < c.size(); ++i) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%s%.5g", i ? ", " : "", c[i]);
    s += buf;
  }
  return s;
}

void WritePlant(const std::string& path, robot::PlantConfig plant, const robot::VoiceCoilParams& p, double ts,
                robot::Discretization method, const std::string& origin) {
  plant.voice_coil = p;
  plant.design_ts_s = ts;
  plant.design_method = method;
  const auto d = robot::Discretize(plant, ts, method);
  plant.design_num = d.num;
  plant.design_den = d.den;
  config::Validate(plant, path);
  std::ofstream out(path);
  if (!out) throw InputError("cannot write the plant file '" + path + "'");
  out << "# Written by beatsync-sysid fit from " << origin << ".\n" << config::ToYaml(plant);
}

}  // namespace
}  // namespace beatsync::sysid

int main(int argc, char** argv) {
  using namespace beatsync;
  CLI::App app{"beatsync-sysid: identify the voice-coil plant's J and B (paper 000 eq. 24)"};
  app.require_subcommand(1);
  std::string config_dir = DefaultConfigDir();
  app.add_option("--config-dir", config_dir, "Root of config/")->capture_default_str();

  auto* fit = app.add_subcommand("fit", "fit J and B to a record (CSV time_s,current_A,position_m or a recording)");
  std::string input, plant_name = "voice-coil", free_list = "J,B", loss = "none", json_path, write_plant,
                     method_name = "tustin";
  double loss_scale = 1e-4, holdout = 0.2, ts = 0.01;
  bool verbose = false;
  fit->add_option("--input", input, "Record: .csv or a recorder .db")->required();
  fit->add_option("--plant", plant_name, "Plant file giving L, R, Kt and the starting J, B")->capture_default_str();
  fit->add_option("--free", free_list, "Parameters to fit, of J,B,L,R,Kt")->capture_default_str();
  fit->add_option("--loss", loss, "Robust loss")->check(CLI::IsMember({"none", "huber", "cauchy"}))->capture_default_str();
  fit->add_option("--loss-scale", loss_scale, "Robust loss scale, m")->check(CLI::PositiveNumber);
  fit->add_option("--holdout", holdout, "Fraction held out at the end for NRMSE/VAF")->check(CLI::Range(0.0, 0.8));
  fit->add_option("--json", json_path, "Write the result as JSON (- for stdout)");
  fit->add_option("--write-plant", write_plant, "Write a plant file with the fitted J, B and the discretisation");
  fit->add_option("--Ts", ts, "Sampling time of the written discretisation, s")->check(CLI::PositiveNumber);
  fit->add_option("--method", method_name, "Discretisation")->check(CLI::IsMember({"tustin", "zoh"}));
  fit->add_flag("--verbose", verbose, "Print Ceres's full report");

  auto* disc = app.add_subcommand("discretize", "print the discrete transfer function of eq. 24");
  robot::VoiceCoilParams vc;
  double dts = 0.01;
  std::string dmethod = "tustin", djson;
  disc->add_option("--J", vc.J, "J")->required();
  disc->add_option("--B", vc.B, "B")->required();
  disc->add_option("--L", vc.L, "L, H")->capture_default_str();
  disc->add_option("--R", vc.R, "R, ohm")->capture_default_str();
  disc->add_option("--Kt", vc.Kt, "Kt")->capture_default_str();
  disc->add_option("--Ts", dts, "sampling time, s")->check(CLI::PositiveNumber)->capture_default_str();
  disc->add_option("--method", dmethod, "tustin or zoh")->check(CLI::IsMember({"tustin", "zoh"}))->capture_default_str();
  disc->add_option("--json", djson, "Write the coefficients as JSON (- for stdout)");

  auto* sim = app.add_subcommand("simulate", "write a simulated identification experiment (CSV)");
  robot::VoiceCoilParams sv;
  robot::ExcitationConfig exc;
  std::string out_path, kind = "multisine", sim_plant = "voice-coil";
  double rate = 1000, noise_pct = 1.0, tick_late_mean_us = 0.0;
  std::uint64_t seed = 1;
  sim->add_option("--out", out_path, "CSV to write")->required();
  sim->add_option("--plant", sim_plant, "Plant file for L, R, Kt, limits and delay")->capture_default_str();
  sim->add_option("--J", sv.J, "true J")->capture_default_str();
  sim->add_option("--B", sv.B, "true B")->capture_default_str();
  sim->add_option("--duration", exc.duration_s, "s")->capture_default_str();
  sim->add_option("--rate", rate, "sample rate, Hz")->capture_default_str();
  sim->add_option("--noise-pct", noise_pct, "position noise sd, % of the position RMS")->capture_default_str();
  sim->add_option("--kind", kind, "excitation")->check(CLI::IsMember({"chirp", "multisine", "prbs"}))->capture_default_str();
  sim->add_option("--amplitude", exc.amplitude_a, "excitation peak, A")->capture_default_str();
  sim->add_option("--seed", seed, "noise and PRBS seed")->capture_default_str();
  sim->add_option("--tick-late-us", tick_late_mean_us,
                  "mean lateness of the robot's ticks, us (exponential; 0: exact ticks)")
      ->check(CLI::Range(0.0, 1e6))
      ->capture_default_str();

  return RunProgram("beatsync-sysid", app, [&] {
    app.parse(argc, argv);
    if (fit->parsed()) {
      const robot::PlantConfig plant = robot::LoadPlant(plant_name, config_dir);
      sysid::FitOptions o;
      o.free_J = o.free_B = false;
      std::stringstream ss(free_list);
      std::string item;
      while (std::getline(ss, item, ',')) {
        if (item == "J") o.free_J = true;
        else if (item == "B") o.free_B = true;
        else if (item == "L") o.free_L = true;
        else if (item == "R") o.free_R = true;
        else if (item == "Kt") o.free_Kt = true;
        else throw InputError("--free: unknown parameter '" + item + "' (of J, B, L, R, Kt)");
      }
      o.loss = loss == "huber" ? sysid::Loss::kHuber : loss == "cauchy" ? sysid::Loss::kCauchy : sysid::Loss::kNone;
      o.loss_scale_m = loss_scale;
      o.holdout_fraction = holdout;
      o.verbose = verbose;
      std::fprintf(stderr, "sysid: reading %s\n", input.c_str());
      const sysid::Record r = sysid::LoadRecord(input);
      sysid::Validate(r);
      std::fprintf(stderr, "sysid: %zu samples over %.1f s; equation-error least squares ...\n", r.size(),
                   r.t_s.back() - r.t_s.front());
      const auto ls = sysid::FitEquationError(r, plant.voice_coil, o);
      robot::VoiceCoilParams start = plant.voice_coil;
      // Start from the least-squares estimate when it is a plant at all (J and B of one sign):
      // the data, not the plant file, decide the sign convention.
      if ((ls.J > 0) == (ls.B > 0) && ls.J != 0 && std::isfinite(ls.J) && std::isfinite(ls.B)) {
        start.J = ls.J;
        start.B = ls.B;
      }
      std::fprintf(stderr, "sysid: output error with Ceres from J %.4g, B %.4g ...\n", start.J, start.B);
      const auto res = sysid::FitOutputError(r, start, o);
      // With --json -, stdout holds the JSON alone; the text report goes to stderr.
      std::FILE* text = json_path == "-" ? stderr : stdout;
      std::fprintf(text, "output error:   J = %.6g (sd %.2g)   B = %.6g (sd %.2g)\n", res.params.J, res.J_sd, res.params.B,
                  res.B_sd);
      std::fprintf(text, "                held-out fit: NRMSE %.3f %%, VAF %.3f %%; residual RMS %.3g m; %d iterations, %.3f s\n",
                  res.nrmse_pct, res.vaf_pct, res.rms_residual_m, res.iterations, res.solve_time_s);
      std::fprintf(text, "equation error: J = %.6g   B = %.6g   (least squares, the paper's method)\n", ls.J, ls.B);
      if (verbose) std::fprintf(stderr, "%s\n", res.report.c_str());
      if (!write_plant.empty()) {
        sysid::WritePlant(write_plant, plant, res.params, ts,
                          method_name == "zoh" ? robot::Discretization::kZoh : robot::Discretization::kTustin, input);
        std::fprintf(stderr, "sysid: wrote %s\n", write_plant.c_str());
      }
      beatsync::WriteJson(json_path, {{"J", res.params.J},
                                   {"B", res.params.B},
                                   {"J_sd", res.J_sd},
                                   {"B_sd", res.B_sd},
                                   {"nrmse_pct", res.nrmse_pct},
                                   {"vaf_pct", res.vaf_pct},
                                   {"samples", r.size()},
                                   {"solve_time_s", res.solve_time_s},
                                   {"ls", {{"J", ls.J}, {"B", ls.B}}}});
      return 0;
    }
    if (disc->parsed()) {
      config::Validate(vc, "--J/--B");
      robot::PlantConfig p;
      p.voice_coil = vc;
      const auto d = robot::Discretize(p, dts, dmethod == "zoh" ? robot::Discretization::kZoh : robot::Discretization::kTustin);
      std::FILE* text = djson == "-" ? stderr : stdout;
      std::fprintf(text, "theta/I at Ts = %g s (%s), in z^-1:\n", dts, dmethod.c_str());
      std::fprintf(text, "numerator:   %s\n", sysid::Coefficients(d.num).c_str());
      std::fprintf(text, "denominator: %s\n", sysid::Coefficients(d.den).c_str());
      beatsync::WriteJson(djson, {{"Ts", dts}, {"method", dmethod}, {"num", d.num}, {"den", d.den}});
      return 0;
    }
    robot::PlantConfig plant = robot::LoadPlant(sim_plant, config_dir);
    plant.voice_coil.J = sv.J;
    plant.voice_coil.B = sv.B;
    config::Validate(plant, "--J/--B");
    exc.kind = kind == "chirp" ? robot::ExcitationKind::kChirp : kind == "prbs" ? robot::ExcitationKind::kPrbs
                                                                                : robot::ExcitationKind::kMultisine;
    exc.seed = static_cast<std::int64_t>(seed);
    config::Validate(exc, "excitation");
    const auto r = sysid::SimulateExperiment(plant, exc, rate, noise_pct, seed, 1e-6 * tick_late_mean_us);
    sysid::WriteCsv(r, out_path);
    std::fprintf(stderr, "sysid: wrote %zu samples to %s\n", r.size(), out_path.c_str());
    return 0;
  });
}
