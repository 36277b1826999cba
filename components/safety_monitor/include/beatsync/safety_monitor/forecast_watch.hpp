// Whether the heart still moves as forecast (no DDS, explicit time).
//
// The controllers track the predicted POI. The ECG tells the cardiac state machine of an
// irregular beat only once the detector has decided its QRS, and for a wide ventricular beat
// that comes about 0.4 s after the R wave (MIT-BIH 203 in
// deploy/drills/benchmark/mitdb203-ventricular-runs.yaml), later than the motion the beat
// starts (150-200 ms after it, paper 002 sec. II-C). The delayed POI measurement shows such a
// beat first: each valid us/poi is compared with the forecast the loop was following when the
// measurement was acquired (the newest motion/predicted made by then, read at that time). An
// error above max_error_m says the forecast has lost the beat. The monitor then stops the
// prediction (FEEDBACK_ONLY) until the forecast has been right again, every error at most
// recover_error_m, for recover_s.
//
// It judges only while armed (the loop tracks with the prediction): a forecast nobody follows
// (a retraction, the predictor warming up) costs nothing when it errs.
#pragma once

#include <deque>
#include <optional>
#include <string>

#include "beatsync/common/config.hpp"
#include "beatsync/controller/prediction.hpp"

namespace beatsync::safety {

struct ForecastWatchConfig {
  // |measured POI - its forecast| above this: the motion broke from the forecast, m (0: off).
  // Below it in every sinus-rhythm drill (at most 2.7 mm, after a robot's writes were held for
  // 1 s); above it in the ventricular runs of MIT-BIH 203 (docs/results.md).
  double max_error_m = 0.003;
  double recover_error_m = 0.0015;  // ... the forecast is right again: every error at most this,
  double recover_s = 2.0;           // ... for this long, s
  // A measurement acquired longer after the newest forecast made by then is not judged (the
  // predictor was silent: the stream watch answers for that), s.
  double max_forecast_age_s = 0.05;
  double history_s = 1.0;  // forecasts kept, s (longer than the measurement's delay)
  static void Describe(config::Schema<ForecastWatchConfig>& s);
};

class ForecastWatch {
 public:
  explicit ForecastWatch(const ForecastWatchConfig& config = {}) : config_(config) {}

  // A valid forecast: the POI at t0_s + j dt (horizon), made at t0_s (s, the monitor's clock).
  void OnForecast(double t0_s, const control::PredictionHorizon& horizon);
  // A valid POI measurement acquired at acquired_s, received at now_s.
  void OnMeasurement(double acquired_s, double poi_m, double now_s);
  // The newest forecast's POI at t_s, within its horizon (the tool-tissue check's prediction);
  // nullopt before any forecast or past the newest one's horizon.
  std::optional<double> NewestAt(double t_s) const;
  bool has_forecast() const { return !forecasts_.empty(); }
  // Whether the loop follows the forecast now (TRACKING).
  void SetArmed(bool armed) { armed_ = armed; }

  // The motion broke from its forecast and the forecast has not been right again since.
  bool broken() const { return broken_; }
  const std::string& reason() const { return reason_; }  // why (empty while not broken)
  double broken_since_s() const { return broken_since_s_; }
  long breaks() const { return breaks_; }
  // The error of the last measurement judged (measured - forecast), m; nullopt before any.
  std::optional<double> last_error_m() const { return last_error_m_; }
  const ForecastWatchConfig& config() const { return config_; }

 private:
  struct Forecast {
    double t0_s;
    control::PredictionHorizon horizon;
  };
  // The forecast the loop followed at t_s, if one made at most max_forecast_age_s before covers it.
  std::optional<double> ForecastAt(double t_s) const;

  ForecastWatchConfig config_;
  std::deque<Forecast> forecasts_;  // increasing t0_s
  bool armed_ = false;
  bool broken_ = false;
  std::string reason_;
  double broken_since_s_ = -1;
  double right_since_s_ = -1;  // acquisition of the first of the errors in a row within recover_error_m (-1: none)
  long breaks_ = 0;
  std::optional<double> last_error_m_;
};

}  // namespace beatsync::safety
