#include "beatsync/simulator/schedule.hpp"

#include <gtest/gtest.h>

#include "beatsync/common/clock.hpp"

namespace beatsync::sim {
namespace {

TEST(NextEvent, TheEarliestAndTiesInTruthEcgAcquisitionReleaseOrder) {
  SimEventTimes t;
  t.truth = 0.02;
  t.ecg_block = 0.02;
  t.acquisition = 0.0294;
  t.release = 0.015;
  EXPECT_EQ(NextEvent(t, 60.0), std::make_pair(SimEvent::kRelease, 0.015));
  t.release = 0.02;
  EXPECT_EQ(NextEvent(t, 60.0).first, SimEvent::kTruth);
  t.truth = 0.03;
  EXPECT_EQ(NextEvent(t, 60.0).first, SimEvent::kEcgBlock);
  t.ecg_block = SimEventTimes::kNever;  // no ECG published
  EXPECT_EQ(NextEvent(t, 60.0).first, SimEvent::kRelease);
  t.acquisition = 0.02;
  EXPECT_EQ(NextEvent(t, 60.0).first, SimEvent::kAcquisition);
}

TEST(NextEvent, AtTheEndOfTheScenarioItEnds) {
  SimEventTimes t;
  t.truth = 10.0;
  EXPECT_EQ(NextEvent(t, 10.0), std::make_pair(SimEvent::kEnd, 10.0));
  EXPECT_EQ(NextEvent(SimEventTimes{}, 5.0).first, SimEvent::kEnd);
}

TEST(FrameQueue, FramesGoOutInSequenceOnceRenderedAndDue) {
  FrameQueue<int> q;
  q.Add(0.000, 0.111, 1.0, 2.0);
  q.Add(0.029, 0.100, 1.0, 2.0);  // a shorter delay: still after the frame before it
  EXPECT_DOUBLE_EQ(q.NextRelease(), 0.111);
  bool waiting = false;
  EXPECT_EQ(q.TakeDue(0.05, &waiting), nullptr);
  EXPECT_FALSE(waiting) << "not due";
  EXPECT_EQ(q.TakeDue(0.12, &waiting), nullptr);
  EXPECT_TRUE(waiting) << "due but not rendered";
  auto first = q.NextToRender();
  ASSERT_NE(first, nullptr);
  EXPECT_DOUBLE_EQ(first->t_acq_s, 0.0);
  first->frame = 7;
  first->rendered = true;
  EXPECT_DOUBLE_EQ(q.NextToRender()->t_acq_s, 0.029);
  auto out = q.TakeDue(0.12, &waiting);
  ASSERT_NE(out, nullptr);
  EXPECT_EQ(out->frame, 7);
  EXPECT_DOUBLE_EQ(q.NextRelease(), 0.111) << "the second frame's release moved to the first's";
  EXPECT_EQ(q.size(), 1u);
}

// The simulated world's timeline driven on a simulated clock, as the node drives it on real
// time: at 34 Hz with a 111 ms delay and 100 Hz truth, frames come out in order, each 111 ms
// after its acquisition, and the truth at every 10 ms.
TEST(FrameQueue, OnASimulatedClockEveryFrameIsReleasedItsDelayAfterAcquisition) {
  SimulatedClock clock(0);
  FrameQueue<int> q;
  int truth = 0, acquired = 0, released = 0;
  const double frame_dt = 1.0 / 34, delay = 0.111, truth_dt = 0.01, end = 2.0;
  while (true) {
    SimEventTimes t;
    t.truth = truth * truth_dt;
    t.acquisition = acquired * frame_dt;
    t.release = q.NextRelease();
    const auto [event, at] = NextEvent(t, end);
    if (event == SimEvent::kEnd) break;
    clock.SleepUntilSteadyNs(SecondsToNs(at));
    const double now = NsToSeconds(clock.SteadyNowNs());
    if (event == SimEvent::kTruth) ++truth;
    if (event == SimEvent::kAcquisition) {
      q.Add(now, now + delay, 0, 0);
      q.NextToRender()->rendered = true;  // rendering takes no time here
      ++acquired;
    }
    if (event == SimEvent::kRelease) {
      bool waiting = false;
      auto j = q.TakeDue(now, &waiting);
      ASSERT_NE(j, nullptr);
      EXPECT_NEAR(now - j->t_acq_s, delay, 1e-9);
      ++released;
    }
  }
  EXPECT_EQ(truth, 200);
  EXPECT_EQ(acquired, 68);
  // The frames acquired in the last 111 ms (at 1.91, 1.94 and 1.97 s) are still on their way.
  EXPECT_EQ(released, acquired - 3);
}

}  // namespace
}  // namespace beatsync::sim
