// A method: the motion estimator and the tracking law that run together, one YAML file each
// (config/methods/NAME.yaml). The live predictor and controllers run the method the system
// names (or --method); the bench's own rows run the same files. What a method takes from the
// system it runs in (the sensor's nominal timing, the control period) is filled in by
// EstimatorFor and LawFor, never copied into the file.
#pragma once

#include <string>
#include <vector>

#include "beatsync/common/config.hpp"
#include "beatsync/controller/tracking_law.hpp"
#include "beatsync/motion_predictor/factory.hpp"
#include "beatsync/system/system.hpp"

namespace beatsync::system {

struct MethodConfig {
  std::string label = "method";               // the name it goes by in tables and logs, e.g. "LQ-MPC, ECG-template"
  std::string description;
  motion::EstimatorConfig estimator;          // upsampling and prediction of the POI motion
  control::TrackingLawConfig law;             // the tracking law (input limits are the plant file's)
  // Smith predictors: D^- lags by the sensor's delay plus this many sensor periods (the cubic
  // upsampler's two frames).
  double smith_upsampler_frames = 2.0;
  // The ECG template's fits compete on forecasts as far ahead as the sensor's delay.
  bool score_lead_is_sensor_delay = true;
  static void Describe(config::Schema<MethodConfig>& s);
};

// Resolves NAME (config/methods/NAME.yaml under config_dir) or a path, then applies each
// "path=value" override (errors name `option`). Throws config::ConfigError.
MethodConfig LoadMethod(const std::string& name_or_file, const std::string& config_dir,
                        const std::vector<std::string>& overrides = {}, const std::string& option = "--method-set");

// The estimator as it runs in `system`: the pipeline's nominal sensor delay and period are the
// system's, and (score_lead_is_sensor_delay) the template's score lead is the sensor's delay.
motion::EstimatorConfig EstimatorFor(const MethodConfig& method, const SensorTiming& sensor);

// The law as it runs in `system`: the Smith predictors' delay of D^- in control periods.
control::TrackingLawConfig LawFor(const MethodConfig& method, const SystemConfig& system);

// How many control periods past now the predictor must publish for the law: what the law reads
// ahead (control::ReferenceSteps) plus `publication_periods` (the controller uses the newest
// prediction, which may be that many periods old).
int PredictionSteps(const control::TrackingLawConfig& law, int publication_periods);

}  // namespace beatsync::system
