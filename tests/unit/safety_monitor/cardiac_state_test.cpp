// The cardiac state machine (paper 002 Fig. 8) on hand-made wave sequences and on the real beat
// sequences of MIT-BIH records 119, 203, 208 and 233 (their reference annotations).
#include "beatsync/safety_monitor/cardiac_state.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "beatsync/ecg_detector/wfdb.hpp"
#include "test_support.hpp"

namespace beatsync::safety {
namespace {

EcgWaveEvent Wave(EcgWaveKind kind, double t, double detected, double match = 0.95) {
  EcgWaveEvent w;
  w.kind = kind;
  w.wave_time_s = t;
  w.detected_s = detected;
  w.template_match = match;
  return w;
}

// One beat as the detector reports it: the last beat's T and this beat's P are decided with
// the QRS, 90 ms after the R wave, and go out before it.
void Beat(CardiacStateMachine& m, double r, double last_r, bool p = true, double match = 0.95) {
  const double decided = r + 0.09;
  m.Tick(decided);
  if (last_r >= 0) m.OnWave(Wave(EcgWaveKind::kT, last_r + 0.3, decided));
  if (p) m.OnWave(Wave(EcgWaveKind::kP, r - 0.16, decided));
  m.OnWave(Wave(EcgWaveKind::kQrs, r, decided, match));
}

// A regular rhythm of n beats at rr from t0; returns the last R wave.
double Regular(CardiacStateMachine& m, double t0, double rr, int n, double last_r = -1) {
  double r = t0;
  for (int i = 0; i < n; ++i, r += rr) {
    Beat(m, r, last_r);
    last_r = r;
  }
  return last_r;
}

TEST(CardiacState, WalksThroughTheCycleOnTheWavesAndTheFixedValveTimes) {
  CardiacStateMachine m;
  EXPECT_EQ(m.PhaseAt(0), CardiacPhase::kUnknown);
  double r = Regular(m, 1.0, 0.8, 6);  // R waves at 1.0 .. 5.0 s
  ASSERT_FALSE(m.irregular());
  EXPECT_NEAR(m.rr_s(), 0.8, 1e-12);
  EXPECT_NEAR(m.heart_rate_bpm(), 75.0, 1e-9);
  // After the R wave at 5.0 s: A for isovolumic_contraction_s (0.05), then B ...
  EXPECT_EQ(m.PhaseAt(5.02), CardiacPhase::kIsovolumicContraction);
  EXPECT_EQ(m.PhaseAt(5.2), CardiacPhase::kEjection);  // the T wave not yet seen: still B
  // The T wave at 5.3 s (decided with the next QRS in this stream; here on its own).
  m.OnWave(Wave(EcgWaveKind::kT, r + 0.3, r + 0.35));
  EXPECT_EQ(m.PhaseAt(5.35), CardiacPhase::kEjection);               // until T + 0.08
  EXPECT_EQ(m.PhaseAt(5.40), CardiacPhase::kIsovolumicRelaxation);   // C for 0.08
  EXPECT_EQ(m.PhaseAt(5.50), CardiacPhase::kVentricularFilling);     // D until the P wave
  m.OnWave(Wave(EcgWaveKind::kP, r + 0.64, r + 0.7));
  EXPECT_EQ(m.PhaseAt(5.70), CardiacPhase::kAtrialSystole);          // E until the next R
}

TEST(CardiacState, ValveEventsFromASensorBoundThePhases) {
  CardiacStateMachine m;
  const double r = Regular(m, 1.0, 0.8, 6);
  m.OnValve(ValveEvent::kAorticOpens, r + 0.07);
  EXPECT_EQ(m.PhaseAt(r + 0.06), CardiacPhase::kIsovolumicContraction);  // 0.05 without the sensor
  EXPECT_EQ(m.PhaseAt(r + 0.08), CardiacPhase::kEjection);
  m.OnWave(Wave(EcgWaveKind::kT, r + 0.3, r + 0.35));
  EXPECT_EQ(m.PhaseAt(r + 0.40), CardiacPhase::kEjection);  // the aortic valve has not closed
  m.OnValve(ValveEvent::kAorticCloses, r + 0.41);
  EXPECT_EQ(m.PhaseAt(r + 0.42), CardiacPhase::kIsovolumicRelaxation);
  EXPECT_EQ(m.PhaseAt(r + 0.55), CardiacPhase::kIsovolumicRelaxation);  // until the mitral valve opens
  m.OnValve(ValveEvent::kMitralOpens, r + 0.56);
  EXPECT_EQ(m.PhaseAt(r + 0.57), CardiacPhase::kVentricularFilling);
}

TEST(CardiacState, APrematureBeatEntersFAndSixteenRegularBeatsLeaveIt) {
  CardiacStateMachine m;
  double last = Regular(m, 1.0, 0.8, 10);
  ASSERT_EQ(m.entries_into_f(), 0);
  const double ectopic = last + 0.5;  // 37 % early
  Beat(m, ectopic, last, false, 0.3);
  ASSERT_TRUE(m.irregular());
  EXPECT_EQ(m.cause(), Irregularity::kPrematureBeat);
  EXPECT_NEAR(m.irregular_since_s(), ectopic + 0.09, 1e-12) << "entered when the QRS was decided";
  EXPECT_NE(m.reason().find("premature beat at t = "), std::string::npos) << m.reason();
  EXPECT_EQ(m.PhaseAt(ectopic + 0.1), CardiacPhase::kIrregularity);
  // The compensatory pause, then regular beats: F until the 16th.
  last = ectopic;
  double r = ectopic + 1.1;
  for (int i = 1; i <= 16; ++i, r += 0.8) {
    Beat(m, r, last);
    last = r;
    if (i == 1) continue;  // the late beat after the pause restarts the count
    EXPECT_EQ(m.irregular(), i < 17) << "beat " << i;
  }
  for (int i = 0; i < 2; ++i, r += 0.8) {
    Beat(m, r, last);
    last = r;
  }
  EXPECT_FALSE(m.irregular());
  EXPECT_EQ(m.entries_into_f(), 1);
  EXPECT_NE(m.PhaseAt(last + 0.02), CardiacPhase::kIrregularity);
}

TEST(CardiacState, AnAbnormalQrsAtTheRightTimeIsIrregularToo) {
  CardiacStateMachine m;
  const double last = Regular(m, 1.0, 0.8, 10);
  Beat(m, last + 0.8, last, false, 0.2);  // on time, but unlike the dominant beat
  ASSERT_TRUE(m.irregular());
  EXPECT_EQ(m.cause(), Irregularity::kAbnormalQrs);
}

TEST(CardiacState, ALateBeatIsFOnceItsQrsIsOverdueNotWhenItComes) {
  // RR 0.8 s: a beat is late above 1.35 x 0.8 = 1.08 s (late_fraction 0.35), and a sudden change
  // above 0.8 + 0.35 x 0.8 = 1.08 s. Every QRS so far was decided 0.09 s after its R wave: a late
  // one would be known by 1.08 + 0.09 + 0.03 = 1.20 s (overdue_margin_s 0.03).
  CardiacStateMachine m;
  const double last = Regular(m, 1.0, 0.8, 10);
  m.Tick(last + 1.19);
  EXPECT_FALSE(m.irregular());
  m.Tick(last + 1.21);
  ASSERT_TRUE(m.irregular());
  EXPECT_EQ(m.cause(), Irregularity::kLateBeat);
  EXPECT_NEAR(m.irregular_since_s(), last + 1.21, 1e-12);
  EXPECT_NE(m.reason().find("no QRS"), std::string::npos) << m.reason();
  // The QRS that comes later is late too: the same episode, not a second entry.
  Beat(m, last + 1.3, last);
  EXPECT_TRUE(m.irregular());
  EXPECT_EQ(m.entries_into_f(), 1);
}

TEST(CardiacState, ABeatOnTimeButSlowerIsNotFlaggedBeforeItsQrs) {
  // RR 1.0 s then a 1.3 s beat: within the late limit (1.35 s) and the sudden-change one
  // (1.35 s). Its QRS, decided 90 ms after it, comes before 1.35 + 0.09 + 0.03 s.
  CardiacStateMachine m;
  double last = Regular(m, 1.0, 1.0, 10);
  for (double t = last + 0.01; t < last + 1.39; t += 0.01) m.Tick(t);
  EXPECT_FALSE(m.irregular());
  Beat(m, last + 1.3, last);
  last += 1.3;
  for (double t = last + 0.01; t < last + 1.0; t += 0.01) m.Tick(t);
  EXPECT_FALSE(m.irregular()) << m.reason();
}

// The waves held back (a cart link down for 2 s, a detector slower than ever): the overdue
// and missing-QRS rules begin an episode, and then the QRS they waited for comes after all,
// on time. The beat was regular, only its QRS late: the episode ends with that QRS, not 16
// beats later. A QRS that comes late (its RR long) keeps the episode.
TEST(CardiacState, AnEpisodeTheTimingRulesBeganEndsWhenItsQrsComesRegular) {
  for (const bool cancel : {true, false}) {
    SCOPED_TRACE(cancel ? "cancel_when_qrs_regular" : "off");
    CardiacStateConfig c;
    c.cancel_when_qrs_regular = cancel;
    CardiacStateMachine m(c);
    const double last = Regular(m, 1.0, 0.8, 10);
    for (double t = last + 0.01; t < last + 2.0; t += 0.01) m.Tick(t);  // nothing for 2 s
    ASSERT_TRUE(m.irregular());
    EXPECT_EQ(m.cause(), Irregularity::kLateBeat);
    // The held waves arrive: the next beat was at RR 0.8, the one after too.
    const double decided = last + 2.0;
    m.OnWave(Wave(EcgWaveKind::kT, last + 0.3, decided));
    m.OnWave(Wave(EcgWaveKind::kP, last + 0.8 - 0.16, decided));
    m.OnWave(Wave(EcgWaveKind::kQrs, last + 0.8, decided));
    EXPECT_EQ(m.irregular(), !cancel) << m.reason();
    EXPECT_EQ(m.entries_into_f(), 1) << "the episode happened: it is counted";
    EXPECT_EQ(m.cancelled_entries(), cancel ? 1 : 0);
  }
  // Late indeed: the QRS comes at RR 1.3 (late above 1.08): F stays.
  CardiacStateMachine m;
  const double last = Regular(m, 1.0, 0.8, 10);
  for (double t = last + 0.01; t < last + 1.3; t += 0.01) m.Tick(t);
  ASSERT_TRUE(m.irregular());
  Beat(m, last + 1.3, last);
  EXPECT_TRUE(m.irregular());
  // And a regular QRS after an episode its own QRS began (a premature beat) does not end it.
  CardiacStateMachine p;
  double r = Regular(p, 1.0, 0.8, 10);
  Beat(p, r + 0.5, r);  // premature
  ASSERT_TRUE(p.irregular());
  Beat(p, r + 1.3, r + 0.5);
  EXPECT_TRUE(p.irregular()) << "only 1 of 16 recovery beats";
  EXPECT_EQ(p.cancelled_entries(), 0);
}

TEST(CardiacState, AMissingQrsIsFAtTwoMedianRr) {
  CardiacStateConfig c;
  c.overdue_latency_beats = 0;  // the missing-QRS rule alone (the overdue one would come first)
  CardiacStateMachine m(c);
  const double last = Regular(m, 1.0, 0.8, 10);
  m.Tick(last + 1.59);
  EXPECT_FALSE(m.irregular());
  m.Tick(last + 1.61);
  ASSERT_TRUE(m.irregular());
  EXPECT_EQ(m.cause(), Irregularity::kMissingQrs);
  EXPECT_NEAR(m.irregular_since_s(), last + 1.61, 1e-12);
}

TEST(CardiacState, WavesOutOfSequenceAreF) {
  {
    CardiacStateMachine m;
    const double last = Regular(m, 1.0, 0.8, 10);
    m.OnWave(Wave(EcgWaveKind::kT, last + 0.3, last + 0.32));
    EXPECT_FALSE(m.irregular());
    m.OnWave(Wave(EcgWaveKind::kT, last + 0.45, last + 0.5));  // a second T wave in one beat
    ASSERT_TRUE(m.irregular());
    EXPECT_EQ(m.cause(), Irregularity::kOutOfSequence);
  }
  {
    CardiacStateConfig c;
    c.t_required = true;
    CardiacStateMachine m(c);
    const double last = Regular(m, 1.0, 0.8, 10);
    m.OnWave(Wave(EcgWaveKind::kP, last + 0.2, last + 0.25));  // a P wave during ventricular systole
    ASSERT_TRUE(m.irregular());
    EXPECT_EQ(m.cause(), Irregularity::kOutOfSequence);
  }
  {
    CardiacStateConfig c;
    c.p_required = true;
    CardiacStateMachine m(c);
    double last = Regular(m, 1.0, 0.8, 10);
    EXPECT_FALSE(m.irregular());
    Beat(m, last + 0.8, last, /*p=*/false);  // on time and alike, but no P wave: a junctional beat
    ASSERT_TRUE(m.irregular());
    EXPECT_EQ(m.cause(), Irregularity::kOutOfSequence);
  }
}

TEST(CardiacState, RrOutOfBoundsAndASuddenChange) {
  {
    CardiacStateMachine m;
    const double last = Regular(m, 1.0, 0.8, 10);
    Beat(m, last + 3.0, last);  // 20 bpm: the overdue QRS is seen first, at 1.08 + 0.09 + 0.03 s
    ASSERT_TRUE(m.irregular());
    EXPECT_EQ(m.cause(), Irregularity::kLateBeat);
  }
  {
    CardiacStateConfig c;
    c.overdue_latency_beats = 0;
    CardiacStateMachine m(c);
    const double last = Regular(m, 1.0, 0.8, 10);
    Beat(m, last + 3.0, last);  // without it, the missing QRS is seen first, at 1.6 s
    ASSERT_TRUE(m.irregular());
    EXPECT_EQ(m.cause(), Irregularity::kMissingQrs);
  }
  CardiacStateConfig no_missing;
  no_missing.missing_qrs_rr = 0;
  no_missing.overdue_latency_beats = 0;  // the QRS's own tests alone
  CardiacStateMachine m(no_missing);
  double last = Regular(m, 1.0, 0.8, 10);
  Beat(m, last + 3.0, last);
  ASSERT_TRUE(m.irregular());
  EXPECT_EQ(m.cause(), Irregularity::kRrOutOfBounds);
  CardiacStateMachine n;
  last = Regular(n, 1.0, 0.8, 10);
  Beat(n, last + 0.7, last);  // a 12 % swing: neither premature nor a sudden change
  EXPECT_FALSE(n.irregular()) << n.reason();
  last += 0.7;
  Beat(n, last + 1.0, last);  // 0.7 -> 1.0 s: within the late bound of the median, but a 0.3 s jump
  ASSERT_TRUE(n.irregular());
  EXPECT_EQ(n.cause(), Irregularity::kSuddenRrChange);
}

TEST(CardiacState, ARevisedQrsIsUndone) {
  CardiacStateMachine m;
  const double last = Regular(m, 1.0, 0.8, 10);
  // A P wave taken for a QRS (premature: F), then revised by the real QRS on time.
  m.OnWave(Wave(EcgWaveKind::kQrs, last + 0.64, last + 0.7, 0.3));
  ASSERT_TRUE(m.irregular());
  EcgWaveEvent real = Wave(EcgWaveKind::kQrs, last + 0.8, last + 0.85);
  real.revises_previous = true;
  m.OnWave(real);
  EXPECT_FALSE(m.irregular()) << m.reason();
  EXPECT_EQ(m.entries_into_f(), 0);
  EXPECT_NEAR(m.rr_s(), 0.8, 1e-12);
}

TEST(CardiacState, ALateFilledQrsOlderThanTheLastIsIgnored) {
  CardiacStateMachine m;
  const double last = Regular(m, 1.0, 0.8, 10);
  m.OnWave(Wave(EcgWaveKind::kQrs, last - 0.4, last + 0.2, 0.1));
  EXPECT_FALSE(m.irregular());
  EXPECT_NEAR(m.rr_s(), 0.8, 1e-12);
}

// ---- Real beat sequences: MIT-BIH reference annotations ------------------------------------

struct LabelledBeat {
  double t;
  char label;
};

std::vector<LabelledBeat> Beats(const std::string& record) {
  const std::string path = testing::SourceDir() + "/tests/data/mitdb/" + record + ".atr";
  std::vector<LabelledBeat> out;
  for (const auto& a : wfdb::ParseAnnotations(wfdb::ReadFileBytes(path), path))
    if (wfdb::IsBeat(a.code)) out.push_back({static_cast<double>(a.sample) / 360.0, wfdb::Mnemonic(a.code)});
  return out;
}

bool Ventricular(char c) { return c == 'V' || c == 'E' || c == 'F'; }
bool Ectopic(char c) { return Ventricular(c) || c == 'A' || c == 'a' || c == 'J' || c == 'S'; }

// The machine on a record's beats as the detector would report them: a P wave before every
// beat with an atrial origin, a QRS unlike the dominant one for ventricular beats (template
// match 0.3; 0.95 otherwise), the T wave. Returns, per beat, whether F was open from its R wave
// to the next beat's decision, and the F entries.
struct MachineRun {
  std::vector<bool> covered;
  std::vector<bool> in_f;  // F right after the beat's QRS
  std::vector<double> entries;
};
MachineRun Drive(const std::vector<LabelledBeat>& beats, const CardiacStateConfig& config = {}) {
  CardiacStateMachine m(config);
  MachineRun run;
  std::vector<double> open_from, open_to;
  bool was = false;
  double last_r = -1;
  auto observe = [&](double now) {
    if (m.irregular() && !was) {
      run.entries.push_back(m.irregular_since_s());
      open_from.push_back(m.irregular_since_s());
      open_to.push_back(1e18);
    } else if (!m.irregular() && was) {
      open_to.back() = now;
    }
    was = m.irregular();
  };
  double tick = beats.empty() ? 0 : beats.front().t;
  for (const auto& b : beats) {
    for (; tick + 0.02 <= b.t + 0.09; tick += 0.02) {
      m.Tick(tick + 0.02);
      observe(tick + 0.02);
    }
    const double decided = b.t + 0.09;
    if (last_r >= 0 && last_r + 0.3 < b.t) m.OnWave(Wave(EcgWaveKind::kT, last_r + 0.3, decided));
    if (!Ventricular(b.label) && b.t - 0.16 > last_r + 0.3) m.OnWave(Wave(EcgWaveKind::kP, b.t - 0.16, decided));
    m.OnWave(Wave(EcgWaveKind::kQrs, b.t, decided, Ventricular(b.label) ? 0.3 : 0.95));
    observe(decided);
    run.in_f.push_back(m.irregular());
    last_r = b.t;
  }
  for (std::size_t i = 0; i < beats.size(); ++i) {
    const double until = (i + 1 < beats.size() ? beats[i + 1].t : beats[i].t + 1.0) + 0.09;
    bool open = false;
    for (std::size_t k = 0; k < open_from.size() && !open; ++k)
      open = open_from[k] <= until && open_to[k] > beats[i].t;
    run.covered.push_back(open);
  }
  return run;
}

struct Tally {
  long ectopic = 0, covered = 0, false_entries = 0;
  double sensitivity() const { return ectopic ? 100.0 * covered / ectopic : 100.0; }
};
Tally Score(const std::vector<LabelledBeat>& beats, const MachineRun& run) {
  Tally t;
  for (std::size_t i = 0; i < beats.size(); ++i)
    if (Ectopic(beats[i].label)) {
      ++t.ectopic;
      t.covered += run.covered[i];
    }
  for (double e : run.entries) {
    const auto it = std::upper_bound(beats.begin(), beats.end(), e, [](double x, const LabelledBeat& b) { return x < b.t; });
    const long k = static_cast<long>(it - beats.begin()) - 1;
    bool near = false;
    for (long j = std::max(0L, k - 10); j <= std::min<long>(static_cast<long>(beats.size()) - 1, k + 10); ++j)
      near = near || Ectopic(beats[static_cast<std::size_t>(j)].label);
    t.false_entries += !near;
  }
  return t;
}

TEST(CardiacStateMitBih, Record119BigeminyIsFFromItsFirstBeatToItsEnd) {
  const auto beats = Beats("119");
  ASSERT_EQ(beats.size(), 1987u) << "PhysioNet's count for record 119";
  const MachineRun run = Drive(beats);
  const Tally t = Score(beats, run);
  EXPECT_EQ(t.ectopic, 444);
  EXPECT_EQ(t.covered, t.ectopic) << "every PVC of the bigeminy and trigeminy";
  // The first PVC: F is entered when it is decided (within one beat).
  const auto first = std::find_if(beats.begin(), beats.end(), [](const LabelledBeat& b) { return b.label == 'V'; });
  ASSERT_NE(first, beats.end());
  ASSERT_FALSE(run.entries.empty());
  EXPECT_GE(run.entries.front(), first->t);
  EXPECT_LE(run.entries.front(), (first + 1)->t) << "within one beat of the first ectopic beat";
  // Through a bigeminal stretch (N V N V ...), F stays: the machine enters it once per stretch.
  EXPECT_LE(run.entries.size(), 20u);
  EXPECT_EQ(t.false_entries, 0);
  // Long normal stretches end F: 16 beats at the rate before the episode, or 40 at a new rate
  // (settle_beats), so F is closed at the end of every stretch of 45 normal beats.
  int normal = 0, checked = 0;
  for (std::size_t i = 0; i + 1 < beats.size(); ++i) {
    normal = beats[i].label == 'N' ? normal + 1 : 0;
    if (normal == 45) {
      EXPECT_FALSE(run.in_f[i]) << "still F after 45 normal beats at t = " << beats[i].t;
      ++checked;
    }
  }
  EXPECT_GE(checked, 2);
}

TEST(CardiacStateMitBih, Record208CoupletsAndTripletsAreEveryOneF) {
  const auto beats = Beats("208");
  const MachineRun run = Drive(beats);
  const Tally t = Score(beats, run);
  EXPECT_EQ(t.ectopic, 992 + 373 + 2) << "V, F and S beats of 208";
  // Every beat of every couplet (V V) is in F.
  long couplets = 0, in_f = 0;
  for (std::size_t i = 1; i < beats.size(); ++i)
    if (beats[i].label == 'V' && beats[i - 1].label == 'V') {
      ++couplets;
      in_f += run.covered[i] && run.covered[i - 1];
    }
  EXPECT_GT(couplets, 90);
  EXPECT_EQ(in_f, couplets);
  EXPECT_GE(t.sensitivity(), 99.0);
}

TEST(CardiacStateMitBih, Record233FrequentPvcsAreFound) {
  const auto beats = Beats("233");
  const MachineRun run = Drive(beats);
  const Tally t = Score(beats, run);
  EXPECT_EQ(t.ectopic, 831 + 7 + 11) << "V, A and F beats of 233";
  EXPECT_GE(t.sensitivity(), 99.0);
  EXPECT_EQ(t.false_entries, 0);
}

TEST(CardiacStateMitBih, Record203FlutterAndMultiformPvcsKeepFOpen) {
  // Atrial flutter and fibrillation with multiform PVCs and ventricular tachycardia: the RR is
  // irregular almost throughout.
  const auto beats = Beats("203");
  const MachineRun run = Drive(beats);
  const Tally t = Score(beats, run);
  EXPECT_EQ(t.ectopic, 444 + 1 + 2) << "V, a and F beats of 203";
  EXPECT_GE(t.sensitivity(), 99.0);
  long covered = 0;
  for (bool c : run.covered) covered += c;
  EXPECT_GT(static_cast<double>(covered) / static_cast<double>(beats.size()), 0.9) << "F nearly all the record";
}

TEST(CardiacStateMitBih, Record100NormalSinusRhythmRarelyEntersF) {
  // 2239 normal beats, 33 atrial premature beats and one PVC.
  const auto beats = Beats("100");
  const MachineRun run = Drive(beats);
  const Tally t = Score(beats, run);
  EXPECT_EQ(t.ectopic, 34);
  EXPECT_EQ(t.covered, 34);
  EXPECT_EQ(t.false_entries, 0);
}

}  // namespace
}  // namespace beatsync::safety
