#include "beatsync/ecg_detector/two_lead.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "beatsync/ecg_detector/scorer.hpp"

namespace beatsync::ecg {
namespace {

constexpr double kFs = 360, kRr = 0.8, kSeconds = 60;

double Qrs(double t, double r, double mv) {
  const double d = t - r;
  return mv * std::exp(-0.5 * d * d / (0.01 * 0.01));
}

struct TwoLeadRun {
  std::vector<EcgWaveEvent> waves;
  long filled = 0;
};

// Beats every 0.8 s on both leads. The primary loses them between 20 and 30 s (its lead all
// but flat); the second lead optionally shows a sharp artefact between every two beats.
TwoLeadRun Detect(bool second_lead_artefacts, std::vector<double>* beats, double second_in_gap_mv = 0.8,
                  const TwoLeadOptions& options = {}) {
  beats->clear();
  for (double r = 0.4; r < kSeconds; r += kRr) beats->push_back(r);
  TwoLeadDetector det(kFs, DetectorOptions{}, options);
  TwoLeadRun run;
  const std::size_t block = 7;  // about 20 ms
  std::vector<float> a(block), b(block);
  const auto n = static_cast<std::size_t>(kSeconds * kFs);
  for (std::size_t i0 = 0; i0 < n; i0 += block) {
    const std::size_t m = std::min(block, n - i0);
    for (std::size_t k = 0; k < m; ++k) {
      const double t = static_cast<double>(i0 + k) / kFs;
      double x = 0, y = 0;
      for (double r : *beats) {
        if (std::fabs(t - r) > 0.1 && (!second_lead_artefacts || std::fabs(t - r - 0.4) > 0.1)) continue;
        x += Qrs(t, r, t > 20 && t < 30 ? 0.005 : 1.0);
        y += Qrs(t, r, t > 20 && t < 30 ? second_in_gap_mv : 0.8);
        if (second_lead_artefacts) y += Qrs(t, r + 0.4, 0.8);
      }
      a[k] = static_cast<float>(x);
      b[k] = static_cast<float>(y);
    }
    det.Push(a.data(), b.data(), m, static_cast<double>(i0) / kFs, &run.waves);
  }
  run.filled = det.filled();
  return run;
}

TEST(TwoLead, FillsTheBeatsThePrimaryLostFromAReliableSecondLead) {
  std::vector<double> beats;
  const TwoLeadRun run = Detect(false, &beats);
  const BeatScore s = ScoreBeats(beats, run.waves, 0.15, 3.0, kSeconds - 1.5);
  EXPECT_EQ(s.fn, 0);
  EXPECT_EQ(s.fp, 0);
  // The 12 beats of 20-30 s come from the second lead, decided late.
  EXPECT_GE(run.filled, 11);
  EXPECT_LE(run.filled, 13);
  for (const auto& w : run.waves) {
    if (w.kind == EcgWaveKind::kQrs && w.wave_time_s > 20.5 && w.wave_time_s < 29.5) {
      EXPECT_GE(w.detected_s - w.wave_time_s, TwoLeadOptions{}.decide_after_s);
      EXPECT_LT(w.detected_s - w.wave_time_s, 2 * kRr);
    }
  }
}

TEST(TwoLead, ASecondLeadThatAddsBeatsFillsNothing) {
  // The second lead shows an extra QRS between every two beats: it sees every beat but does
  // not agree with the primary, so the beats the primary lost stay lost rather than the
  // artefacts coming in with them.
  std::vector<double> beats;
  const TwoLeadRun run = Detect(true, &beats);
  EXPECT_EQ(run.filled, 0);
  const BeatScore s = ScoreBeats(beats, run.waves, 0.15, 3.0, kSeconds - 1.5);
  EXPECT_EQ(s.fp, 0);
  EXPECT_GE(s.fn, 11);
}

TEST(TwoLead, AQrsOfAnotherSizeThanTheSecondLeadsBeatsFillsNothing) {
  // In the gap the second lead's "beats" are four times its usual QRS: not filled.
  std::vector<double> beats;
  const TwoLeadRun run = Detect(false, &beats, 3.2);
  EXPECT_EQ(run.filled, 0);
  const BeatScore s = ScoreBeats(beats, run.waves, 0.15, 3.0, kSeconds - 1.5);
  EXPECT_EQ(s.fp, 0);
  // ... which is the size rule's doing: without it they are filled.
  TwoLeadOptions any_size;
  any_size.size_ratio = 0;
  EXPECT_GE(Detect(false, &beats, 3.2, any_size).filled, 11);
}

TEST(TwoLead, OptionsValidate) {
  TwoLeadOptions o;
  EXPECT_THROW(config::ApplyOverride(o, "min_agreement=1.5"), std::exception);
  EXPECT_THROW(config::ApplyOverride(o, "no_such_option=1"), std::exception);
  config::ApplyOverride(o, "rhythm_tolerance=0.2");
  EXPECT_DOUBLE_EQ(o.rhythm_tolerance, 0.2);
}

}  // namespace
}  // namespace beatsync::ecg
