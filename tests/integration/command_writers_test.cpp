// Defence in depth on an open system (no DDS-Security): beatsync-robot and
// beatsync-safety-monitor accept robot/command only from the controllers the configuration
// names. A stranger's participant writing robot/command, even under a controller's source_id,
// moves nothing; the monitor publishes a security event and retracts.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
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

constexpr int kDomainCommandWriters = 179;
constexpr double kStrangersCurrentA = 2.5;  // what no authorised command in this test asks for

struct Seen {
  std::mutex mutex;
  std::vector<idl::RobotState> states;
  std::vector<idl::SafetyMode> modes;
  std::vector<idl::SecurityEvent> events;
};

class CommandWriters : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::vector<std::pair<std::string, std::string>> env = {
        {"BEATSYNC_DOMAIN", std::to_string(kDomainCommandWriters)}, {"BEATSYNC_CONFIG_DIR", testing::ConfigDir()}};
    monitor_ = std::make_unique<NodeProcess>(
        "beatsync-safety-monitor",
        std::vector<std::string>{"--set", "require_valid=[]", "--set", "watch=[robot/state]", "--set", "recovery_s=0.3"},
        env);
    // Following whatever commands it accepts, whatever the mode: what it accepts is the test.
    robot_ = std::make_unique<NodeProcess>(
        "beatsync-robot", std::vector<std::string>{"--system", "bowthorpe2016-us", "--set", "follow_safety_mode=false"}, env);
    observer_ = dds::Participant::Create(Options("observer"));
    states_ = std::make_unique<dds::Reader<idl::RobotStatePubSubType>>(
        *observer_, topics::kRobotState, dds::ReaderOptions<idl::RobotStatePubSubType>{"", [this](const auto& s, const auto&) {
          std::lock_guard<std::mutex> lock(seen_.mutex);
          seen_.states.push_back(s);
        }, {}});
    modes_ = std::make_unique<dds::Reader<idl::SafetyModePubSubType>>(
        *observer_, topics::kSafetyMode, dds::ReaderOptions<idl::SafetyModePubSubType>{"", [this](const auto& m, const auto&) {
          std::lock_guard<std::mutex> lock(seen_.mutex);
          seen_.modes.push_back(m);
        }, {}});
    events_ = std::make_unique<dds::Reader<idl::SecurityEventPubSubType>>(
        *observer_, topics::kSecurityEvent,
        dds::ReaderOptions<idl::SecurityEventPubSubType>{"", [this](const auto& e, const auto&) {
          std::lock_guard<std::mutex> lock(seen_.mutex);
          seen_.events.push_back(e);
        }, {}});
  }
  void TearDown() override {
    events_.reset();
    modes_.reset();
    states_.reset();
    observer_.reset();
    for (auto* p : {&robot_, &monitor_}) {
      if (*p) {
        EXPECT_TRUE((*p)->Stop().Success()) << (*p)->AllOutput();
      }
    }
    testing::CleanSharedMemory();
  }

  static dds::ParticipantOptions Options(const std::string& name) {
    return testing::TestParticipantOptions(kDomainCommandWriters, name);
  }

  // Writes robot/command at 100 Hz for `d` (or until `stop`): `current_a`, under `source_id`,
  // with the primary's ownership strength or the backup's.
  void Command(const std::string& participant_name, const std::string& source_id, double current_a,
               std::chrono::milliseconds d, bool primary_strength = true, const std::atomic<bool>* stop = nullptr) {
    auto p = dds::Participant::Create(Options(participant_name));
    dds::Writer<idl::RobotCommandPubSubType> w(
        *p, topics::kRobotCommand, clock_,
        {source_id, primary_strength ? topics::kRobotCommandPrimaryProfile : topics::kRobotCommandBackupProfile, {}});
    const auto end = std::chrono::steady_clock::now() + d;
    idl::RobotCommand c;
    c.current_a(current_a);
    c.law("test");
    while (std::chrono::steady_clock::now() < end && !(stop != nullptr && *stop)) {
      c.header().stamp_acquired_ns(clock_.SystemNowNs());
      w.Write(c);
      std::this_thread::sleep_for(10ms);
    }
  }

  bool WaitFor(const std::function<bool()>& done, std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      {
        std::lock_guard<std::mutex> lock(seen_.mutex);
        if (done()) return true;
      }
      std::this_thread::sleep_for(20ms);
    }
    std::lock_guard<std::mutex> lock(seen_.mutex);
    return done();
  }

  RealClock clock_;
  std::unique_ptr<NodeProcess> monitor_, robot_;
  std::unique_ptr<dds::Participant> observer_;
  std::unique_ptr<dds::Reader<idl::RobotStatePubSubType>> states_;
  std::unique_ptr<dds::Reader<idl::SafetyModePubSubType>> modes_;
  std::unique_ptr<dds::Reader<idl::SecurityEventPubSubType>> events_;
  Seen seen_;
};

