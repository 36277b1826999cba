#include "beatsync/motion_predictor/coast_limit.hpp"

#include <gtest/gtest.h>

namespace beatsync::motion {
namespace {

TEST(CoastLimit, ValidOnlyWithinTheLimitOfTheLastValidMeasurement) {
  CoastLimit c(0.3);
  EXPECT_FALSE(c.Exceeded(100.0)) << "before any measurement the estimator's readiness decides";
  c.OnMeasurement(1.0, true);
  c.OnMeasurement(1.1, false);
  c.OnMeasurement(1.2, false);
  EXPECT_NEAR(c.coasting_s(1.25), 0.25, 1e-12);
  EXPECT_FALSE(c.Exceeded(1.29));
  EXPECT_TRUE(c.Exceeded(1.31)) << "invalid measurements do not extend the coast";
  c.OnMeasurement(1.4, true);
  EXPECT_FALSE(c.Exceeded(1.69)) << "a valid one ends it";
  EXPECT_TRUE(c.Exceeded(1.71));
}

TEST(CoastLimit, ZeroIsNoLimit) {
  CoastLimit c(0.0);
  c.OnMeasurement(0.0, true);
  EXPECT_FALSE(c.Exceeded(1e6));
}

}  // namespace
}  // namespace beatsync::motion
