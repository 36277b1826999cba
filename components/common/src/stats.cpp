#include "beatsync/common/stats.hpp"

#include <algorithm>
#include <cmath>

namespace beatsync {

namespace {
double PercentileOfSorted(const std::vector<double>& sorted, double q) {
  q = std::clamp(q, 0.0, 1.0);
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (sorted[hi] - sorted[lo]) * (pos - static_cast<double>(lo));
}
}  // namespace

double Percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  return PercentileOfSorted(values, q);
}

double UpperMedian(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

Summary Summarize(const std::vector<double>& values) {
  Summary s;
  s.count = values.size();
  if (values.empty()) return s;
  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  double sum = 0;
  for (double v : values) sum += v;
  s.mean = sum / static_cast<double>(values.size());
  double var = 0;
  for (double v : values) var += (v - s.mean) * (v - s.mean);
  s.stddev = values.size() > 1 ? std::sqrt(var / static_cast<double>(values.size() - 1)) : 0.0;
  s.min = sorted.front();
  s.max = sorted.back();
  s.p50 = PercentileOfSorted(sorted, 0.50);
  s.p95 = PercentileOfSorted(sorted, 0.95);
  s.p99 = PercentileOfSorted(sorted, 0.99);
  return s;
}

ErrorMetrics ComputeErrorMetrics(const std::vector<double>& errors) {
  ErrorMetrics m;
  m.count = errors.size();
  if (errors.empty()) return m;
  double abs_sum = 0, sq_sum = 0;
  for (double e : errors) {
    abs_sum += std::fabs(e);
    sq_sum += e * e;
    m.peak = std::max(m.peak, std::fabs(e));
  }
  const double n = static_cast<double>(errors.size());
  m.mae = abs_sum / n;
  m.ise = sq_sum / n;
  m.rms = std::sqrt(m.ise);
  return m;
}

}  // namespace beatsync
