#include "beatsync/system/system.hpp"

namespace beatsync::system {

using config::InRange;
using config::NonNegative;

void LoopConfig::Describe(config::Schema<LoopConfig>& s) {
  s.Field("plant", &LoopConfig::plant, "plant file (config/plant/NAME.yaml or a path)", config::NotEmpty());
  s.Field("control_rate_hz", &LoopConfig::control_rate_hz, "control rate, Hz", InRange(10.0, 10000.0));
  s.Field("horizon_steps", &LoopConfig::horizon_steps, "horizon the prediction is judged at, control periods",
          config::IntInRange(0, 10000));
  s.Field("tracking_start_s", &LoopConfig::tracking_start_s, "tracking is judged from here, s", NonNegative());
}

void SensorTiming::Describe(config::Schema<SensorTiming>& s) {
  s.Field("rate_hz", &SensorTiming::rate_hz, "POI sensor frame rate, Hz", InRange(0.1, 10000.0));
  s.Field("delay_s", &SensorTiming::delay_s, "POI sensor delay, frame time to availability, s", InRange(0.0, 5.0));
}

void SystemConfig::Describe(config::Schema<SystemConfig>& s) {
  s.Field("name", &SystemConfig::name, "system name", config::NotEmpty());
  s.Field("description", &SystemConfig::description, "what this system is");
  s.Group("loop", &SystemConfig::loop, "control loop");
  s.Group("sensor", &SystemConfig::sensor, "nominal POI sensor timing");
  s.Field("method", &SystemConfig::method, "method file run by default (config/methods/NAME.yaml or a path)",
          config::NotEmpty());
}

SystemConfig LoadSystem(const std::string& name_or_file, const std::string& config_dir,
                        const std::vector<std::string>& overrides, const std::string& option) {
  const std::string path = config::ResolveNamedFile(name_or_file, config_dir, "system", "system");
  SystemConfig s = config::LoadFile<SystemConfig>(path);
  for (const auto& o : overrides) config::ApplyOverride(s, o, option);
  return s;
}

}  // namespace beatsync::system
