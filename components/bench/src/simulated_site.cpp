#include "beatsync/bench/simulated_site.hpp"

#include <filesystem>
#include <fstream>

#include "beatsync/common/error.hpp"
#include "beatsync/simulator/heart.hpp"
#include "beatsync/simulator/ultrasound.hpp"
#include "beatsync/system/system.hpp"

namespace beatsync::bench {

namespace {
void WriteFile(const std::string& path, const std::string& header, const std::string& yaml) {
  std::ofstream out(path);
  if (!out) throw InputError("cannot write '" + path + "'");
  out << header << yaml;
  if (!out) throw InputError("cannot write '" + path + "'");
}
}  // namespace

std::map<std::string, std::string> SimulatedSiteVars(const sim::Scenario& sc, const std::string& config_dir,
                                                     const std::string& method, const std::string& dir) {
  namespace fs = std::filesystem;
  const system::SystemConfig sys = system::LoadSystem(sc.system, config_dir);
  fs::create_directories(dir);
  const std::string surgeon = fs::absolute(dir + "/surgeon.yaml").string();
  const std::string calibration = fs::absolute(dir + "/scanner-calibration.yaml").string();
  WriteFile(surgeon, "# The scripted surgeon of scenario " + sc.name + " (beatsync-haptic-master script_file).\n",
            config::ToYaml(sc.surgeon));
  WriteFile(calibration, "# The simulated scanner's calibration in scenario " + sc.name + " (beatsync-imaging calibration_file).\n",
            config::ToYaml(sim::ScannerCalibrationOf(sc)));
  const sim::HeartSimulator heart(sc);
  return {{"SCENARIO", sc.name},
          {"SEED", std::to_string(sc.seed)},
          {"SYSTEM", sc.system},
          {"METHOD", method.empty() ? sys.method : method},
          {"TOOL_START_M", config::FormatDouble(1e-3 * sim::ToolStartMm(heart, sc))},
          {"SURGEON_SCRIPT", surgeon},
          {"SCANNER_CALIBRATION", calibration}};
}

TrackTrace RunTrackLikeTheLiveRun(const sim::Scenario& scenario, const std::string& config_dir, const std::string& method_file) {
  const World world = LoadWorld(scenario, config_dir);
  const auto plant = robot::LoadPlant(world.system.loop.plant, config_dir);
  const auto method = OwnTrackMethod(world, system::LoadMethod(method_file, config_dir));
  TrackTrace trace;
  RunTrack(world, plant, method, &trace);
  return trace;
}

}  // namespace beatsync::bench
