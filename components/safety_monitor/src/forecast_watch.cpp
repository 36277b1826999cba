#include "beatsync/safety_monitor/forecast_watch.hpp"

#include <cmath>
#include <cstdio>

namespace beatsync::safety {

void ForecastWatchConfig::Describe(config::Schema<ForecastWatchConfig>& s) {
  s.Field("max_error_m", &ForecastWatchConfig::max_error_m,
          "|measured POI - the forecast for its acquisition| above this while tracking stops the prediction, m (0: off)",
          config::InRange(0.0, 0.1));
  s.Field("recover_error_m", &ForecastWatchConfig::recover_error_m,
          "the forecast is right again once every error is at most this ...", config::InRange(0.0, 0.1));
  s.Field("recover_s", &ForecastWatchConfig::recover_s, "... for this long, s", config::InRange(0.0, 600.0));
  s.Field("max_forecast_age_s", &ForecastWatchConfig::max_forecast_age_s,
          "a measurement acquired longer after the newest forecast is not judged, s", config::InRange(0.001, 1.0));
  s.Field("history_s", &ForecastWatchConfig::history_s, "forecasts kept, s", config::InRange(0.01, 60.0));
  s.Check("recover_error_m", [](const ForecastWatchConfig& c) -> std::string {
    return c.max_error_m > 0 && c.recover_error_m > c.max_error_m ? "must not exceed max_error_m" : "";
  });
  s.Check("history_s", [](const ForecastWatchConfig& c) -> std::string {
    return c.history_s < c.max_forecast_age_s ? "must be at least max_forecast_age_s" : "";
  });
}

void ForecastWatch::OnForecast(double t0_s, const control::PredictionHorizon& horizon) {
  if (horizon.values.empty() || !(horizon.dt_s > 0)) return;
  // A forecast stamped before the newest (a restarted predictor's clock) replaces the newer ones.
  while (!forecasts_.empty() && forecasts_.back().t0_s >= t0_s) forecasts_.pop_back();
  forecasts_.push_back({t0_s, horizon});
  while (forecasts_.size() > 1 && forecasts_.front().t0_s < t0_s - config_.history_s) forecasts_.pop_front();
}

std::optional<double> ForecastWatch::ForecastAt(double t_s) const {
  for (auto it = forecasts_.rbegin(); it != forecasts_.rend(); ++it) {
    if (it->t0_s > t_s) continue;
    const double offset = t_s - it->t0_s;
    if (offset > config_.max_forecast_age_s) return std::nullopt;
    return it->horizon.AtWithin(offset);
  }
  return std::nullopt;
}

std::optional<double> ForecastWatch::NewestAt(double t_s) const {
  if (forecasts_.empty()) return std::nullopt;
  return forecasts_.back().horizon.AtWithin(t_s - forecasts_.back().t0_s);
}

void ForecastWatch::OnMeasurement(double acquired_s, double poi_m, double now_s) {
  if (config_.max_error_m <= 0 || !std::isfinite(poi_m)) return;
  const std::optional<double> forecast = ForecastAt(acquired_s);
  if (!forecast) return;
  const double error = poi_m - *forecast;
  last_error_m_ = error;
  if (!broken_) {
    if (armed_ && std::abs(error) > config_.max_error_m) {
      broken_ = true;
      ++breaks_;
      broken_since_s_ = now_s;
      right_since_s_ = -1;
      char why[200];
      std::snprintf(why, sizeof why, "us/poi acquired at t = %.3f s %.2f mm %s its forecast (limit %.2f mm)",
                    acquired_s, std::abs(error) * 1e3, error > 0 ? "above" : "below", config_.max_error_m * 1e3);
      reason_ = why;
    }
    return;
  }
  if (std::abs(error) > config_.recover_error_m) {
    right_since_s_ = -1;
  } else if (right_since_s_ < 0) {
    right_since_s_ = acquired_s;
  } else if (acquired_s - right_since_s_ >= config_.recover_s) {
    broken_ = false;
    reason_.clear();
  }
}

}  // namespace beatsync::safety
