#include "beatsync/common/stats.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace beatsync {
namespace {

TEST(Stats, UpperMedianIsTheMiddleValueOrTheUpperOfTheTwo) {
  EXPECT_DOUBLE_EQ(UpperMedian({}), 0.0);
  EXPECT_DOUBLE_EQ(UpperMedian({3.0, 1.0, 2.0}), 2.0);
  EXPECT_DOUBLE_EQ(UpperMedian({4.0, 1.0, 3.0, 2.0}), 3.0);
  EXPECT_DOUBLE_EQ(UpperMedian({0.8, 0.8, 0.5, 0.8, 1.1}), 0.8);
}

TEST(Stats, PercentileInterpolatesLinearly) {
  std::vector<double> v = {4, 1, 3, 2};  // sorted 1 2 3 4
  EXPECT_DOUBLE_EQ(Percentile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(Percentile(v, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(Percentile(v, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(Percentile({}, 0.5), 0.0);
}

TEST(Stats, SummaryOfKnownSet) {
  Summary s = Summarize({1, 2, 3, 4, 5});
  EXPECT_EQ(s.count, 5u);
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  EXPECT_DOUBLE_EQ(s.p50, 3.0);
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 5.0);
  EXPECT_NEAR(s.stddev, std::sqrt(2.5), 1e-12);
}

TEST(Stats, ErrorMetricsAsThePapersDefineThem) {
  // e = {1, -2, 3}: MAE 2, ISE (mean square) 14/3, peak 3, RMS sqrt(14/3).
  ErrorMetrics m = ComputeErrorMetrics({1, -2, 3});
  EXPECT_DOUBLE_EQ(m.mae, 2.0);
  EXPECT_DOUBLE_EQ(m.ise, 14.0 / 3.0);
  EXPECT_DOUBLE_EQ(m.peak, 3.0);
  EXPECT_DOUBLE_EQ(m.rms, std::sqrt(14.0 / 3.0));
  EXPECT_EQ(ComputeErrorMetrics({}).count, 0u);
}

}  // namespace
}  // namespace beatsync
