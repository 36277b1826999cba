// When a real-time node raises its threads from the start priority to its own (realtime_start.hpp).
#include "beatsync/common/realtime_start.hpp"

#include <gtest/gtest.h>

namespace beatsync {
namespace {

TEST(RealTimeRaise, NeverBeforeTheEarliestEvenWithDiscoveryQuiet) {
  const RealTimeRaiseOptions o;
  EXPECT_FALSE(ShouldRaiseToRealTime(o, 0.0, std::nullopt));
  EXPECT_FALSE(ShouldRaiseToRealTime(o, o.earliest_s - 0.01, 10.0));
}

TEST(RealTimeRaise, OnceNoEndpointMatchedOrUnmatchedForTheQuietTime) {
  const RealTimeRaiseOptions o;
  EXPECT_FALSE(ShouldRaiseToRealTime(o, 1.0, o.quiet_s - 0.01)) << "still discovering";
  EXPECT_TRUE(ShouldRaiseToRealTime(o, 1.0, o.quiet_s));
  EXPECT_TRUE(ShouldRaiseToRealTime(o, o.earliest_s, 2.0));
}

TEST(RealTimeRaise, WithNoMatchYetOnlyAtTheLatest) {
  const RealTimeRaiseOptions o;
  EXPECT_FALSE(ShouldRaiseToRealTime(o, o.latest_s - 0.01, std::nullopt)) << "a peer may still come";
  EXPECT_TRUE(ShouldRaiseToRealTime(o, o.latest_s, std::nullopt));
}

TEST(RealTimeRaise, AtTheLatestWhateverDiscoveryDoes) {
  const RealTimeRaiseOptions o;
  EXPECT_TRUE(ShouldRaiseToRealTime(o, o.latest_s, 0.0)) << "a peer that keeps matching and unmatching";
}

TEST(RealTimeRaise, TheDefaultsAreOrdered) {
  const RealTimeRaiseOptions o;
  EXPECT_LT(o.earliest_s, o.latest_s);
  EXPECT_LT(o.quiet_s, o.latest_s);
  EXPECT_GT(o.quiet_s, 0.0);
}

}  // namespace
}  // namespace beatsync
