#include "beatsync/ecg_detector/detector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "beatsync/simulator/ecg.hpp"
#include "test_support.hpp"

namespace beatsync::ecg {
namespace {

struct Score {
  int truth = 0, matched = 0, detected = 0;
  double mean_err_ms = 0, mean_latency_ms = 0;
};

Score Detect(double rate_hz, double noise_mv, EcgWaveKind kind, std::int64_t seed = 1,
             const std::string& scenario = "bowthorpe2016-us") {
  sim::Scenario s = sim::LoadScenario(scenario, testing::ConfigDir(),
                                      {"ecg.sample_rate_hz=" + std::to_string(rate_hz),
                                       "ecg.noise_mv=" + std::to_string(noise_mv), "duration_s=40"},
                                      seed);
  sim::HeartSimulator heart(s);
  sim::EcgSynthesizer ecg(s, heart);
  EcgDetector det(rate_hz);
  std::vector<EcgWaveEvent> waves;
  // Blocks of 20 ms, as the live system publishes them.
  const std::size_t block = static_cast<std::size_t>(0.02 * rate_hz);
  while (ecg.SampleTime(ecg.next_index()) < 40) {
    const double t0 = ecg.SampleTime(ecg.next_index());
    const auto x = ecg.Next(block);
    det.Push(x.data(), x.size(), t0, &waves);
  }
  Score sc;
  for (const auto& w : waves)
    if (w.kind == kind && w.wave_time_s > 3 && w.wave_time_s < 39) ++sc.detected;
  for (const auto& t : ecg.waves()) {
    if (t.kind != kind || t.time_s < 3 || t.time_s > 39) continue;
    ++sc.truth;
    for (const auto& w : waves)
      if (w.kind == kind && std::fabs(w.wave_time_s - t.time_s) < 0.05) {
        ++sc.matched;
        sc.mean_err_ms += 1000 * (w.wave_time_s - t.time_s);
        sc.mean_latency_ms += 1000 * (w.detected_s - w.wave_time_s);
        EXPECT_GE(w.detected_s, w.wave_time_s) << "decided before the wave happened";
        break;
      }
  }
  if (sc.matched) {
    sc.mean_err_ms /= sc.matched;
    sc.mean_latency_ms /= sc.matched;
  }
  return sc;
}

TEST(Detector, FindsEveryQrsAtAnyRate) {
  for (double rate : {257.0, 360.0, 500.0}) {
    SCOPED_TRACE(rate);
    const Score s = Detect(rate, 0.015, EcgWaveKind::kQrs);
    EXPECT_GT(s.truth, 30);
    EXPECT_EQ(s.matched, s.truth);
    EXPECT_EQ(s.detected, s.truth) << "no false positives";
    EXPECT_LT(std::fabs(s.mean_err_ms), 5.0);
    EXPECT_LT(s.mean_latency_ms, 150.0);
  }
}

TEST(Detector, FindsTAndPWaves) {
  const Score t = Detect(360, 0.015, EcgWaveKind::kT);
  EXPECT_GE(t.matched, 0.95 * t.truth);
  const Score p = Detect(360, 0.015, EcgWaveKind::kP);
  EXPECT_GE(p.matched, 0.9 * p.truth);
  EXPECT_LT(std::fabs(p.mean_err_ms), 15.0);
}

// At 120 bpm the T wave ends close to the next P wave. The P wave is its own pair of maxima,
// not the T wave's falling edge with the P wave's rising one (that pair is 65 ms early).
TEST(Detector, TimesPWavesAtAFastHeartRate) {
  const Score p = Detect(360, 0.015, EcgWaveKind::kP, 1, "bebek2007-ecg");
  EXPECT_GT(p.truth, 60);
  EXPECT_GE(p.matched, 0.95 * p.truth);
  EXPECT_LE(p.detected, p.matched + 1) << "P waves reported where there is none";
  EXPECT_LT(std::fabs(p.mean_err_ms), 5.0);
  const Score t = Detect(360, 0.015, EcgWaveKind::kT, 1, "bebek2007-ecg");
  EXPECT_GE(t.matched, 0.98 * t.truth);
}

TEST(Detector, SurvivesNoise) {
  const Score s = Detect(360, 0.1, EcgWaveKind::kQrs, 2);
  EXPECT_GE(s.matched, s.truth - 1);
  EXPECT_LE(s.detected, s.truth + 1);
}

// The QRS times a consumer keeps: a revising QRS replaces the one before it.
std::vector<double> KeptQrs(const std::vector<EcgWaveEvent>& waves) {
  std::vector<double> t;
  for (const auto& w : waves) {
    if (w.kind != EcgWaveKind::kQrs) continue;
    if (w.revises_previous && !t.empty()) t.pop_back();
    t.push_back(w.wave_time_s);
  }
  return t;
}

// A rhythm with P waves nearly as large as the QRS at the QRS scale and a long PR interval
// (0.21 s, as in MIT-BIH 108): without the revision the detector locks onto the P waves.
std::vector<EcgWaveEvent> DetectLargePWaves(const DetectorOptions& options, std::vector<double>* r_times) {
  const double fs = 360, rr = 0.9, pr = 0.21;
  EcgDetector det(fs, options);
  std::vector<EcgWaveEvent> waves;
  r_times->clear();
  for (double r = 0.5; r < 40; r += rr) r_times->push_back(r);
  for (int i = 0; i < 40 * 360; ++i) {
    const double t = i / fs;
    double x = 0;
    for (double r : *r_times) {
      const double dp = t - (r - pr), dr = t - r, dt = t - (r + 0.3);
      x += 0.6 * std::exp(-0.5 * dp * dp / (0.015 * 0.015)) + 1.2 * std::exp(-0.5 * dr * dr / (0.01 * 0.01)) +
           0.3 * std::exp(-0.5 * dt * dt / (0.05 * 0.05));
    }
    det.PushSample(x, t, &waves);
  }
  return waves;
}

int Matched(const std::vector<double>& detections, const std::vector<double>& truth, double from_s) {
  int n = 0;
  for (double r : truth) {
    if (r < from_s) continue;
    for (double d : detections)
      if (std::fabs(d - r) < 0.05) {
        ++n;
        break;
      }
  }
  return n;
}

TEST(Detector, RevisesAQrsThatWasItsPWave) {
  std::vector<double> truth;
  DetectorOptions no_revision;
  no_revision.revise_amplitude = 0;
  const auto locked = KeptQrs(DetectLargePWaves(no_revision, &truth));
  const auto waves = DetectLargePWaves({}, &truth);
  const auto kept = KeptQrs(waves);
  int revisions = 0;
  // (Revisions of the learning period's beats, decided when it ends at 2 s, not counted.)
  for (const auto& w : waves) revisions += w.revises_previous && w.wave_time_s > 2.5 ? 1 : 0;
  int expected = 0;
  for (double r : truth) expected += r >= 3 ? 1 : 0;
  // Without the revision the detector stays locked onto the P waves; with it every R is kept,
  // and nothing else.
  EXPECT_LT(Matched(locked, truth, 3), expected / 2);
  EXPECT_GT(revisions, 0);
  EXPECT_EQ(Matched(kept, truth, 3), expected);
  int kept_after_3 = 0;
  for (double d : kept) kept_after_3 += d >= 2.9 ? 1 : 0;
  EXPECT_EQ(kept_after_3, expected) << "a P wave kept as a QRS";
  for (const auto& w : waves) {
    // (The first 2 s, the learning period, are decided at its end.)
    if (w.revises_previous && w.wave_time_s > 2.5) {
      EXPECT_LT(w.detected_s - w.wave_time_s, 0.25) << "a revision comes promptly";
    }
  }
}

TEST(Detector, SilenceGivesNothing) {
  EcgDetector det(360);
  std::vector<EcgWaveEvent> waves;
  for (int i = 0; i < 3600; ++i) det.PushSample(0.0, i / 360.0, &waves);
  EXPECT_TRUE(waves.empty());
}

}  // namespace
}  // namespace beatsync::ecg
