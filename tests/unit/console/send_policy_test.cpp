// The bounded send queue's decisions and the channel decimator.
#include "beatsync/console/send_policy.hpp"

#include <gtest/gtest.h>

namespace beatsync::console {
namespace {

TEST(SendPolicy, DataIsDroppedAboveTheQueueBoundAndProtocolMessagesKept) {
  const SendLimits l{1000, 4000};
  EXPECT_EQ(DecideSend(0, 100, true, l), SendDecision::kSend);
  EXPECT_EQ(DecideSend(900, 100, true, l), SendDecision::kSend) << "exactly at the bound";
  EXPECT_EQ(DecideSend(901, 100, true, l), SendDecision::kDrop);
  EXPECT_EQ(DecideSend(3000, 100, false, l), SendDecision::kSend) << "advertise and status are not dropped";
  EXPECT_EQ(DecideSend(3950, 100, false, l), SendDecision::kDisconnect) << "a client that reads nothing goes";
  EXPECT_EQ(DecideSend(3950, 100, true, l), SendDecision::kDrop);
}

TEST(SendPolicy, AStalledClientsQueueNeverPassesTheBound) {
  // Nothing is ever written to the socket: the queue holds what was sent.
  const SendLimits l{64 * 1024, 256 * 1024};
  std::size_t queued = 0, dropped = 0;
  for (int i = 0; i < 10000; ++i) {
    const std::size_t size = (i % 10 == 0) ? 30000 : 300;  // frames among small samples
    if (DecideSend(queued, size, true, l) == SendDecision::kSend)
      queued += size;
    else
      ++dropped;
  }
  EXPECT_LE(queued, l.drop_data_above_bytes);
  EXPECT_GT(dropped, 9000u);
}

TEST(Decimator, PassesEverythingWithoutALimit) {
  Decimator d(0.0);
  for (int i = 0; i < 100; ++i) EXPECT_TRUE(d.Admit(i));
}

TEST(Decimator, HoldsAStreamToItsRate) {
  // 1 kHz for 10 s through a 60 Hz limit: 60 a second.
  Decimator d(60.0);
  int passed = 0;
  for (std::int64_t t = 0; t < 10'000'000'000; t += 1'000'000) passed += d.Admit(t);
  EXPECT_NEAR(passed, 600, 2);
  // 100 Hz through the same limit: about 60 a second, not every other one (50).
  Decimator e(60.0);
  passed = 0;
  for (std::int64_t t = 0; t < 10'000'000'000; t += 10'000'000) passed += e.Admit(t);
  EXPECT_NEAR(passed, 600, 60);
  EXPECT_GT(passed, 500);
  // 30 Hz, below the limit: all of it.
  Decimator f(60.0);
  passed = 0;
  for (std::int64_t t = 0; t < 10'000'000'000; t += 33'333'333) passed += f.Admit(t);
  EXPECT_EQ(passed, 301);
}

TEST(Decimator, AGapDoesNotLetABurstThrough) {
  Decimator d(10.0);
  EXPECT_TRUE(d.Admit(0));
  // A second of silence, then samples every ms: the first passes, the next only 100 ms later.
  int passed = 0;
  for (std::int64_t t = 1'000'000'000; t < 1'100'000'000; t += 1'000'000) passed += d.Admit(t);
  EXPECT_EQ(passed, 1);
}

}  // namespace
}  // namespace beatsync::console
