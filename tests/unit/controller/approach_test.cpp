#include "beatsync/controller/approach.hpp"

#include <gtest/gtest.h>

namespace beatsync::control {
namespace {

TEST(Approach, NoStandoffBeforeAnyStateOrWhileTheControllersCommandIsApplied) {
  Approach a({});
  EXPECT_EQ(a.StandoffAt(100.0), 0.0);
  a.OnState(1.0, false, -0.02, 0.0);  // a controller's command applied: nothing to close
  EXPECT_EQ(a.StandoffAt(1.0), 0.0);
}

TEST(Approach, TheStandoffAtTheLastHeldStateClosesAtTheConfiguredSpeed) {
  ApproachConfig c;
  c.closing_speed_m_s = 0.03;
  Approach a(c);
  a.OnState(10.00, true, -0.020, -0.002);  // retracted 18 mm behind the reference
  a.OnState(10.01, true, -0.018, -0.003);  // still held: the standoff is re-taken, 15 mm
  EXPECT_DOUBLE_EQ(a.StandoffAt(10.01), 0.015);
  a.OnState(10.02, false, -0.018, -0.003);  // the robot applies the law's command again
  EXPECT_NEAR(a.StandoffAt(10.02), 0.015 - 0.03 * 0.01, 1e-12);
  EXPECT_NEAR(a.StandoffAt(10.21), 0.015 - 0.03 * 0.20, 1e-12);  // over the law's horizon too
  EXPECT_EQ(a.StandoffAt(10.01 + 0.5), 0.0) << "closed after 15 mm / 30 mm/s";
  EXPECT_EQ(a.StandoffAt(20.0), 0.0);
  EXPECT_DOUBLE_EQ(a.StandoffAt(10.0), 0.015) << "never more than the standoff held";
}

TEST(Approach, AToolAtOrPastTheReferenceHasNoStandoff) {
  Approach a({});
  a.OnState(1.0, true, 0.001, 0.0);
  EXPECT_EQ(a.StandoffAt(1.0), 0.0);
  a.OnState(1.01, true, 0.0, 0.0);
  EXPECT_EQ(a.StandoffAt(1.01), 0.0);
}

TEST(Approach, ARetractionInTheMiddleOfAnApproachStartsItAgainFromTheNewStandoff) {
  Approach a({});
  a.OnState(1.0, true, -0.010, 0.0);
  a.OnState(1.1, false, -0.007, 0.0);
  a.OnState(1.2, true, -0.015, 0.0);
  EXPECT_DOUBLE_EQ(a.StandoffAt(1.2), 0.015);
}

}  // namespace
}  // namespace beatsync::control
