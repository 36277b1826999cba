// The recorder records every sample of a stream (counted by sequence number), and
// beatsync-replay plays the recording back onto DDS at twice the speed: a second recorder
// receives every sample again, in half the time.
#include <gtest/gtest.h>

#include "beatsync/common/clock.hpp"
#include "beatsync/recorder/sqlite_store.hpp"
#include "test_support.hpp"

namespace beatsync {
namespace {

using namespace std::chrono_literals;
using testing::NodeProcess;

std::vector<std::pair<std::string, std::string>> Env() {
  return {{"BEATSYNC_DOMAIN", "154"}, {"BEATSYNC_CONFIG_DIR", testing::ConfigDir()}};
}

struct PingTable {
  std::int64_t rows = 0, first_ns = 0, last_ns = 0, lost = -1;
};

PingTable Read(const std::string& path) {
  recorder::SqliteReader db(path);
  PingTable t;
  db.Query("SELECT count(*), min(reception_ns), max(reception_ns) FROM ping", [&](const std::vector<recorder::Value>& v) {
    t.rows = std::get<std::int64_t>(v[0]);
    if (t.rows > 0) {
      t.first_ns = std::get<std::int64_t>(v[1]);
      t.last_ns = std::get<std::int64_t>(v[2]);
    }
  });
  db.Query("SELECT sum(lost) FROM topic_stats WHERE topic = 'ping'",
           [&](const std::vector<recorder::Value>& v) { t.lost = std::get<std::int64_t>(v[0]); });
  return t;
}

class Replay : public ::testing::Test {
 protected:
  void TearDown() override { testing::CleanSharedMemory(); }
};

TEST_F(Replay, EverySampleRecordedThenReplayedAtTwiceTheSpeed) {
  const std::string first = testing::WriteTempFile("first.sqlite", "");
  const std::string second = testing::WriteTempFile("second.sqlite", "");
  {
    NodeProcess rec("beatsync-recorder", {"-o", first, "--set", "topics=[ping]"}, Env());
    std::this_thread::sleep_for(1500ms);
    NodeProcess pub("beatsync-ping", {"pub", "--duration", "2", "--set", "rate_hz=200", "--set", "wait_for_readers=1"},
                    Env());
    ASSERT_TRUE(pub.WaitExit(20s).has_value()) << pub.AllOutput();
    std::this_thread::sleep_for(300ms);
    EXPECT_TRUE(rec.Stop().Success()) << rec.AllOutput();
  }
  const PingTable a = Read(first);
  ASSERT_GT(a.rows, 300) << "the recorder got " << a.rows << " of ~400 samples";
  EXPECT_EQ(a.lost, 0);
  {
    NodeProcess rec("beatsync-recorder", {"-o", second, "--set", "topics=[ping]"}, Env());
    // The replay holds its first sample until the second recorder has matched (a new
    // participant can take 3 s; a replay that started 2 s after launch once lost its first sample).
    NodeProcess replay("beatsync-replay", {"-i", first, "--topics", "ping", "--speed", "2", "--wait-for-readers", "1"}, Env());
    auto st = replay.WaitExit(30s);
    ASSERT_TRUE(st.has_value()) << replay.AllOutput();
    EXPECT_TRUE(st->Success()) << replay.AllOutput();
    std::this_thread::sleep_for(300ms);
    EXPECT_TRUE(rec.Stop().Success()) << rec.AllOutput();
  }
  const PingTable b = Read(second);
  EXPECT_EQ(b.rows, a.rows);
  EXPECT_EQ(b.lost, 0);
  const double span_a = NsToSeconds(a.last_ns - a.first_ns), span_b = NsToSeconds(b.last_ns - b.first_ns);
  EXPECT_NEAR(span_b, span_a / 2, 0.15 * span_a) << "recorded over " << span_a << " s, replayed over " << span_b << " s";
}

TEST_F(Replay, ANonRecordingIsAClearError) {
  const std::string bogus = testing::WriteTempFile("bogus.sqlite", "not a recording at all, just some text in a file");
  NodeProcess replay("beatsync-replay", {"-i", bogus}, Env());
  auto st = replay.WaitExit(10s);
  ASSERT_TRUE(st.has_value());
  EXPECT_EQ(st->code, 2) << replay.AllOutput();
  EXPECT_NE(replay.AllOutput().find("bogus.sqlite"), std::string::npos) << replay.AllOutput();
}

}  // namespace
}  // namespace beatsync
