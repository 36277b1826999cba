#include "beatsync/system/method.hpp"

#include <cmath>

namespace beatsync::system {

void MethodConfig::Describe(config::Schema<MethodConfig>& s) {
  s.Field("label", &MethodConfig::label, "name in tables and logs", config::NotEmpty());
  s.Field("description", &MethodConfig::description, "what the method is, and its sources");
  s.Group("estimator", &MethodConfig::estimator, "motion estimator");
  s.Group("law", &MethodConfig::law, "tracking law");
  s.Field("smith_upsampler_frames", &MethodConfig::smith_upsampler_frames,
          "Smith predictors: D^- lags by the sensor delay plus this many sensor periods", config::InRange(0.0, 100.0));
  s.Field("score_lead_is_sensor_delay", &MethodConfig::score_lead_is_sensor_delay,
          "the template's score lead is the system's sensor delay (false: estimator.beat_template.score_lead_s)");
}

MethodConfig LoadMethod(const std::string& name_or_file, const std::string& config_dir,
                        const std::vector<std::string>& overrides, const std::string& option) {
  const std::string path = config::ResolveNamedFile(name_or_file, config_dir, "methods", "method");
  MethodConfig m = config::LoadFile<MethodConfig>(path);
  for (const auto& o : overrides) config::ApplyOverride(m, o, option);
  return m;
}

motion::EstimatorConfig EstimatorFor(const MethodConfig& method, const SensorTiming& sensor) {
  motion::EstimatorConfig e = method.estimator;
  e.pipeline.sensor_delay_s = sensor.delay_s;
  e.pipeline.sensor_period_s = 1.0 / sensor.rate_hz;
  if (method.score_lead_is_sensor_delay) e.beat_template.score_lead_s = sensor.delay_s;
  return e;
}

control::TrackingLawConfig LawFor(const MethodConfig& method, const SystemConfig& system) {
  control::TrackingLawConfig c = method.law;
  const double dt = 1.0 / system.loop.control_rate_hz;
  const double lag = system.sensor.delay_s + method.smith_upsampler_frames / system.sensor.rate_hz;
  c.smith_delay_steps = static_cast<int>(std::lround(lag / dt));
  return c;
}

int PredictionSteps(const control::TrackingLawConfig& law, int publication_periods) {
  return control::ReferenceSteps(law) + publication_periods;
}

}  // namespace beatsync::system
