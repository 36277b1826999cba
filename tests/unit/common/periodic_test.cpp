#include "beatsync/common/periodic.hpp"

#include <gtest/gtest.h>

namespace beatsync {
namespace {

TEST(TickSchedule, StartsAtTheFirstTickAfterNowAndNeverBeforeZero) {
  TickSchedule s(0.01);
  s.Start(-2.5);  // before the run's epoch: tick 0
  EXPECT_EQ(s.k(), 0);
  s.Start(0.0342);
  EXPECT_EQ(s.k(), 4);
  EXPECT_DOUBLE_EQ(s.t_s(), 0.04);
}

TEST(TickSchedule, ServesEachTickItsLeadEarly) {
  TickSchedule s(0.01, 1, 0.002);
  s.Start(0.0385);  // 0.0385 + 0.002 lead: tick 5 (0.05), served at 0.048
  EXPECT_EQ(s.k(), 5);
  EXPECT_NEAR(s.wake_s(), 0.048, 1e-12);
  s.Next(0.0481);  // served on time: the next tick
  EXPECT_EQ(s.k(), 6);
  EXPECT_EQ(s.skipped(), 0);
}

TEST(TickSchedule, EveryNthTickOnMultiplesOfN) {
  TickSchedule s(0.0005, 4);
  s.Start(0.0011);  // ticks 0, 4, 8 ...: the first at or after tick 2.2 is 4
  EXPECT_EQ(s.k(), 4);
  s.Next(0.002);
  EXPECT_EQ(s.k(), 8);
}

TEST(TickSchedule, AfterAStallTheLateTicksAreSkippedNotBurst) {
  TickSchedule s(0.01);
  s.Start(0.0);
  EXPECT_EQ(s.k(), 0);
  s.Next(0.0453);  // served tick 0, but 45 ms late: 1 .. 3 are gone, 4 is due now
  EXPECT_EQ(s.k(), 4);
  EXPECT_EQ(s.skipped(), 3);
  s.Next(0.0455);  // 4 served at once: 5 next, on its time
  EXPECT_EQ(s.k(), 5);
  EXPECT_EQ(s.skipped(), 3);
}

}  // namespace
}  // namespace beatsync
