// The safety monitor over real DDS: a robot/state sample that breaks a limit changes safety/mode
// on that sample, naming the topic and the fault; ESTOP stays, RETRACT recovers.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <mutex>
#include <thread>

#include "beatsync/common/clock.hpp"
#include "beatsync/common/dds/participant.hpp"
#include "beatsync/common/dds/reader.hpp"
#include "beatsync/common/dds/writer.hpp"
#include "beatsync/idl/topics.hpp"
#include "test_support.hpp"
#include "dds_test_participant.hpp"

namespace beatsync {
namespace {

using namespace std::chrono_literals;
using testing::NodeProcess;

// Each test its own domain: ctest runs them side by side.
constexpr int kDomainEstop = 156;
constexpr int kDomainStale = 157;

struct ModeLog {
  std::mutex mutex;
  std::vector<idl::SafetyMode> modes;
  std::vector<std::int64_t> received_ns;
  // The first mode at or after index `from` with kind k.
  std::optional<std::size_t> Find(idl::SafetyModeKind k, std::size_t from) {
    std::lock_guard<std::mutex> lock(mutex);
    for (std::size_t i = from; i < modes.size(); ++i)
      if (modes[i].mode() == k) return i;
    return std::nullopt;
  }
  std::size_t size() {
    std::lock_guard<std::mutex> lock(mutex);
    return modes.size();
  }
};

class SafetyMonitorOverDds : public ::testing::Test {
 protected:
  void Start(int domain) {
    monitor_ = std::make_unique<NodeProcess>(
        "beatsync-safety-monitor",
        std::vector<std::string>{"--set", "require_valid=[]", "--set", "watch=[robot/state]", "--set", "recovery_s=0.3"},
        std::vector<std::pair<std::string, std::string>>{{"BEATSYNC_DOMAIN", std::to_string(domain)},
                                                         {"BEATSYNC_CONFIG_DIR", testing::ConfigDir()}});
    participant_ = dds::Participant::Create(testing::TestParticipantOptions(domain, "safety-test", "single_host"));
    dds::ReaderOptions<idl::SafetyModePubSubType> ro;
    ro.on_sample = [this](const idl::SafetyMode& m, const dds::ReceiveInfo&) {
      std::lock_guard<std::mutex> lock(log_.mutex);
      log_.modes.push_back(m);
      log_.received_ns.push_back(clock_.SystemNowNs());
    };
    reader_ = std::make_unique<dds::Reader<idl::SafetyModePubSubType>>(*participant_, topics::kSafetyMode, ro);
    writer_ = std::make_unique<dds::Writer<idl::RobotStatePubSubType>>(*participant_, topics::kRobotState, clock_,
                                                                       dds::WriterOptions{"test.robot", "", {}});
  }
  void TearDown() override {
    writer_.reset();
    reader_.reset();
    participant_.reset();
    if (monitor_) {
      EXPECT_TRUE(monitor_->Stop().Success()) << monitor_->AllOutput();
    }
    testing::CleanSharedMemory();
  }
  // One robot/state sample, acquired now + age_s ago.
  std::int64_t Publish(double position_m, double age_s = 0) {
    idl::RobotState s;
    s.header().stamp_acquired_ns(clock_.SystemNowNs() - static_cast<std::int64_t>(age_s * 1e9));
    s.position_m(position_m);
    writer_->Write(s);
    return s.header().stamp_published_ns();
  }
  // Valid samples at 100 Hz for `d` (the stream stays in deadline).
  void Stream(std::chrono::milliseconds d) {
    const auto end = std::chrono::steady_clock::now() + d;
    while (std::chrono::steady_clock::now() < end) {
      Publish(-0.01);
      std::this_thread::sleep_for(10ms);
    }
  }
  // Streams until a mode of kind k arrives at or after index from (at most `timeout`).
  std::optional<std::size_t> StreamUntil(idl::SafetyModeKind k, std::size_t from, std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      if (auto i = log_.Find(k, from)) return i;
      Stream(50ms);
    }
    return log_.Find(k, from);
  }

  RealClock clock_;
  std::unique_ptr<NodeProcess> monitor_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Reader<idl::SafetyModePubSubType>> reader_;
  std::unique_ptr<dds::Writer<idl::RobotStatePubSubType>> writer_;
  ModeLog log_;
};

TEST_F(SafetyMonitorOverDds, ANonFinitePositionIsAnEstopThatStays) {
  Start(kDomainEstop);
  ASSERT_TRUE(StreamUntil(idl::MODE_TRACKING, 0, 15s)) << monitor_->AllOutput();
  const std::size_t before = log_.size();
  const std::int64_t sent = Publish(std::nan(""));
  const auto estop = StreamUntil(idl::MODE_ESTOP, before, 5s);
  ASSERT_TRUE(estop) << monitor_->AllOutput();
  {
    std::lock_guard<std::mutex> lock(log_.mutex);
    const idl::SafetyMode& m = log_.modes[*estop];
    EXPECT_EQ(m.trigger(), "robot/state");
    EXPECT_NE(m.reason().find("robot/state: value not finite: value 0 of seq"), std::string::npos) << m.reason();
    EXPECT_NE(m.reason().find("from 'test.robot' is nan"), std::string::npos) << m.reason();
    // The mode is decided in the callback of the sample that broke the limit (measured here,
    // not asserted: the host's stalls are in it).
    std::cout << "ESTOP decided " << 1e-6 * static_cast<double>(m.header().stamp_acquired_ns() - sent)
              << " ms after the NaN sample was published\n";
    EXPECT_GE(m.header().stamp_acquired_ns(), sent);
  }
  // Clean samples for 1 s more: ESTOP never resumes by itself.
  const std::size_t after = log_.size();
  Stream(1000ms);
  EXPECT_FALSE(log_.Find(idl::MODE_TRACKING, after));
  EXPECT_TRUE(log_.Find(idl::MODE_ESTOP, after)) << "the periodic publication repeats ESTOP";
}

TEST_F(SafetyMonitorOverDds, AStaleSampleRetractsAndTheStreamRecovers) {
  Start(kDomainStale);
  ASSERT_TRUE(StreamUntil(idl::MODE_TRACKING, 0, 15s)) << monitor_->AllOutput();
  const std::size_t before = log_.size();
  Publish(-0.01, 2.0);  // acquired 2 s ago
  const auto retract = StreamUntil(idl::MODE_RETRACT, before, 5s);
  ASSERT_TRUE(retract) << monitor_->AllOutput();
  {
    std::lock_guard<std::mutex> lock(log_.mutex);
    EXPECT_NE(log_.modes[*retract].reason().find("robot/state: stale sample"), std::string::npos)
        << log_.modes[*retract].reason();
  }
  // recovery_s = 0.3 of clean samples: TRACKING again.
  EXPECT_TRUE(StreamUntil(idl::MODE_TRACKING, *retract, 5s)) << monitor_->AllOutput();
}

}  // namespace
}  // namespace beatsync
