#include "beatsync/ecg_detector/wavelet.hpp"

#include <gtest/gtest.h>

#include <optional>
#include <utility>
#include <vector>

#include <cmath>

namespace beatsync::ecg {
namespace {

TEST(Wavelet, ConstantGivesZeroAtEveryScale) {
  DyadicWaveletTransform w;
  std::array<double, kScales> out{};
  for (int i = 0; i < 200; ++i) out = w.Push(3.0);
  for (double v : out) EXPECT_NEAR(v, 0.0, 1e-12);
}

TEST(Wavelet, ARampGivesTheDerivativeScaledByTwo) {
  // g = [2, -2] at spacing 2^(j-1): on x[n] = n the smoothed signal is still a ramp, so
  // W_{2^j} = 2 * 2^(j-1) * slope.
  DyadicWaveletTransform w;
  std::array<double, kScales> out{};
  for (int i = 0; i < 300; ++i) out = w.Push(0.5 * i);
  for (int j = 1; j <= kScales; ++j) EXPECT_NEAR(out[j - 1], 2.0 * (1 << (j - 1)) * 0.5, 1e-9) << j;
}

TEST(Wavelet, AStepPeaksAfterTheGroupDelay) {
  // A step between samples n0 - 1 and n0 is an impulse of the derivative at n0 - 1/2; the
  // response of W_{2^j} is that impulse smoothed, centred at n0 - 1/2 + delay.
  for (int j = 1; j <= kScales; ++j) {
    DyadicWaveletTransform w;
    const int n0 = 100;
    int argmax = -1;
    double best = -1;
    double weighted = 0, total = 0;
    for (int n = 0; n < 300; ++n) {
      const auto out = w.Push(n >= n0 ? 1.0 : 0.0);
      weighted += n * out[j - 1];
      total += out[j - 1];
      if (out[j - 1] > best) {
        best = out[j - 1];
        argmax = n;
      }
    }
    EXPECT_NEAR(weighted / total, n0 - 0.5 + DyadicWaveletTransform::DelaySamples(j), 1e-9) << "scale 2^" << j;
    EXPECT_NEAR(argmax, n0 - 0.5 + DyadicWaveletTransform::DelaySamples(j), 0.51) << "scale 2^" << j;
  }
}

TEST(Wavelet, DelayFormula) {
  EXPECT_DOUBLE_EQ(DyadicWaveletTransform::DelaySamples(1), 0.5);
  EXPECT_DOUBLE_EQ(DyadicWaveletTransform::DelaySamples(2), 2.5);
  EXPECT_DOUBLE_EQ(DyadicWaveletTransform::DelaySamples(4), 14.5);
}

TEST(ModulusMaximumTracker, AMaximumIsReportedOneSampleLateAndOnlyOnce) {
  ModulusMaximumTracker t;
  std::vector<std::optional<double>> got;
  for (double w : {0.0, 1.0, 3.0, 2.0, -1.0, -4.0, -4.0, -2.0, 0.0}) got.push_back(t.Push(w));
  // 3 (at the fourth push), then the first -4 of a plateau is not (its successor is as large):
  // the second is (at least its predecessor, above its successor).
  ASSERT_EQ(got.size(), 9u);
  EXPECT_EQ(got[3], 3.0);
  EXPECT_FALSE(got[6].has_value());
  EXPECT_EQ(got[7], -4.0);
  int n = 0;
  for (const auto& g : got) n += g.has_value();
  EXPECT_EQ(n, 2);
}

TEST(ModulusMaximumTracker, ZeroAndTheFirstSamplesAreNoMaxima) {
  ModulusMaximumTracker t;
  EXPECT_FALSE(t.Push(5.0).has_value());
  EXPECT_FALSE(t.Push(0.0).has_value()) << "the first sample has no predecessor";
  EXPECT_FALSE(t.Push(0.0).has_value());
  EXPECT_FALSE(t.Push(0.0).has_value()) << "a flat zero is not a maximum";
}

TEST(LinearResampler, AGridFromTheFirstSampleInterpolatedBetweenSamples) {
  LinearResampler r(250.0);
  std::vector<std::pair<double, double>> out;  // (x, t)
  auto emit = [&](double x, double t) { out.emplace_back(x, t); };
  // A ramp x = 1000 t sampled at 360 Hz from t = 1 s: on the 250 Hz grid, x = 1000 t exactly.
  for (int k = 0; k < 37; ++k) r.Push(1000.0 * (1.0 + k / 360.0), 1.0 + k / 360.0, emit);
  ASSERT_EQ(out.size(), 26u);  // 0.1 s of input: grid points 1.000 .. 1.100
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_NEAR(out[i].second, 1.0 + static_cast<double>(i) / 250.0, 1e-9);
    EXPECT_NEAR(out[i].first, 1000.0 * out[i].second, 1e-6);
  }
}

}  // namespace
}  // namespace beatsync::ecg
