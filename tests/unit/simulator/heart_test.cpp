#include "beatsync/simulator/heart.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>

#include "beatsync/common/stats.hpp"
#include "beatsync/simulator/ecg.hpp"
#include "beatsync/simulator/sensor.hpp"
#include "test_support.hpp"

namespace beatsync::sim {
namespace {

Scenario Load(const std::string& name, std::vector<std::string> sets = {}) {
  return LoadScenario(name, testing::ConfigDir(), sets);
}

TEST(Heart, DeterministicForASeed) {
  const Scenario s = Load("bowthorpe2016-us");
  HeartSimulator a(s), b(s);
  Scenario s2 = s;
  s2.seed = 2;
  HeartSimulator c(s2);
  double diff = 0;
  for (double t = 0; t < 20; t += 0.013) {
    EXPECT_EQ(a.PoiMm(t), b.PoiMm(t));
    diff = std::max(diff, std::fabs(a.PoiMm(t) - c.PoiMm(t)));
  }
  EXPECT_GT(diff, 0.1) << "another seed gives another heart";
}

TEST(Heart, RateAndItsStep) {
  const Scenario s = Load("bowthorpe-multirate");
  HeartSimulator h(s);
  std::vector<double> before, after;
  for (const Beat& b : h.beats()) {
    if (b.r_time_s > 1 && b.r_time_s < 9) before.push_back(b.rr_s);
    if (b.r_time_s > 12 && b.r_time_s < 38) after.push_back(b.rr_s);
  }
  EXPECT_NEAR(Summarize(before).mean, 60.0 / 63, 0.03);
  EXPECT_NEAR(Summarize(after).mean, 60.0 / 66, 0.02);
  // Heart-rate variability: a few per cent, not zero.
  const double sd = Summarize(after).stddev / Summarize(after).mean;
  EXPECT_GT(sd, 0.01);
  EXPECT_LT(sd, 0.08);
}

TEST(Heart, PeakToPeakAndTemplateHarmonics) {
  const Scenario s = Load("bowthorpe2016-us", {"heart.motion.amplitude_sd=0", "heart.motion.shape_sd=0"});
  HeartSimulator h(s);
  double lo = 1e9, hi = -1e9;
  for (double t = 5; t < 20; t += 0.002) {
    lo = std::min(lo, h.PoiMm(t));
    hi = std::max(hi, h.PoiMm(t));
  }
  EXPECT_NEAR(hi - lo, 10.0, 0.5);
  // The template is smooth (truncated to its harmonics) and not a sinusoid.
  double lo_t = 1e9, hi_t = -1e9;
  for (double p = 0; p < 1; p += 0.001) {
    lo_t = std::min(lo_t, h.TemplateAt(p));
    hi_t = std::max(hi_t, h.TemplateAt(p));
  }
  EXPECT_NEAR(hi_t - lo_t, 1.0, 1e-4);  // sampled at 0.001 in phase
}

TEST(Heart, SystoleKeepsItsDurationWhenRrChanges) {
  // The time from the R wave to the peak of the stroke barely moves with RR; diastole absorbs it.
  const Scenario s = Load("bowthorpe-multirate", {"heart.motion.amplitude_sd=0", "heart.motion.shape_sd=0"});
  HeartSimulator h(s);
  std::vector<double> peak_delay, rr;
  for (std::size_t i = 2; i + 2 < h.beats().size(); ++i) {
    const Beat& b = h.beats()[i];
    double best = -1e9, best_t = 0;
    for (double t = b.r_time_s; t < b.r_time_s + b.rr_s; t += 0.001)
      if (h.At(t).heartbeat_mm > best) {
        best = h.At(t).heartbeat_mm;
        best_t = t;
      }
    peak_delay.push_back(best_t - b.r_time_s);
    rr.push_back(b.rr_s);
  }
  const Summary pd = Summarize(peak_delay), r = Summarize(rr);
  EXPECT_LT(pd.stddev, 0.3 * r.stddev) << "systole timing varies far less than RR";
}

// Beat times every `rr` s from 0.5 s, with a premature ventricular beat `prematurity` early in
// place of beat `pvc` (and the compensatory pause after it).
std::vector<AnnotatedBeat> BeatsWithPvc(double rr, int pvc, double prematurity) {
  std::vector<AnnotatedBeat> out;
  for (int i = 0; i < 12; ++i) {
    if (i == pvc) out.push_back({0.5 + rr * (i - prematurity), 'V'});
    else out.push_back({0.5 + rr * i, 'N'});
  }
  return out;
}

TEST(Heart, PacedMotionDoesNotKnowWhenTheNextBeatComes) {
  // Paced timing: until the premature beat's own motion starts, the heart moves as if it had not
  // come. Stretched timing knows it a whole beat ahead (it relaxes faster before it).
  for (const char* timing : {"paced", "stretched"}) {
    const Scenario s = Load("bowthorpe2016-us", {std::string("heart.motion.diastole=") + timing,
                                                 "heart.motion.amplitude_sd=0", "heart.motion.shape_sd=0"});
    const HeartSimulator regular(s, BeatsWithPvc(0.9, -1, 0.0));
    const HeartSimulator early(s, BeatsWithPvc(0.9, 6, 0.4));
    const double pvc_onset = early.beats()[6].r_time_s + s.heart.motion.emd_s;
    double before = 0;  // the largest difference before the premature beat's motion onset
    for (double t = 0.0; t < pvc_onset - 1e-6; t += 0.001)
      before = std::max(before, std::fabs(regular.PoiMm(t) - early.PoiMm(t)));
    if (std::string(timing) == "paced") EXPECT_LT(before, 1e-12) << "paced motion is causal";
    else EXPECT_GT(before, 1.0) << "stretched motion knows the next beat (the test can tell them apart)";
  }
}

TEST(Heart, PacedMotionIsContinuousWhereAPrematureBeatCutsABeatShort) {
  const Scenario s = Load("bowthorpe2016-us", {"heart.motion.diastole=paced"});
  const HeartSimulator h(s, BeatsWithPvc(0.9, 6, 0.4));
  const double pvc_onset = h.beats()[6].r_time_s + s.heart.motion.emd_s;
  const double cut = h.PoiMm(pvc_onset - 1e-7), start = h.PoiMm(pvc_onset + 1e-7);
  EXPECT_NEAR(cut, start, 1e-4) << "the premature beat contracts from where the wall was";
  // And the cut beat was mid-relaxation, away from the level a beat starts at: the hand-over did something.
  EXPECT_GT(std::fabs(cut - h.PoiMm(h.beats()[5].r_time_s + s.heart.motion.emd_s)), 1.0);
  // Everywhere else no step larger than the motion's own over 1 ms.
  double step = 0;
  for (double t = 0.5; t < 10.0; t += 0.001) step = std::max(step, std::fabs(h.PoiMm(t + 0.001) - h.PoiMm(t)));
  EXPECT_LT(step, 0.25);
}

TEST(Heart, PacedEqualsStretchedAtAConstantRate) {
  const Scenario paced = Load("bowthorpe2016-us", {"heart.motion.diastole=paced"});
  const Scenario stretched = Load("bowthorpe2016-us", {"heart.motion.diastole=stretched"});
  const HeartSimulator a(paced, BeatsWithPvc(0.9, -1, 0.0)), b(stretched, BeatsWithPvc(0.9, -1, 0.0));
  for (double t = 0.0; t < 10.0; t += 0.0013) ASSERT_NEAR(a.PoiMm(t), b.PoiMm(t), 1e-9) << "t = " << t;
}

TEST(Heart, PacedPoiIsAffineInTheMovingBeatsCoefficients) {
  // The hand-over from a cut-short beat is part of the regressor's offset.
  const Scenario s = Load("bebek2007-ecg", {"arrhythmia.pvc_probability=0.2", "duration_s=20", "heart.motion.diastole=paced"});
  HeartSimulator h(s);
  for (double t = 0; t < 20; t += 0.0037) {
    const PoiRegressor r = h.RegressorAt(t);
    double poi = r.offset_mm;
    if (r.motion_beat >= 0) {
      const std::vector<double> z = h.BeatCoefficients(r.motion_beat);
      for (std::size_t j = 0; j < z.size(); ++j) poi += r.row[j] * z[j];
    }
    ASSERT_NEAR(poi, h.PoiMm(t), 1e-9) << "t = " << t;
  }
}

TEST(Heart, Bebek2007BreathingAndHeartbeatMatchThePaper) {
  // Paper 002 sec. II-B: breathing RMS 2.86 mm, heartbeat RMS 4.18 mm, total RMS 5.1 mm.
  const Scenario s = Load("bebek2007-ecg");
  HeartSimulator h(s);
  std::vector<double> breath, beat, total;
  for (double t = 2; t < 56; t += 0.002) {
    const HeartTruth x = h.At(t);
    breath.push_back(x.breathing_mm);
    beat.push_back(x.heartbeat_mm);
    total.push_back(x.poi_mm);
  }
  auto rms = [](const std::vector<double>& v) {
    const double m = Summarize(v).mean;
    double sq = 0;
    for (double x : v) sq += (x - m) * (x - m);
    return std::sqrt(sq / v.size());
  };
  EXPECT_NEAR(rms(breath), 2.86, 0.35);
  EXPECT_NEAR(rms(beat), 4.18, 0.4);
  EXPECT_NEAR(rms(total), 5.1, 0.6);
}

TEST(Heart, CardiacStatesFollowTheCycle) {
  const Scenario s = Load("bowthorpe2016-us");
  HeartSimulator h(s);
  const Beat& b = h.beats()[5];
  EXPECT_EQ(h.At(b.r_time_s + 0.01).state, CardiacState::kIsovolumicContraction);
  EXPECT_EQ(h.At(b.r_time_s + 0.3).state, CardiacState::kEjection);
  EXPECT_EQ(h.At(b.r_time_s + b.rr_s - 0.02).state, CardiacState::kAtrialSystole);
}

TEST(Heart, PrematureBeatsAreIrregular) {
  const Scenario s = Load("bowthorpe2016-us", {"arrhythmia.pvc_probability=0.2"});
  HeartSimulator h(s);
  int pvc = 0;
  for (const Beat& b : h.beats())
    if (b.type == 'V') {
      ++pvc;
      EXPECT_EQ(h.At(b.r_time_s + 0.05).state, CardiacState::kIrregularity);
    }
  EXPECT_GT(pvc, 3);
}

TEST(Ecg, WavesAreOrderedAndTheRPeakIsAtTheRWave) {
  const Scenario s = Load("bowthorpe2016-us");
  HeartSimulator h(s);
  EcgSynthesizer e(s, h);
  const Beat& b = h.beats()[4];
  const double r = e.CleanAt(b.r_time_s);
  EXPECT_NEAR(r, s.ecg.r_amplitude_mv, 0.15);
  EXPECT_GT(r, e.CleanAt(b.r_time_s - 0.02));
  EXPECT_GT(r, e.CleanAt(b.r_time_s + 0.02));
  double last = -1;
  EcgWaveKind last_kind = EcgWaveKind::kT;
  for (const WaveTruth& w : e.waves()) {
    EXPECT_GE(w.time_s, last);
    if (w.kind == EcgWaveKind::kQrs && last_kind == EcgWaveKind::kQrs) ADD_FAILURE() << "a QRS without T";
    last = w.time_s;
    last_kind = w.kind;
  }
  const auto samples = e.Next(360);
  EXPECT_EQ(samples.size(), 360u);
  EXPECT_EQ(e.next_index(), 360u);
}

TEST(Heart, PoiIsAffineInTheMovingBeatsCoefficients) {
  // With premature ventricular beats too, whose shape differs.
  const Scenario s = Load("bebek2007-ecg", {"arrhythmia.pvc_probability=0.2", "duration_s=20"});
  HeartSimulator h(s);
  int ventricular = 0;
  for (double t = 0; t < 20; t += 0.0037) {
    const PoiRegressor r = h.RegressorAt(t);
    ASSERT_EQ(r.motion_beat, h.BeatIndexAt(t - s.heart.motion.emd_s)) << "t = " << t;
    double poi = r.offset_mm;
    if (r.motion_beat >= 0) {
      const std::vector<double> z = h.BeatCoefficients(r.motion_beat);
      ASSERT_EQ(z.size(), r.row.size());
      for (std::size_t j = 0; j < z.size(); ++j) poi += r.row[j] * z[j];
      ventricular += h.beats()[static_cast<std::size_t>(r.motion_beat)].type == 'V';
    } else {
      EXPECT_TRUE(r.row.empty());
    }
    EXPECT_NEAR(poi, h.PoiMm(t), 1e-9) << "t = " << t;
  }
  EXPECT_GT(ventricular, 100) << "the check covered premature beats";
}

// Mean squared Mahalanobis distance of the drawn coefficients of the beats of one type from
// their prior (its dimension if the prior describes them), and how many beats there were.
std::pair<double, int> MeanMahalanobis2(const HeartSimulator& h, char type) {
  double sum = 0;
  int n = 0;
  for (std::size_t b = 0; b < h.beats().size(); ++b) {
    if (h.beats()[b].type != type) continue;
    const BeatCoefficientPrior p = h.CoefficientPrior(static_cast<int>(b));
    const std::vector<double> z = h.BeatCoefficients(static_cast<int>(b));
    const auto dim = static_cast<Eigen::Index>(z.size());
    const Eigen::MatrixXd cov = Eigen::Map<const Eigen::MatrixXd>(p.covariance.data(), dim, dim);
    const Eigen::VectorXd d = Eigen::Map<const Eigen::VectorXd>(z.data(), dim) - Eigen::Map<const Eigen::VectorXd>(p.mean.data(), dim);
    sum += d.dot(cov.ldlt().solve(d));
    ++n;
  }
  return {n > 0 ? sum / n : 0.0, n};
}

TEST(Heart, CoefficientPriorDescribesTheDrawnBeats) {
  const Scenario s = Load("bebek2007-ecg", {"arrhythmia.pvc_probability=0.15", "duration_s=900"});
  HeartSimulator h(s);
  const double dim = 2.0 * s.heart.motion.harmonics;
  const auto [normal, n_normal] = MeanMahalanobis2(h, 'N');
  const auto [ventricular, n_ventricular] = MeanMahalanobis2(h, 'V');
  ASSERT_GT(n_normal, 1000);
  ASSERT_GT(n_ventricular, 150);
  // chi-square with dim degrees of freedom: mean dim, sd of the mean sqrt(2 dim / n).
  EXPECT_NEAR(normal, dim, 4 * std::sqrt(2 * dim / n_normal) + 0.3);
  EXPECT_NEAR(ventricular, dim, 4 * std::sqrt(2 * dim / n_ventricular) + 0.3);
  // With a larger amplitude spread the common factor dominates (every harmonic moves with it),
  // and the prior still describes the beats.
  const Scenario no_common = Load("bebek2007-ecg", {"heart.motion.amplitude_sd=0.1", "duration_s=300"});
  HeartSimulator h2(no_common);
  EXPECT_NEAR(MeanMahalanobis2(h2, 'N').first, dim, 2.5);
}

TEST(Sensor, RateDelayNoiseDropouts) {
  SensorConfig c;
  c.rate_hz = 20;
  c.delay_s = 0.105;
  c.noise_mm = 0.2;
  c.dropout_probability = 0.1;
  SensorModel m(c, 3);
  std::vector<double> err;
  int dropped = 0;
  for (int k = 0; k < 4000; ++k) {
    const SensorSample s = m.MeasureNext(5.0);
    EXPECT_NEAR(s.t_acquired_s, k * 0.05, 1e-9);
    EXPECT_NEAR(s.t_available_s - s.t_acquired_s, 0.105, 1e-12);
    err.push_back(s.value_mm - 5.0);
    dropped += s.valid ? 0 : 1;
  }
  EXPECT_NEAR(Summarize(err).stddev, 0.2, 0.02);
  EXPECT_NEAR(dropped / 4000.0, 0.1, 0.02);
}

}  // namespace
}  // namespace beatsync::sim
