#include "beatsync/controller/prediction.hpp"

namespace beatsync::control {

double PredictionHorizon::At(double offset_s) const {
  const double x = offset_s / dt_s;
  const auto n = static_cast<double>(values.size());
  if (x <= 0) return values.front();
  if (x >= n - 1) {
    if (values.size() < 2) return values.back();
    return values.back() + (x - (n - 1)) * (values.back() - values[values.size() - 2]);
  }
  const auto i = static_cast<std::size_t>(x);
  const double f = x - static_cast<double>(i);
  return values[i] + f * (values[i + 1] - values[i]);
}

std::optional<double> PredictionHorizon::AtWithin(double offset_s) const {
  if (values.empty() || offset_s > dt_s * static_cast<double>(values.size() - 1) + 1e-9) return std::nullopt;
  return At(offset_s);
}

}  // namespace beatsync::control
