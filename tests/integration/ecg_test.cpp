// A real two-lead ECG record through the nodes over DDS: beatsync-ecg-source streams MIT-BIH
// 100 (MLII and V5 in each block) onto ecg/samples, beatsync-ecg-detector detects on MLII with
// V5 as its second lead, and the recorder keeps ecg/wave.
#include <gtest/gtest.h>

#include <algorithm>

#include "beatsync/common/clock.hpp"
#include "beatsync/recorder/sqlite_store.hpp"
#include "test_support.hpp"

namespace beatsync {
namespace {

using namespace std::chrono_literals;
using testing::NodeProcess;

std::vector<std::pair<std::string, std::string>> Env() {
  return {{"BEATSYNC_DOMAIN", "155"}, {"BEATSYNC_CONFIG_DIR", testing::ConfigDir()}};
}

class EcgLive : public ::testing::Test {
 protected:
  void TearDown() override { testing::CleanSharedMemory(); }
};

TEST_F(EcgLive, ATwoLeadRecordThroughTheDetectorNode) {
  const std::string db_path = testing::WriteTempFile("ecg.sqlite", "");
  std::string detector_output;
  {
    NodeProcess rec("beatsync-recorder", {"-o", db_path, "--set", "topics=[ecg/wave]"}, Env());
    NodeProcess det("beatsync-ecg-detector", {}, Env());
    std::this_thread::sleep_for(1500ms);
    NodeProcess src("beatsync-ecg-source",
                    {"--record", testing::SourceDir() + "/tests/data/mitdb/100", "--second-lead", "other"}, Env());
    std::this_thread::sleep_for(9s);
    EXPECT_TRUE(src.Stop().Success()) << src.AllOutput();
    std::this_thread::sleep_for(500ms);
    EXPECT_TRUE(det.Stop().Success()) << det.AllOutput();
    detector_output = det.AllOutput();
    EXPECT_TRUE(rec.Stop().Success()) << rec.AllOutput();
  }
  EXPECT_NE(detector_output.find("filling from lead 1"), std::string::npos) << detector_output;
  recorder::SqliteReader db(db_path);
  std::vector<std::int64_t> qrs_ns;
  db.Query("SELECT wave_time_ns, revises_previous FROM ecg_wave WHERE kind = 'QRS' ORDER BY reception_ns",
           [&](const std::vector<recorder::Value>& v) {
             if (std::get<std::int64_t>(v[1]) != 0 && !qrs_ns.empty()) qrs_ns.pop_back();
             qrs_ns.push_back(std::get<std::int64_t>(v[0]));
           });
  // Record 100 beats at about 75 bpm: some 10 beats in 9 s (the detector learns for 2 s, then
  // reports those beats too), every interval a normal one.
  ASSERT_GE(qrs_ns.size(), 7u) << detector_output;
  std::sort(qrs_ns.begin(), qrs_ns.end());
  for (std::size_t i = 1; i < qrs_ns.size(); ++i) {
    const double rr = NsToSeconds(qrs_ns[i] - qrs_ns[i - 1]);
    EXPECT_GT(rr, 0.55) << "beat " << i;
    EXPECT_LT(rr, 1.1) << "beat " << i;
  }
}

}  // namespace
}  // namespace beatsync
