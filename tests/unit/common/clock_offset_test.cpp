#include "beatsync/common/clock_offset.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace beatsync {
namespace {

constexpr std::int64_t kMs = 1'000'000;

// One exchange with another host whose clock is `offset` ahead of ours: the request takes
// `there` on the wire, the peer answers after `turnaround`, the reply takes `back`; sent at t1.
ClockExchange Exchange(std::int64_t t1, std::int64_t offset, std::int64_t there, std::int64_t back,
                       std::int64_t turnaround = 200'000) {
  ClockExchange e;
  e.t1_ns = t1;
  e.t2_ns = t1 + there + offset;
  e.t3_ns = e.t2_ns + turnaround;
  e.t4_ns = e.t3_ns - offset + back;
  return e;
}

TEST(ClockExchange, TheFourStampsGiveTheOffsetAndTheRoundTrip) {
  // Worked by hand: their clock 40 ms ahead, 1 ms each way, 0.2 ms to answer.
  // t1 = 0, t2 = 41, t3 = 41.2, t4 = 2.2 (ms): offset ((41 - 0) + (41.2 - 2.2)) / 2 = 40,
  // delay (2.2 - 0) - (41.2 - 41) = 2.
  const ClockExchange e = Exchange(0, 40 * kMs, 1 * kMs, 1 * kMs);
  EXPECT_EQ(e.t2_ns, 41 * kMs);
  EXPECT_EQ(e.t4_ns, 2'200'000);
  EXPECT_EQ(e.OffsetNs(), 40 * kMs);
  EXPECT_EQ(e.DelayNs(), 2 * kMs);
}

TEST(ClockExchange, AOneWayDelayBiasesTheOffsetByHalfOfIt) {
  // 1 ms there, 9 ms back: the offset comes out (1 - 9) / 2 = -4 ms off.
  const ClockExchange e = Exchange(0, 40 * kMs, 1 * kMs, 9 * kMs);
  EXPECT_EQ(e.OffsetNs(), 36 * kMs);
  EXPECT_EQ(e.DelayNs(), 10 * kMs);
}

TEST(ClockOffsetEstimator, NothingIsEstimatedBeforeTheFirstExchange) {
  ClockOffsetEstimator est;
  EXPECT_FALSE(est.Estimate().has_value());
}

TEST(ClockOffsetEstimator, TheQuickExchangesOutvoteTheDelayedOnes) {
  ClockOffsetEstimator est({.window = 8, .keep_fraction = 0.5, .max_delay_ns = 50 * kMs});
  // Four quick symmetric exchanges and four with a 12 ms stall on the way back (each biased by
  // -6 ms): the quicker half is the four good ones.
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(est.Add(Exchange(i * 500 * kMs, 40 * kMs, 300'000, 300'000)));
    ASSERT_TRUE(est.Add(Exchange(i * 500 * kMs + 250 * kMs, 40 * kMs, 300'000, 12 * kMs)));
  }
  const auto e = est.Estimate();
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->offset_ns, 40 * kMs);
  EXPECT_EQ(e->exchanges, 4);
  EXPECT_EQ(e->delay_ns, 600'000);
}

TEST(ClockOffsetEstimator, TheMedianFollowsAStepOnceMostOfTheWindowHasSeenIt) {
  ClockOffsetEstimator est({.window = 5, .keep_fraction = 1.0, .max_delay_ns = 50 * kMs});
  std::int64_t t = 0;
  for (int i = 0; i < 5; ++i, t += 500 * kMs) est.Add(Exchange(t, 40 * kMs, kMs, kMs));
  // Their clock steps 50 ms ahead: two exchanges of five still give 40, the third gives 90.
  for (int i = 0; i < 2; ++i, t += 500 * kMs) est.Add(Exchange(t, 90 * kMs, kMs, kMs));
  EXPECT_EQ(est.Estimate()->offset_ns, 40 * kMs);
  est.Add(Exchange(t, 90 * kMs, kMs, kMs));
  EXPECT_EQ(est.Estimate()->offset_ns, 90 * kMs);
  EXPECT_EQ(est.Estimate()->exchanges, 5);
}

TEST(ClockOffsetEstimator, OfAnEvenCountTheMedianIsTheMeanOfTheMiddleTwo) {
  ClockOffsetEstimator est({.window = 2, .keep_fraction = 1.0, .max_delay_ns = 50 * kMs});
  est.Add(Exchange(0, 40 * kMs, kMs, kMs));
  est.Add(Exchange(500 * kMs, 42 * kMs, kMs, kMs));
  EXPECT_EQ(est.Estimate()->offset_ns, 41 * kMs);
}

TEST(ClockOffsetEstimator, InconsistentAndSlowExchangesAreRefused) {
  ClockOffsetEstimator est({.window = 4, .keep_fraction = 1.0, .max_delay_ns = 20 * kMs});
  ClockExchange backwards = Exchange(10 * kMs, 0, kMs, kMs);
  backwards.t4_ns = 5 * kMs;  // the reply "arrived" before the request left
  EXPECT_FALSE(est.Add(backwards));
  ClockExchange reply_first = Exchange(0, 0, kMs, kMs);
  reply_first.t3_ns = reply_first.t2_ns - 1;  // answered before it was asked
  EXPECT_FALSE(est.Add(reply_first));
  EXPECT_FALSE(est.Add(Exchange(0, 0, 15 * kMs, 15 * kMs)));  // a 30 ms round trip
  EXPECT_EQ(est.rejected(), 3);
  EXPECT_FALSE(est.Estimate().has_value());
  EXPECT_TRUE(est.Add(Exchange(0, -25 * kMs, kMs, kMs)));  // their clock behind ours
  EXPECT_EQ(est.Estimate()->offset_ns, -25 * kMs);
}

TEST(ClockOffsetOptions, BadOptionsNameTheKey) {
  EXPECT_NE(ClockOffsetOptions{.window = 0}.Validate().find("window"), std::string::npos);
  EXPECT_NE(ClockOffsetOptions{.keep_fraction = 0}.Validate().find("keep_fraction"), std::string::npos);
  EXPECT_NE(ClockOffsetOptions{.max_delay_ns = 0}.Validate().find("max_delay_ns"), std::string::npos);
  EXPECT_THROW(ClockOffsetEstimator(ClockOffsetOptions{.window = 0}), std::invalid_argument);
}

}  // namespace
}  // namespace beatsync
