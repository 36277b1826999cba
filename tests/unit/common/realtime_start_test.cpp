// When a real-time node raises its threads from the start priority to its own (realtime_start.hpp).
#include "beatsync/common/realtime_start.hpp"

#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <thread>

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

namespace beatsync {
namespace {

// Why kRealTimePolicy is SCHED_RR (realtime_start.hpp): two threads of one priority on one CPU,
// the first spinning until the second has run (as Fast DDS 2.9's flow-controller thread spins
// until another thread of its participant has removed a sample). The second is born at that
// priority on that CPU. Under SCHED_FIFO it never runs while the first spins; under
// kRealTimePolicy it runs once the first has used its time slice. The spinner gives up after
// 5 s, so that the wrong policy fails the test instead of hanging it.
struct SpinPair {
  std::atomic<bool> spinning{false};
  std::atomic<bool> second_ran{false};
  int error = 0;
  double spun_s = 0;
};

void* SecondThread(void* arg) {
  static_cast<SpinPair*>(arg)->second_ran = true;
  return nullptr;
}

TEST(RealTimePolicy, AThreadThatSpinsDoesNotStarveAnotherOfItsPriorityOnItsCpu) {
  constexpr int kPriority = 3;
  cpu_set_t cpu0;
  CPU_ZERO(&cpu0);
  CPU_SET(0, &cpu0);
  SpinPair pair;
  std::thread spinner([&] {
    sched_param p{};
    p.sched_priority = kPriority;
    if (sched_setaffinity(0, sizeof cpu0, &cpu0) != 0 || sched_setscheduler(0, kRealTimePolicy, &p) != 0) {
      pair.error = errno;
      pair.spinning = true;
      return;
    }
    pair.spinning = true;
    const auto start = std::chrono::steady_clock::now();
    while (!pair.second_ran && std::chrono::steady_clock::now() - start < std::chrono::seconds(5)) {
    }
    pair.spun_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  });
  while (!pair.spinning) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  pthread_t second{};
  int created = -1;
  if (pair.error == 0) {
    pthread_attr_t attr;
    pthread_attr_init(&attr);
    sched_param p{};
    p.sched_priority = kPriority;
    pthread_attr_setinheritsched(&attr, PTHREAD_EXPLICIT_SCHED);
    pthread_attr_setschedpolicy(&attr, kRealTimePolicy);
    pthread_attr_setschedparam(&attr, &p);
    pthread_attr_setaffinity_np(&attr, sizeof cpu0, &cpu0);
    created = pthread_create(&second, &attr, SecondThread, &pair);
    pthread_attr_destroy(&attr);
    if (created != 0) pair.second_ran = true;  // ends the spin
  }
  spinner.join();
  if (created == 0) pthread_join(second, nullptr);
  if (pair.error == EPERM || created == EPERM) GTEST_SKIP() << "no privilege for real-time scheduling here";
  ASSERT_EQ(pair.error, 0) << std::strerror(pair.error);
  ASSERT_EQ(created, 0) << std::strerror(created);
  // Its time slice (sched_rr_timeslice_ms, 100 ms by default) and whatever else ran on CPU 0.
  RecordProperty("spun_ms", static_cast<int>(1e3 * pair.spun_s));
  EXPECT_LT(pair.spun_s, 5.0) << "the second thread never ran while the first spun";
}

}  // namespace
}  // namespace beatsync
