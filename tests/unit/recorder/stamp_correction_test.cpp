// StampCorrection on a recording written by hand: which host each writer is on (health), the
// recorder's own estimates of the other host's clock (its health samples' clock_offsets), and
// every other host's stamp put on the recorder's clock by the estimate of its time.
#include "beatsync/recorder/stamp_correction.hpp"

#include <gtest/gtest.h>

#include <string>

#include "beatsync/common/error.hpp"
#include "beatsync/recorder/sqlite_store.hpp"
#include "test_support.hpp"

namespace beatsync::recorder {
namespace {

constexpr std::int64_t kMs = 1'000'000;

// A recording of two carts: the recorder on robot-cart, its estimates of imaging-cart's clock
// +40 ms at t = 1 s and +42 ms at t = 2 s; `extra_offsets` is one more health row's column.
std::string TwoCartRecording(const std::string& name, const std::string& extra_offsets = "") {
  const std::string path = testing::WriteTempFile(name, "");
  SqliteStore store(path);
  const int run = store.AddTable("run", {{"key", ColumnType::kText}, {"value", ColumnType::kText}});
  const int health = store.AddTable("health", {{"stamp_acquired_ns", ColumnType::kInteger}, {"node", ColumnType::kText},
                                               {"host", ColumnType::kText}, {"clock_offsets", ColumnType::kText}});
  store.Enqueue({run, {std::string("recorder"), std::string("recorder")}});
  store.Enqueue({run, {std::string("host"), std::string("robot-cart")}});
  store.Enqueue({health, {std::int64_t{500 * kMs}, std::string("imaging"), std::string("imaging-cart"), std::string("")}});
  store.Enqueue({health, {std::int64_t{500 * kMs}, std::string("robot"), std::string("robot-cart"), std::string("")}});
  store.Enqueue({health, {std::int64_t{1000 * kMs}, std::string("recorder"), std::string("robot-cart"),
                          std::string("imaging-cart 40000000 350000 8")}});
  store.Enqueue({health, {std::int64_t{2000 * kMs}, std::string("recorder"), std::string("robot-cart"),
                          std::string("imaging-cart 42000000 360000 8")}});
  // Another node's estimates are its own, not the recorder's.
  store.Enqueue({health, {std::int64_t{1500 * kMs}, std::string("robot"), std::string("robot-cart"),
                          std::string("imaging-cart 90000000 350000 8")}});
  if (!extra_offsets.empty())
    store.Enqueue({health, {std::int64_t{2500 * kMs}, std::string("recorder"), std::string("robot-cart"), extra_offsets}});
  store.Flush();
  return path;
}

TEST(StampCorrection, AnotherHostsStampsGoOnTheRecordersClockByTheEstimateOfTheirTime) {
  const SqliteReader db(TwoCartRecording("carts.sqlite"));
  const StampCorrection c(db);
  EXPECT_EQ(c.recorder_host(), "robot-cart");
  EXPECT_EQ(c.HostOf("imaging"), "imaging-cart");
  EXPECT_EQ(c.HostOf("nobody"), "");
  EXPECT_EQ(c.OffsetNs("imaging", 500 * kMs), 40 * kMs) << "before the first estimate: the first";
  EXPECT_EQ(c.OffsetNs("imaging", 1500 * kMs), 40 * kMs) << "the newest by then";
  EXPECT_EQ(c.OffsetNs("imaging", 2500 * kMs), 42 * kMs);
  EXPECT_EQ(c.ToRecorderNs("imaging", 2500 * kMs), 2458 * kMs);
  EXPECT_EQ(c.ToRecorderNs("robot", 2500 * kMs), 2500 * kMs) << "the recorder's own host";
  EXPECT_EQ(c.ToRecorderNs("nobody", 2500 * kMs), 2500 * kMs) << "an unknown writer is taken as it is";
  const auto medians = c.MedianOffsets();
  ASSERT_EQ(medians.count("imaging-cart"), 1u);
  EXPECT_EQ(medians.at("imaging-cart").second, 2u);
}

TEST(StampCorrection, ARecordingOfOneHostOrFromBeforeTheClockSyncIsTakenAsItIs) {
  const std::string path = testing::WriteTempFile("old.sqlite", "");
  {
    SqliteStore store(path);
    const int run = store.AddTable("run", {{"key", ColumnType::kText}, {"value", ColumnType::kText}});
    const int health = store.AddTable("health", {{"stamp_acquired_ns", ColumnType::kInteger}, {"node", ColumnType::kText}});
    store.Enqueue({run, {std::string("host"), std::string("bench")}});
    store.Enqueue({health, {std::int64_t{1}, std::string("imaging")}});
    store.Flush();
  }
  const SqliteReader db(path);
  const StampCorrection c(db);
  EXPECT_EQ(c.ToRecorderNs("imaging", 123), 123);
  EXPECT_TRUE(c.MedianOffsets().empty());
}

TEST(StampCorrection, AGarbledEstimateNamesTheTableAndTheEntry) {
  const SqliteReader db(TwoCartRecording("garbled.sqlite", "imaging-cart forty 1 1"));
  try {
    StampCorrection c(db);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("table health"), std::string::npos) << what;
    EXPECT_NE(what.find("'imaging-cart forty 1 1'"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace beatsync::recorder
