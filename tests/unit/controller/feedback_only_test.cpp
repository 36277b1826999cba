#include "beatsync/controller/feedback_only.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <random>

namespace beatsync::control {
namespace {

TEST(FeedbackOnlyReference, HoldsTheNearestApproachOverTheWindow) {
  FeedbackOnlyReference r(2.0);
  EXPECT_FALSE(r.Held());
  r.Add(0.0, 5.0);
  EXPECT_DOUBLE_EQ(*r.Held(), 5.0);
  r.Add(0.5, 2.0);
  r.Add(1.0, 7.0);
  EXPECT_DOUBLE_EQ(*r.Held(), 2.0);
  r.Add(2.4, 6.0);  // 0.5 s is still inside (2.4 - 2.0, 2.4]
  EXPECT_DOUBLE_EQ(*r.Held(), 2.0);
  r.Add(2.5, 6.5);  // now 0.5 s has left the window: the minimum of 7.0, 6.0, 6.5
  EXPECT_DOUBLE_EQ(*r.Held(), 6.0);
  r.Add(2.0, -100.0);  // older than the newest: ignored
  EXPECT_DOUBLE_EQ(*r.Held(), 6.0);
}

TEST(FeedbackOnlyReference, MatchesABruteForceMinimumOnAMovingPoi) {
  // A 1.1 Hz, 10 mm swing sampled at 34 Hz with noise: the monotone queue equals the minimum of
  // the samples in the window at every step.
  FeedbackOnlyReference r(2.0);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.1);
  std::deque<std::pair<double, double>> all;
  for (int k = 0; k < 1000; ++k) {
    const double t = k / 34.0, x = 5.0 * std::sin(2 * M_PI * 1.1 * t) + noise(rng);
    r.Add(t, x);
    all.emplace_back(t, x);
    while (all.front().first <= t - 2.0) all.pop_front();
    double m = 1e300;
    for (const auto& [tt, v] : all) m = std::min(m, v);
    ASSERT_DOUBLE_EQ(*r.Held(), m) << "k = " << k;
  }
}

}  // namespace
}  // namespace beatsync::control