TEST_F(CommandWriters, AStrangerUnderTheControllersNameMovesNothingAndRetracts) {
  ASSERT_TRUE(WaitFor([&] { return !seen_.modes.empty() && seen_.modes.back().mode() == idl::MODE_TRACKING; }, 15s))
      << monitor_->AllOutput();
  // The named backup controller, all along: followed.
  std::atomic<bool> stop{false};
  std::thread backup([&] { Command("controller-backup", "controller-backup", 0.0, 60s, false, &stop); });
  struct Join {
    std::atomic<bool>& stop;
    std::thread& t;
    ~Join() {
      stop = true;
      t.join();
    }
  } join{stop, backup};
  ASSERT_TRUE(WaitFor([&] {
    for (const auto& s : seen_.states)
      if (s.command_source() == "controller-backup") return true;
    return false;
  }, 5s)) << "the robot never followed the named controller\n" << robot_->AllOutput();
  std::size_t states_before;
  {
    std::lock_guard<std::mutex> lock(seen_.mutex);
    states_before = seen_.states.size();
  }
  // A stranger's participant, stronger than the backup (it owns robot/command at every
  // reader), its samples claiming to be the primary's.
  Command("intruder", "controller-primary", kStrangersCurrentA, 1500ms);
  ASSERT_TRUE(WaitFor([&] { return !seen_.events.empty(); }, 5s)) << "no security event\n" << monitor_->AllOutput();
  ASSERT_TRUE(WaitFor([&] {
    for (const auto& m : seen_.modes)
      if (m.mode() == idl::MODE_RETRACT && m.trigger() == "robot/command") return true;
    return false;
  }, 5s)) << monitor_->AllOutput();
  std::this_thread::sleep_for(200ms);  // states in flight
  std::lock_guard<std::mutex> lock(seen_.mutex);
  const idl::SecurityEvent& e = seen_.events.front();
  EXPECT_EQ(e.kind(), "unauthorised_writer");
  EXPECT_EQ(e.topic(), "robot/command");
  EXPECT_NE(e.detail().find("participant 'intruder' is not one of the writers the system names"), std::string::npos)
      << e.detail();
  for (const auto& m : seen_.modes) {
    if (m.mode() == idl::MODE_RETRACT && m.trigger() == "robot/command") {
      EXPECT_NE(m.reason().find("security: participant 'intruder'"), std::string::npos) << m.reason();
    }
  }
  int stranger_applied = 0;
  for (std::size_t i = states_before; i < seen_.states.size(); ++i)
    if (seen_.states[i].command_current_a() == kStrangersCurrentA) ++stranger_applied;
  EXPECT_EQ(stranger_applied, 0) << "robot states with the stranger's command in force";
  EXPECT_GT(seen_.states.size() - states_before, 100u) << "the robot stopped publishing";
}

}  // namespace
}  // namespace beatsync
