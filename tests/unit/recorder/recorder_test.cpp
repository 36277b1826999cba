#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <tuple>
#include <vector>

#include "beatsync/recorder/run_report.hpp"
#include "beatsync/recorder/sequence_loss.hpp"
#include "beatsync/recorder/sqlite_store.hpp"
#include "beatsync/recorder/topics.hpp"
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
  const std::string path = testing::WriteTempFile("stall.sqlite", "");
  std::filesystem::remove(path);
  const std::int64_t epoch = 1'000'000'000'000;
  auto ns = [&](double t) { return epoch + static_cast<std::int64_t>(t * 1e9); };
  SqliteStore store(path);
  const int run = store.AddTable("run", {{"key", ColumnType::kText}, {"value", ColumnType::kText}});
  store.Enqueue({run, {std::string("epoch_ns"), std::to_string(epoch)}});
  store.Enqueue({run, {std::string("topics"), std::string("robot/state")}});
  store.Enqueue({run, {std::string("host_probe"), std::string("2 threads, SCHED_FIFO 90")}});
  // Every table has the header's source_id, as the recorder writes it.
  const int truth = store.AddTable("sim_truth", {{"stamp_acquired_ns", ColumnType::kInteger}, {"poi_m", ColumnType::kReal},
                                                 {"source_id", ColumnType::kText}});
  const int surgeon = store.AddTable("surgeon_command", {{"stamp_acquired_ns", ColumnType::kInteger}, {"offset_m", ColumnType::kReal},
                                                         {"source_id", ColumnType::kText}});
  const int state = store.AddTable("robot_state", {{"stamp_acquired_ns", ColumnType::kInteger},
                                                   {"position_m", ColumnType::kReal},
                                                   {"retracting", ColumnType::kInteger},
                                                   {"reception_ns", ColumnType::kInteger},
                                                   {"stamp_published_ns", ColumnType::kInteger},
                                                   {"source_id", ColumnType::kText}});
  store.Enqueue({surgeon, {ns(0), -0.003, std::string("haptic-master")}});
  for (int k = 0; k <= 1000; ++k) {
    const double t = 0.01 * k;
    const double poi = 0.005 * std::sin(2 * M_PI * t);
    store.Enqueue({truth, {ns(t), poi, std::string("simulator")}});
    store.Enqueue({state, {ns(t), poi - 0.003, std::int64_t{0}, ns(t) + 100'000, ns(t) + 50'000, std::string("robot")}});
  }
  const int stalls = store.AddTable("host_stalls", {{"due_system_ns", ColumnType::kInteger}, {"late_ms", ColumnType::kReal}});
  store.Enqueue({stalls, {ns(6.0), 20.0}});
  const int events = store.AddTable("events", {{"topic", ColumnType::kText},
                                               {"system_ns", ColumnType::kInteger},
                                               {"count_change", ColumnType::kInteger},
                                               {"kind", ColumnType::kText},
                                               {"side", ColumnType::kText}});
  // And one before the run started (t < 0: the nodes were starting and matching).
  for (double t : {-1.5, 6.05, 8.0})
    store.Enqueue({events, {std::string("robot/state"), ns(t), std::int64_t{1}, std::string("deadline_missed"),
                            std::string("reader")}});
  // The safety monitor retracted twice after tracking: at the stall, and at 9 s (no stall).
  const int safety = store.AddTable("safety_mode", {{"stamp_published_ns", ColumnType::kInteger},
                                                    {"mode", ColumnType::kText},
                                                    {"reason", ColumnType::kText},
                                                    {"source_id", ColumnType::kText}});
  const std::vector<std::tuple<double, const char*, const char*>> modes = {
      {-1.0, "RETRACT", "waiting for robot/state"},
      {2.0, "TRACKING", "every stream alive and in deadline"},
      {6.03, "RETRACT", "robot/state: deadline missed at t = 6.03 s"},
      {6.5, "RETRACT", "recovering: robot/state: deadline missed at t = 6.03 s; clean since t = 6.5 s"},
      {7.5, "TRACKING", "every stream alive and in deadline"},
      {9.0, "RETRACT", "robot/command: deadline missed at t = 9 s"}};
  for (const auto& [t, mode, reason] : modes)
    store.Enqueue({safety, {ns(t), std::string(mode), std::string(reason), std::string("safety-monitor")}});
  // A writer-side event is not a reader's deadline miss.
  store.Enqueue({events, {std::string("robot/state"), ns(7.0), std::int64_t{1}, std::string("deadline_missed"),
                          std::string("writer")}});
  store.Flush();
  return path;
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

