#include "beatsync/simulator/scenario.hpp"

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
