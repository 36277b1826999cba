#include "beatsync/ecg_detector/scorer.hpp"

#include <gtest/gtest.h>

namespace beatsync::ecg {
namespace {

EcgWaveEvent Qrs(double t, double decided) { return {EcgWaveKind::kQrs, t, decided, 0, 1}; }

TEST(Scorer, Ec57MatchingWindowAndCounts) {
  const std::vector<double> ref = {1.0, 2.0, 3.0, 4.0};
  // 1.1 matches 1.0 (100 ms); 2.2 is outside 150 ms of 2.0 (an FP, and 2.0 an FN); 3.0 exact;
  // a P wave at 3.9 is ignored; 4.14 matches 4.0.
  std::vector<EcgWaveEvent> det = {Qrs(1.1, 1.2), Qrs(2.2, 2.3), Qrs(3.0, 3.08), Qrs(4.14, 4.2),
                                   {EcgWaveKind::kP, 3.9, 3.95, 0, 1}};
  const BeatScore s = ScoreBeats(ref, det);
  EXPECT_EQ(s.tp, 3);
  EXPECT_EQ(s.fn, 1);
  EXPECT_EQ(s.fp, 1);
  EXPECT_DOUBLE_EQ(s.sensitivity_pct(), 75.0);
  EXPECT_DOUBLE_EQ(s.ppv_pct(), 75.0);
  ASSERT_EQ(s.latency_s.size(), 3u);
  EXPECT_NEAR(s.latency_s[1], 0.08, 1e-12);
}

TEST(Scorer, StartTimeAndExcludedIntervals) {
  const std::vector<double> ref = {1.0, 400.0, 500.0};
  std::vector<EcgWaveEvent> det = {Qrs(400.0, 400.1), Qrs(450.0, 450.1), Qrs(700.0, 700.1)};
  // From 300 s (EC57), with ventricular flutter over 600-800 s left out.
  const BeatScore s = ScoreBeats(ref, det, 0.15, 300.0, 1e18, {{600.0, 800.0}});
  EXPECT_EQ(s.tp, 1);
  EXPECT_EQ(s.fn, 1);   // 500 (1.0 is before the start)
  EXPECT_EQ(s.fp, 1);   // 450 (700 is inside the excluded flutter)
}

TEST(Scorer, ARevisingQrsReplacesThePreviousOne) {
  const std::vector<double> ref = {1.0, 2.0, 3.0};
  // 1.79 was the P wave of the beat at 2.0; the detector revised it 0.3 s later.
  EcgWaveEvent revised = Qrs(2.0, 2.09);
  revised.revises_previous = true;
  const BeatScore s = ScoreBeats(ref, {Qrs(1.0, 1.1), Qrs(1.79, 1.87), revised, Qrs(3.0, 3.1)});
  EXPECT_EQ(s.tp, 3);
  EXPECT_EQ(s.fn, 0);
  EXPECT_EQ(s.fp, 0);
  ASSERT_EQ(s.latency_s.size(), 3u);
  EXPECT_NEAR(s.latency_s[1], 0.09, 1e-12);  // the latency is the revision's
}

TEST(Scorer, OneDetectionMatchesOneBeat) {
  const std::vector<double> ref = {1.0, 1.1};
  const BeatScore s = ScoreBeats(ref, {Qrs(1.05, 1.1)});
  EXPECT_EQ(s.tp, 1);
  EXPECT_EQ(s.fn, 1);
  EXPECT_EQ(s.fp, 0);
}

}  // namespace
}  // namespace beatsync::ecg
