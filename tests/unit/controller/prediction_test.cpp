#include "beatsync/controller/prediction.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace beatsync::control {
namespace {

TEST(PredictionHorizon, SamplesAtTheirTimesAndLinearBetween) {
  const PredictionHorizon p{0.01, {1.0, 3.0, 2.0}};
  EXPECT_DOUBLE_EQ(p.At(0.0), 1.0);
  EXPECT_NEAR(p.At(0.01), 3.0, 1e-12);
  EXPECT_NEAR(p.At(0.02), 2.0, 1e-12);
  EXPECT_NEAR(p.At(0.005), 2.0, 1e-12);    // halfway from 1 to 3
  EXPECT_NEAR(p.At(0.0175), 2.25, 1e-12);  // three quarters from 3 to 2
}

TEST(PredictionHorizon, BeforeItsTimeTheFirstSamplePastItsEndTheLastSlope) {
  const PredictionHorizon p{0.01, {1.0, 3.0, 2.0}};
  EXPECT_DOUBLE_EQ(p.At(-0.05), 1.0);
  // One period past the end: the last segment (3 -> 2) continued, 1.
  EXPECT_NEAR(p.At(0.03), 1.0, 1e-12);
  EXPECT_NEAR(p.At(0.025), 1.5, 1e-12);
}

TEST(PredictionHorizon, WithinItsHorizonOnlyNothingPastTheLastSample) {
  const PredictionHorizon p{0.01, {1.0, 3.0, 2.0}};
  EXPECT_DOUBLE_EQ(*p.AtWithin(-0.05), 1.0);  // before t0: the first sample, as At
  EXPECT_NEAR(*p.AtWithin(0.0175), 2.25, 1e-12);
  EXPECT_NEAR(*p.AtWithin(0.02), 2.0, 1e-12);  // the last sample itself
  EXPECT_FALSE(p.AtWithin(0.021).has_value());
  const PredictionHorizon none{0.01, {}};
  EXPECT_FALSE(none.AtWithin(0.0).has_value());
  const PredictionHorizon one{0.01, {4.2}};
  EXPECT_DOUBLE_EQ(*one.AtWithin(0.0), 4.2);
  EXPECT_FALSE(one.AtWithin(0.001).has_value());
}

TEST(PredictionHorizon, ASingleSampleIsHeld) {
  const PredictionHorizon p{0.0005, {4.2}};
  EXPECT_DOUBLE_EQ(p.At(0.0), 4.2);
  EXPECT_DOUBLE_EQ(p.At(0.01), 4.2);
  EXPECT_DOUBLE_EQ(p.At(-1.0), 4.2);
}

TEST(PredictionHorizon, ReadAtTheLawsOffsetsItGivesTheSamplesBack) {
  // What the law reads: j dt for j = 0 .. T, each the sample j (to rounding).
  PredictionHorizon p{0.0005, {}};
  for (int j = 0; j <= 50; ++j) p.values.push_back(std::sin(0.1 * j));
  for (int j = 0; j <= 50; ++j) EXPECT_NEAR(p.At(j * 0.0005), std::sin(0.1 * j), 1e-12) << j;
}

}  // namespace
}  // namespace beatsync::control
