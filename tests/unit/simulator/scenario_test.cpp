#include "beatsync/simulator/scenario.hpp"
#include "beatsync/simulator/heart.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace beatsync::sim {
namespace {

TEST(Scenario, ThePaperScenariosLoadAndSayWhereTheyComeFrom) {
  for (const char* name : {"bowthorpe2016-us", "bowthorpe-multirate", "bebek2007-ecg"}) {
    SCOPED_TRACE(name);
    const Scenario s = LoadScenario(name, testing::ConfigDir());
    EXPECT_EQ(s.name, name);
    EXPECT_NE(s.source.find("paper 00"), std::string::npos);
    EXPECT_NE(s.paper, PaperTable::kNone);
  }
  const Scenario m = LoadScenario("bowthorpe-multirate", testing::ConfigDir());
  ASSERT_EQ(m.heart.rate_changes.size(), 1u);
  EXPECT_DOUBLE_EQ(m.heart.rate_changes[0].t_s, 10.0);
  EXPECT_DOUBLE_EQ(m.heart.rate_changes[0].rate_bpm, 66.0);
  EXPECT_DOUBLE_EQ(m.sensor.rate_hz, 20.0);
  const Scenario b = LoadScenario("bebek2007-ecg", testing::ConfigDir());
  EXPECT_EQ(b.system, "bebek2007-ecg");
  EXPECT_TRUE(b.bench_methods.empty());
}

TEST(Scenario, OverridesAndSeed) {
  const Scenario s = LoadScenario("bowthorpe2016-us", testing::ConfigDir(), {"heart.rate_bpm=85"}, 7);
  EXPECT_DOUBLE_EQ(s.heart.rate_bpm, 85.0);
  EXPECT_EQ(s.seed, 7);
}

TEST(Scenario, ShowRoundTrips) {
  const Scenario s = LoadScenario("bebek2007-ecg", testing::ConfigDir());
  const std::string text = config::ToYaml(s);
  const Scenario back = config::LoadString<Scenario>(text, "shown.yaml");
  EXPECT_EQ(config::ToYaml(back), text);
  EXPECT_NE(text.find("emd_s"), std::string::npos) << "every field, with its default";
}

TEST(Scenario, BadInputIsAClearError) {
  EXPECT_THROW(LoadScenario("no-such-scenario", testing::ConfigDir()), config::ConfigError);
  try {
    LoadScenario("no-such-scenario", testing::ConfigDir());
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bowthorpe2016-us"), std::string::npos) << "lists the known ones";
  }
  const std::string bad = testing::WriteTempFile("bad.yaml", "name: x\nsensor:\n  rate_hz: -3\n");
  EXPECT_THROW(LoadScenario(bad, testing::ConfigDir()), config::ConfigError);
  const std::string late = testing::WriteTempFile("late.yaml", "name: x\nduration_s: 10\nloop:\n  tracking_start_s: 20\n");
  EXPECT_THROW(LoadScenario(late, testing::ConfigDir()), config::ConfigError);
  const std::string order = testing::WriteTempFile(
      "order.yaml", "name: x\nheart:\n  rate_changes:\n    - {t_s: 10, rate_bpm: 70}\n    - {t_s: 5, rate_bpm: 80}\n");
  EXPECT_THROW(LoadScenario(order, testing::ConfigDir()), config::ConfigError);
}

}  // namespace
}  // namespace beatsync::sim

namespace beatsync::sim {
namespace {

TEST(Scenario, AnEpisodeIsSplicedIntoTheRrProcess) {
  std::vector<AnnotatedBeat> rr;
  for (int i = 0; i <= 20; ++i) rr.push_back({static_cast<double>(i), 'N'});
  const std::vector<AnnotatedBeat> episode = {{0.2, 'N'}, {0.8, 'V'}, {1.5, 'N'}, {2.2, 'N'}};
  const auto out = SpliceEpisode(rr, episode, 2.5, 1.5);
  // The process before 2.5 s; the episode from where the process's next beat (3 s) would have
  // come, for 1.5 s of it; then the process again, one of its intervals (1 s) after the episode.
  const std::vector<std::pair<double, char>> want = {{0, 'N'}, {1, 'N'}, {2, 'N'}, {3.0, 'N'}, {3.6, 'V'}, {4.3, 'N'}, {5.3, 'N'}, {6.3, 'N'}};
  ASSERT_GE(out.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_NEAR(out[i].time_s, want[i].first, 1e-12) << i;
    EXPECT_EQ(out[i].type, want[i].second) << i;
  }
  EXPECT_NEAR(out.back().time_s, 20.3, 1e-12);
  // To the end: the episode's beats only after it starts.
  const auto to_end = SpliceEpisode(rr, episode, 2.5, 0.0);
  ASSERT_EQ(to_end.size(), 7u);
  EXPECT_NEAR(to_end.back().time_s, 5.0, 1e-12);
}

TEST(Scenario, AnEpisodeFromARecordKeepsTheHeartsOwnBeatsBeforeIt) {
  const Scenario plain = LoadScenario("bowthorpe2016-us", testing::ConfigDir());
  const Scenario spliced =
      LoadScenario("bowthorpe2016-us", testing::ConfigDir(),
                   {"arrhythmia.record=../../tests/data/mitdb/119", "arrhythmia.record_from_s=544.5", "arrhythmia.record_at_s=10",
                    "arrhythmia.record_for_s=15"});
  const HeartSimulator a(plain), b(spliced);
  std::size_t i = 0;
  for (; i < a.beats().size() && a.beats()[i].r_time_s < 10.0; ++i) EXPECT_EQ(a.beats()[i].r_time_s, b.beats()[i].r_time_s) << i;
  int ventricular = 0;
  for (const auto& beat : b.beats()) ventricular += beat.type == 'V' && beat.r_time_s >= 10.0 && beat.r_time_s < 25.0;
  EXPECT_EQ(ventricular, 3) << "the record's PVCs at 545.3, 550.8 and 556.3 s";
  for (const auto& beat : b.beats()) EXPECT_FALSE(beat.type == 'V' && (beat.r_time_s < 10.0 || beat.r_time_s > 25.5)) << beat.r_time_s;
}

}  // namespace
}  // namespace beatsync::sim
