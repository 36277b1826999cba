#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <tuple>
#include <vector>

#include "beatsync/recorder/run_report.hpp"
#include "beatsync/recorder/sequence_loss.hpp"
#include "beatsync/recorder/sqlite_store.hpp"
#include "beatsync/recorder/topics.hpp"
#include "synthetic_recording.hpp"
#include "test_support.hpp"

namespace beatsync::recorder {
namespace {

TEST(Topics, TableNamesAndEveryTopicOnce) {
  EXPECT_EQ(TableName("robot/state"), "robot_state");
  const auto all = AllTopics();
  EXPECT_EQ(all.size(), 17u);
  EXPECT_EQ(std::set<std::string>(all.begin(), all.end()).size(), all.size());
}

TEST(Topics, RobotStateColumnsDecodeAndTheCdrRoundTrips) {
  const auto b = RobotStateTopic();
  idl::RobotState s;
  s.header().stamp_acquired_ns(1000);
  s.header().stamp_published_ns(1500);
  s.header().seq(7);
  s.header().source_id("robot");
  s.position_m(0.0123);
  s.current_a(-1.5);
  s.command_source("controller-primary");
  const auto cols = b.Columns();
  const auto vals = b.Values(s, 2000);
  ASSERT_EQ(cols.size(), vals.size());
  auto col = [&](const std::string& name) {
    for (std::size_t i = 0; i < cols.size(); ++i)
      if (cols[i].name == name) return vals[i];
    ADD_FAILURE() << "no column " << name;
    return Value{};
  };
  EXPECT_EQ(std::get<std::int64_t>(col("reception_ns")), 2000);
  EXPECT_EQ(std::get<std::int64_t>(col("seq")), 7);
  EXPECT_DOUBLE_EQ(std::get<double>(col("position_m")), 0.0123);
  EXPECT_EQ(std::get<std::string>(col("command_source")), "controller-primary");
  idl::RobotState back;
  decltype(b)::Deserialize(std::get<Blob>(col("cdr")), &back, "test");
  EXPECT_EQ(back, s);
}

TEST(Topics, RetimeMovesEveryStamp) {
  const auto b = EcgWaveTopic();
  idl::EcgWave w;
  w.header().stamp_acquired_ns(100);
  w.wave_time_ns(100);
  w.detected_ns(180);
  b.Retime(w, [](std::int64_t t) { return t + 1000; });
  EXPECT_EQ(w.header().stamp_acquired_ns(), 1100);
  EXPECT_EQ(w.wave_time_ns(), 1100);
  EXPECT_EQ(w.detected_ns(), 1180);
}

TEST(Topics, GarbageIsNotASample) {
  idl::RobotState s;
  EXPECT_THROW(TopicBinding<idl::RobotStatePubSubType>::Deserialize(Blob{1, 2, 3}, &s, "rec.sqlite: robot_state"), InputError);
}

TEST(SqliteStore, EveryQueuedRowIsWrittenFromManyThreads) {
  const std::string path = testing::WriteTempFile("store.sqlite", "");
  {
    SqliteStore store(path);
    const int t = store.AddTable("numbers", {{"thread", ColumnType::kInteger}, {"i", ColumnType::kInteger}, {"x", ColumnType::kReal},
                                             {"blob", ColumnType::kBlob}});
    std::vector<std::thread> threads;
    for (int k = 0; k < 4; ++k)
      threads.emplace_back([&, k] {
        for (int i = 0; i < 5000; ++i) store.Enqueue({t, {std::int64_t{k}, std::int64_t{i}, i * 0.5, Blob(100, static_cast<std::uint8_t>(i))}});
      });
    for (auto& th : threads) th.join();
    store.Flush();
    EXPECT_EQ(store.rows_written(), 20000u);
    EXPECT_EQ(store.rows_failed(), 0u);
  }
  SqliteReader r(path);
  std::int64_t n = 0, distinct = 0;
  r.Query("SELECT count(*), count(DISTINCT thread * 100000 + i) FROM numbers", [&](const std::vector<Value>& v) {
    n = std::get<std::int64_t>(v[0]);
    distinct = std::get<std::int64_t>(v[1]);
  });
  EXPECT_EQ(n, 20000);
  EXPECT_EQ(distinct, 20000);
}

TEST(SqliteReader, NamesTheFileItCannotRead) {
  try {
    SqliteReader r("/nonexistent/dir/rec.sqlite");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/rec.sqlite"), std::string::npos);
  }
  const std::string text = testing::WriteTempFile("not-a-db.sqlite", "this is not a database, just text that is long enough");
  EXPECT_THROW(SqliteReader(text).HasTable("run"), InputError);
}

TEST(RunReport, ARecordingWithoutTheRunTablesIsAClearError) {
  const std::string path = testing::WriteTempFile("empty.sqlite", "");
  { SqliteStore store(path); store.AddTable("run", {{"key", ColumnType::kText}, {"value", ColumnType::kText}}); }
  try {
    AnalyseRecording(path, {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("robot_state"), std::string::npos) << e.what();
  }
}

// A hand-built recording: 10 s of robot states tracking the truth exactly, one host stall at
// t = 6 s (20 ms late), two robot/state deadline misses, one 50 ms into the stall and one at
// t = 8 s, far from any stall (and one before the run started), and the safety monitor's modes.
std::string RecordingWithAStall() {
  testing::SyntheticRecording rec("stall.sqlite");
  rec.Run("topics", "robot/state");
  rec.Run("host_probe", "2 threads, SCHED_FIFO 90");
  idl::SurgeonCommand surgeon;
  surgeon.offset_m(-0.003);
  rec.Add(SurgeonCommandTopic(), surgeon, "haptic-master", 0.0);
  const auto truth_topic = SimTruthTopic();
  const auto state_topic = RobotStateTopic();
  for (int k = 0; k <= 1000; ++k) {
    const double t = 0.01 * k;
    const double poi = 0.005 * std::sin(2 * M_PI * t);
    idl::SimTruth truth;
    truth.poi_m(poi);
    rec.Add(truth_topic, truth, "simulator", t);
    idl::RobotState state;
    state.position_m(poi - 0.003);
    rec.Add(state_topic, state, "robot", t);
  }
  rec.HostStall(6.0, 20.0);
  // And one before the run started (t < 0: the nodes were starting and matching).
  for (double t : {-1.5, 6.05, 8.0}) rec.Event("robot/state", t, "deadline_missed");
  // The safety monitor retracted twice after tracking: at the stall, and at 9 s (no stall).
  const std::vector<std::tuple<double, idl::SafetyModeKind, const char*>> modes = {
      {-1.0, idl::MODE_RETRACT, "waiting for robot/state"},
      {2.0, idl::MODE_TRACKING, "every stream alive and in deadline"},
      {6.03, idl::MODE_RETRACT, "robot/state: deadline missed at t = 6.03 s"},
      {6.5, idl::MODE_RETRACT, "recovering: robot/state: deadline missed at t = 6.03 s; clean since t = 6.5 s"},
      {7.5, idl::MODE_TRACKING, "every stream alive and in deadline"},
      {9.0, idl::MODE_RETRACT, "robot/command: deadline missed at t = 9 s"}};
  const auto mode_topic = SafetyModeTopic();
  for (const auto& [t, mode, reason] : modes) {
    idl::SafetyMode m;
    m.mode(mode);
    m.reason(reason);
    rec.Add(mode_topic, m, "safety-monitor", t);
  }
  // A writer-side event is not a reader's deadline miss.
  rec.Event("robot/state", 7.0, "deadline_missed", "writer");
  return rec.Finish();
}

TEST(RunReport, DeadlineMissesNearAHostStallAreTheStalls) {
  const std::string path = RecordingWithAStall();
  const RunReport r = AnalyseRecording(path, {});
  EXPECT_NEAR(r.tracking.mae, 0.0, 1e-9) << "the robot tracked the truth exactly";
  ASSERT_EQ(r.host_stalls.size(), 1u);
  EXPECT_NEAR(r.host_stalls[0].t_s, 6.0, 1e-9);
  EXPECT_EQ(r.host_probe, "2 threads, SCHED_FIFO 90");
  ASSERT_EQ(r.topics.size(), 1u);
  EXPECT_EQ(r.topics[0].deadline_misses, 2) << "from t = 0";
  EXPECT_EQ(r.topics[0].deadline_misses_before_start, 1);
  EXPECT_EQ(r.topics[0].deadline_misses_in_host_stalls, 1) << "6.05 s is within 100 ms of the stall's end, 8 s is not";
  EXPECT_EQ(r.deadline_misses_unexplained(), 1);
  // Two retractions from TRACKING (the "recovering" change is not one); the one at 6.03 s is the stall's.
  EXPECT_EQ(r.safety_retractions, 2);
  EXPECT_EQ(r.safety_retractions_in_host_stalls, 1);
  const std::string text = FormatReport(r);
  EXPECT_NE(text.find("deadline misses: 2, of which 1 within 100 ms of a host stall, 1 not"), std::string::npos) << text;
  EXPECT_NE(text.find("safety retractions: 2, of which 1 within 100 ms of a host stall"), std::string::npos) << text;
  EXPECT_NE(text.find("deadline misses before t = 0 (nodes starting and matching, not counted above): robot/state 1"),
            std::string::npos)
      << text;

  // Without a margin the miss 30 ms after the stall's end is not the stall's.
  ReportOptions strict;
  strict.stall_margin_s = 0.0;
  const RunReport s = AnalyseRecording(path, strict);
  EXPECT_EQ(s.topics[0].deadline_misses_in_host_stalls, 0);
  EXPECT_EQ(s.deadline_misses_unexplained(), 2);
  // A wide margin takes the 8 s one too.
  ReportOptions wide;
  wide.stall_margin_s = 2.5;
  EXPECT_EQ(AnalyseRecording(path, wide).deadline_misses_unexplained(), 0);
}

}  // namespace
}  // namespace beatsync::recorder

namespace beatsync::recorder {
namespace {

TEST(SequenceCount, AWriterThatRestartsCountsItsRunsApart) {
  SequenceCount c;
  for (std::uint64_t s = 0; s < 800; ++s)
    if (s != 500) c.Add(s);  // one lost in the first run
  for (std::uint64_t s = 0; s < 300; ++s)
    if (s != 10 && s != 11) c.Add(s);  // the node restarted: two lost in the second
  EXPECT_EQ(c.lost(), 3u);
  EXPECT_EQ(c.restarts, 1);
  EXPECT_EQ(c.total_received(), 799u + 298u);
  SequenceCount late;  // a late sample a few back is not a restart
  for (std::uint64_t s : {0, 1, 2, 4, 3, 5}) late.Add(s);
  EXPECT_EQ(late.lost(), 0u);
  EXPECT_EQ(late.restarts, 0);
}

TEST(SequenceCount, LostIsWhatIsMissingBetweenTheFirstAndTheLastSeen) {
  SequenceCount c;
  EXPECT_EQ(c.lost(), 0u);
  for (std::uint64_t seq : {5u, 6u, 9u, 7u, 12u}) c.Add(seq);  // out of order is fine
  EXPECT_EQ(c.first, 5u);
  EXPECT_EQ(c.last, 12u);
  EXPECT_EQ(c.received, 5u);
  EXPECT_EQ(c.lost(), 3u) << "8, 10 and 11";
}

// Ten seconds of states tracking the truth exactly but for the robot holding the tool before
// the first engagement (0-0.2 s), a retraction (5.0-5.5 s, the tool
// 10 mm back) and the law's approach after it (5.5-6.0 s, under commands with a standoff, the
// tool that far short): "while following" leaves out all three. Whose commands the robot
// applied are counted, and a security event is kept.
TEST(RunReport, TheApproachAfterARetractionIsNeitherRetractingNorFollowing) {
  testing::SyntheticRecording rec("approach.sqlite");
  idl::SurgeonCommand surgeon;
  surgeon.offset_m(-0.003);
  rec.Add(SurgeonCommandTopic(), surgeon, "haptic-master", 0.0);
  const auto truth_topic = SimTruthTopic();
  const auto state_topic = RobotStateTopic();
  const auto command_topic = RobotCommandTopic();
  for (int k = 0; k <= 1000; ++k) {
    const double t = 0.01 * k;
    const double poi = 0.005 * std::sin(2 * M_PI * t);
    const bool retracting = k >= 500 && k < 550;
    const bool holding = k < 20;  // before the first engagement: the robot holds the tool 20 mm back
    const double standoff = k >= 550 && k < 600 ? 0.01 * (600 - k) / 50.0 : 0.0;
    idl::SimTruth truth;
    truth.poi_m(poi);
    rec.Add(truth_topic, truth, "simulator", t);
    idl::RobotCommand command;  // header.seq k
    command.approach_standoff_m(standoff);
    command.state_seq(static_cast<std::uint64_t>(k));
    rec.Add(command_topic, command, "controller-primary", t);
    idl::RobotState state;  // header.seq k
    state.position_m(poi - 0.003 - (retracting ? 0.01 : holding ? 0.02 : standoff));
    state.retracting(retracting);
    state.command_source(retracting || holding ? "robot" : "controller-primary");
    state.command_seq(retracting || holding ? 0 : static_cast<std::uint64_t>(k));
    state.command_received_ns(rec.Ns(t) + 300'000);
    rec.Add(state_topic, state, "robot", t);
  }
  // One refusal the safety monitor published, at t = 5.0 s.
  idl::SecurityEvent refused;
  refused.kind("unauthorised_writer");
  refused.topic("robot/command");
  refused.detail("intruder");
  rec.Add(SecurityEventTopic(), refused, "safety-monitor", 5.0);
  const std::string path = rec.Finish();
  ReportOptions options;
  options.tracking_start_s = 0.0;
  const RunReport r = AnalyseRecording(path, options);
  EXPECT_EQ(r.command_sources, (std::map<std::string, std::int64_t>{{"controller-primary", 931}, {"robot", 70}}));
  ASSERT_EQ(r.security_events.size(), 1u);
  EXPECT_NEAR(r.security_events[0].t_s, 5.00005, 1e-9) << "published 50 us after its t";
  EXPECT_EQ(r.security_events[0].source, "safety-monitor");
  EXPECT_EQ(r.security_events[0].kind, "unauthorised_writer");
  EXPECT_EQ(r.security_events[0].topic, "robot/command");
  EXPECT_EQ(r.security_events[0].detail, "intruder");
  EXPECT_NE(FormatReport(r).find("command_source): controller-primary 931 robot 70"), std::string::npos) << FormatReport(r);
  EXPECT_NE(FormatReport(r).find("security events (security/event): 1"), std::string::npos);
  EXPECT_EQ(r.retracting_states, 50);
  EXPECT_EQ(r.approaching_states, 50);
  EXPECT_EQ(r.holding_states, 20) << "under the robot's own command, not retracting";
  EXPECT_GT(r.tracking.mae, 0.5) << "all the states: the hold, the retraction and the approach are errors";
  EXPECT_NEAR(r.tracking_following.mae, 0.0, 1e-9);
  EXPECT_EQ(r.tracking_following.count, 1001u - 120u);
  EXPECT_NE(FormatReport(r).find("the law closing in after a re-engagement in 50"), std::string::npos) << FormatReport(r);
  // The hops, each interval kept beside its summary: command k answers state k, both published
  // 50 us after t (controller: 0 ms); the robot took each command the controller sent 300 us
  // after t (robot: 0.25 ms), all but the 70 states under its own command.
  std::map<std::string, const HopLatency*> hops;
  for (const auto& h : r.hops) hops[h.hop] = &h;
  ASSERT_EQ(hops.count("controller"), 1u);
  ASSERT_EQ(hops.count("robot"), 1u);
  EXPECT_EQ(hops["controller"]->samples_ms.size(), 1001u);
  EXPECT_EQ(hops["controller"]->ms.count, hops["controller"]->samples_ms.size());
  for (double ms : hops["controller"]->samples_ms) ASSERT_NEAR(ms, 0.0, 1e-9);
  EXPECT_EQ(hops["robot"]->samples_ms.size(), 1001u - 70u);
  EXPECT_EQ(hops["robot"]->ms.count, hops["robot"]->samples_ms.size());
  for (double ms : hops["robot"]->samples_ms) ASSERT_NEAR(ms, 0.25, 1e-9);
  EXPECT_NEAR(hops["robot"]->ms.p99, 0.25, 1e-9);
}

}  // namespace
}  // namespace beatsync::recorder
