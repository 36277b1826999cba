// Summary statistics used by every report: percentiles, mean, RMS.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace beatsync {

struct Summary {
  std::size_t count = 0;
  double mean = 0;
  double stddev = 0;
  double min = 0;
  double max = 0;
  double p50 = 0;
  double p95 = 0;
  double p99 = 0;
};

// Linear-interpolated percentile (q in [0, 1]) of unsorted values; 0 for an empty set.
double Percentile(std::vector<double> values, double q);

// The element at size / 2 once sorted: the median of an odd count, the upper of the two middle
// values of an even one (a value of the set, as the running RR medians want); 0 for an empty set.
double UpperMedian(std::vector<double> values);

Summary Summarize(const std::vector<double>& values);

// Tracking-error metrics as the papers define them (paper 000 sec. V, paper 001 sec. IV).
struct ErrorMetrics {
  std::size_t count = 0;
  double mae = 0;   // mean |e|
  double ise = 0;   // mean e^2 ("integral squared error" as the papers compute it)
  double peak = 0;  // max |e|
  double rms = 0;   // sqrt(mean e^2)
};

ErrorMetrics ComputeErrorMetrics(const std::vector<double>& errors);

}  // namespace beatsync
