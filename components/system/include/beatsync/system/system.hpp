// The system a site runs, apart from any simulated world: the control loop (plant file, control
// rate, horizon, when tracking is judged from), the nominal timing of the POI sensor that the
// estimators and the Smith predictors assume, and the method it runs by default. Loaded from
// config/system/NAME.yaml or any file of that shape. The live nodes read this (and their own
// component file) and nothing of a scenario; a scenario names the system it runs under.
#pragma once

#include <string>
#include <vector>

#include "beatsync/common/config.hpp"

namespace beatsync::system {

struct LoopConfig {
  double control_rate_hz = 100.0;     // control rate, Hz: the robot's state rate and the controllers' cycle
  std::string plant = "voice-coil";   // plant file (config/plant/NAME.yaml or a path): the drive the loop commands
  int horizon_steps = 5;              // horizon the motion prediction is judged at, control periods
  double tracking_start_s = 5.0;      // tracking is judged from here (after warm-up and approach), s
  static void Describe(config::Schema<LoopConfig>& s);
};

// What the site knows of its POI sensor (scanner and image processing, or sonomicrometer):
// nominal values, measured when the site was set up. Each sample's own stamps give its real delay.
struct SensorTiming {
  double rate_hz = 34.0;              // frame / sample rate, Hz
  double delay_s = 0.111;             // acquisition + processing delay, frame time to availability, s
  static void Describe(config::Schema<SensorTiming>& s);
};

struct SystemConfig {
  std::string name = "custom";
  std::string description;
  LoopConfig loop;
  SensorTiming sensor;
  std::string method = "lq-mpc-ecg-template";  // method file (config/methods/NAME.yaml or a path) run by default
  static void Describe(config::Schema<SystemConfig>& s);
};

// Resolves NAME (config/system/NAME.yaml under config_dir) or a path to a YAML file, then
// applies each "path=value" override (errors name `option`). Throws config::ConfigError.
SystemConfig LoadSystem(const std::string& name_or_file, const std::string& config_dir,
                        const std::vector<std::string>& overrides = {}, const std::string& option = "--system-set");

}  // namespace beatsync::system