// Ten seconds of states tracking the truth exactly but for a retraction (5.0-5.5 s, the tool
// 10 mm back) and the law's approach after it (5.5-6.0 s, under commands with a standoff, the
// tool that far short): "while following" leaves out both.
TEST(RunReport, TheApproachAfterARetractionIsNeitherRetractingNorFollowing) {
  const std::string path = testing::WriteTempFile("approach.sqlite", "");
  std::filesystem::remove(path);
  const std::int64_t epoch = 1'000'000'000'000;
  auto ns = [&](double t) { return epoch + static_cast<std::int64_t>(t * 1e9); };
  {
    SqliteStore store(path);
    const int run = store.AddTable("run", {{"key", ColumnType::kText}, {"value", ColumnType::kText}});
    store.Enqueue({run, {std::string("epoch_ns"), std::to_string(epoch)}});
    const int truth = store.AddTable("sim_truth", {{"stamp_acquired_ns", ColumnType::kInteger}, {"poi_m", ColumnType::kReal},
                                                   {"source_id", ColumnType::kText}});
    const int surgeon = store.AddTable("surgeon_command", {{"stamp_acquired_ns", ColumnType::kInteger},
                                                           {"offset_m", ColumnType::kReal}, {"source_id", ColumnType::kText}});
    const int state = store.AddTable("robot_state", {{"stamp_acquired_ns", ColumnType::kInteger},
                                                     {"position_m", ColumnType::kReal},
                                                     {"retracting", ColumnType::kInteger},
                                                     {"source_id", ColumnType::kText},
                                                     {"command_source", ColumnType::kText},
                                                     {"command_seq", ColumnType::kInteger},
                                                     {"seq", ColumnType::kInteger},
                                                     {"stamp_published_ns", ColumnType::kInteger},
                                                     {"command_received_ns", ColumnType::kInteger}});
    const int command = store.AddTable("robot_command", {{"seq", ColumnType::kInteger}, {"source_id", ColumnType::kText},
                                                         {"approach_standoff_m", ColumnType::kReal},
                                                         {"state_seq", ColumnType::kInteger},
                                                         {"stamp_published_ns", ColumnType::kInteger}});
    store.Enqueue({surgeon, {ns(0), -0.003, std::string("haptic-master")}});
    for (int k = 0; k <= 1000; ++k) {
      const double t = 0.01 * k;
      const double poi = 0.005 * std::sin(2 * M_PI * t);
      const bool retracting = k >= 500 && k < 550;
      const double standoff = k >= 550 && k < 600 ? 0.01 * (600 - k) / 50.0 : 0.0;
      store.Enqueue({truth, {ns(t), poi, std::string("simulator")}});
      store.Enqueue({command, {std::int64_t{k}, std::string("controller-primary"), standoff, std::int64_t{k}, ns(t) + 200'000}});
      store.Enqueue({state, {ns(t), poi - 0.003 - (retracting ? 0.01 : standoff), std::int64_t{retracting},
                             std::string("robot"), std::string(retracting ? "robot" : "controller-primary"),
                             std::int64_t{retracting ? 0 : k}, std::int64_t{k}, ns(t) + 50'000, ns(t) + 300'000}});
    }
  }
  ReportOptions options;
  options.tracking_start_s = 0.0;
  const RunReport r = AnalyseRecording(path, options);
  EXPECT_EQ(r.retracting_states, 50);
  EXPECT_EQ(r.approaching_states, 50);
  EXPECT_GT(r.tracking.mae, 0.5) << "all the states: the retraction and the approach are errors";
  EXPECT_NEAR(r.tracking_following.mae, 0.0, 1e-9);
  EXPECT_EQ(r.tracking_following.count, 1001u - 100u);
  EXPECT_NE(FormatReport(r).find("the law closing in after a re-engagement in 50"), std::string::npos) << FormatReport(r);
}

}  // namespace
}  // namespace beatsync::recorder
