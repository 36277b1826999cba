// Two real processes over DDS: samples flow; SIGSTOP of the publisher raises deadline-missed
// at the subscriber within two deadlines; SIGKILL raises liveliness lost.
#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "beatsync/common/clock.hpp"
#include "beatsync/common/realtime_start.hpp"
#include "test_support.hpp"

namespace beatsync {
namespace {

using namespace std::chrono_literals;
using testing::NodeProcess;

// One domain per test: ctest runs these tests side by side.
constexpr int kDomainPair = 150;
constexpr int kDomainBadConfig = 173;
constexpr int kDomainMissingProfile = 174;
constexpr int kDomainRaise = 197;
constexpr std::int64_t kDeadlineNs = 20 * kNsPerMs;  // config/dds/streams.xml, profile "ping"
constexpr std::int64_t kLeaseNs = 100 * kNsPerMs;

class PingPair : public ::testing::Test {
 protected:
  void TearDown() override { testing::CleanSharedMemory(); }
  std::vector<std::pair<std::string, std::string>> Env(int domain) const {
    return {{"BEATSYNC_DOMAIN", std::to_string(domain)}, {"BEATSYNC_CONFIG_DIR", testing::ConfigDir()}};
  }
};

TEST_F(PingPair, DeadlineOnStopAndLivelinessOnKill) {
  RealClock clock;
  // At a real-time priority, as the manifests run every node: the bounds below are about DDS's
  // deadline and lease, not about the other tests ctest runs beside this one on two cores.
  NodeProcess sub("beatsync-ping",
                  {"sub", "--events", "--name", "ping.sub", "--set", "report_period_s=0.1", "--rt-priority", "30"}, Env(kDomainPair));
  NodeProcess pub("beatsync-ping", {"pub", "--name", "ping.pub", "--rt-priority", "30"}, Env(kDomainPair));

  // (a) samples arrive.
  auto progress = sub.WaitForJson([](const nlohmann::json& j) { return j.value("received", 0) >= 50; }, 15s);
  ASSERT_TRUE(progress.has_value()) << sub.AllOutput() << pub.AllOutput();

  // (b) freeze the publisher: deadline missed within two deadlines.
  const std::int64_t t_stop = clock.SteadyNowNs();
  ASSERT_TRUE(pub.process().Signal(SIGSTOP));
  auto missed = sub.WaitForJson(
      [&](const nlohmann::json& j) {
        return j.value("event", "") == "deadline_missed" && j.value("steady_ns", std::int64_t{0}) >= t_stop;
      },
      2s);
  ASSERT_TRUE(missed.has_value()) << sub.AllOutput();
  const std::int64_t delay = (*missed)["steady_ns"].get<std::int64_t>() - t_stop;
  EXPECT_LE(delay, 2 * kDeadlineNs) << "deadline missed " << delay / 1e6 << " ms after SIGSTOP";
  RecordProperty("deadline_missed_after_stop_ms", std::to_string(delay / 1e6));

  // Thaw: samples flow again.
  ASSERT_TRUE(pub.process().Signal(SIGCONT));
  const std::uint64_t before = (*progress)["received"].get<std::uint64_t>();
  ASSERT_TRUE(sub.WaitForJson([&](const nlohmann::json& j) { return j.value("received", std::uint64_t{0}) > before + 50; }, 10s))
      << sub.AllOutput();

  // (c) kill it: liveliness lost.
  const std::int64_t t_kill = clock.SteadyNowNs();
  ASSERT_TRUE(pub.process().Signal(SIGKILL));
  auto lost = sub.WaitForJson(
      [&](const nlohmann::json& j) {
        return j.value("event", "") == "liveliness_lost" && j.value("steady_ns", std::int64_t{0}) >= t_kill;
      },
      5s);
  ASSERT_TRUE(lost.has_value()) << sub.AllOutput();
  const std::int64_t lost_delay = (*lost)["steady_ns"].get<std::int64_t>() - t_kill;
  EXPECT_LE(lost_delay, 10 * kLeaseNs) << "liveliness lost " << lost_delay / 1e6 << " ms after SIGKILL";
  RecordProperty("liveliness_lost_after_kill_ms", std::to_string(lost_delay / 1e6));
  EXPECT_EQ((*lost)["alive"].get<int>(), 0);

  // The subscriber shuts down cleanly and reports what it measured.
  ExitStatus st = sub.Stop();
  EXPECT_TRUE(st.Success()) << st.Describe() << sub.AllOutput();
  auto final_report = sub.WaitForJson([](const nlohmann::json& j) { return j.value("report", "") == "final"; }, 1s);
  ASSERT_TRUE(final_report.has_value()) << sub.AllOutput();
  EXPECT_GE((*final_report)["summary"]["received"].get<int>(), 100);
  EXPECT_GE((*final_report)["summary"]["deadline_missed"].get<int>(), 1);
  EXPECT_GE((*final_report)["summary"]["liveliness_lost"].get<int>(), 1);
}

// The real-time priority of every thread of `pid` that runs kRealTimePolicy (proc(5):
// rt_priority is field 40 of /proc/PID/task/TID/stat, policy field 41).
std::vector<int> RtPriorities(int pid) {
  std::vector<int> out;
  for (const auto& task : std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/task")) {
    std::ifstream in(task.path() / "stat");
    std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream fields(stat.substr(close + 2));  // from field 3 on
    std::vector<std::string> f((std::istream_iterator<std::string>(fields)), std::istream_iterator<std::string>());
    if (f.size() < 39) continue;
    if (std::stoi(f[41 - 3]) == kRealTimePolicy) out.push_back(std::stoi(f[40 - 3]));
  }
  return out;
}

// A real-time node starts its threads at kStartRtPriority and raises every one of them to its
// own priority once its endpoints stop matching (beatsync/common/realtime_start.hpp).
TEST_F(PingPair, ARealTimeNodeRaisesEveryThreadToItsPriorityOnceItsDiscoverySettles) {
  NodeProcess sub("beatsync-ping", {"sub", "--events", "--name", "ping.sub", "--set", "report_period_s=0.1", "--rt-priority", "30"},
                  Env(kDomainRaise));
  NodeProcess pub("beatsync-ping", {"pub", "--name", "ping.pub", "--rt-priority", "31"}, Env(kDomainRaise));
  for (auto* node : {&sub, &pub}) {
    const auto started = node->WaitForLogLine(
        [](const std::string& l) { return l.find("real-time scheduling") != std::string::npos; }, 10s);
    ASSERT_TRUE(started.has_value()) << node->AllOutput();
    if (started->find("cannot use SCHED_RR") != std::string::npos) GTEST_SKIP() << *started;
    EXPECT_NE(started->find("from 1 until its discovery settles"), std::string::npos) << *started;
  }
  for (auto [node, priority] : {std::pair{&sub, 30}, std::pair{&pub, 31}}) {
    const auto raised = node->WaitForLogLine(
        [](const std::string& l) { return l.find("threads raised from SCHED_RR 1 to") != std::string::npos; }, 15s);
    ASSERT_TRUE(raised.has_value()) << node->AllOutput();
    // The pair matched each other, so the raise waited for that, not for the latest time.
    EXPECT_NE(raised->find("discovery quiet for"), std::string::npos) << *raised;
    const std::vector<int> threads = RtPriorities(node->process().pid());
    ASSERT_GE(threads.size(), 3u) << "the main thread and Fast DDS's";
    for (int p : threads) EXPECT_EQ(p, priority) << "a thread left at SCHED_RR " << p << " in " << *raised;
  }
  // Raised, the pair still talks.
  ASSERT_TRUE(sub.WaitForJson([](const nlohmann::json& j) { return j.value("received", 0) >= 20; }, 10s))
      << sub.AllOutput();
  EXPECT_TRUE(sub.Stop().Success());
  EXPECT_TRUE(pub.Stop().Success());
}

TEST_F(PingPair, BadConfigIsOneClearLineAndExitCode2) {
  NodeProcess pub("beatsync-ping", {"pub", "--set", "rate_hz=-5"}, Env(kDomainBadConfig));
  auto st = pub.WaitExit(10s);
  ASSERT_TRUE(st.has_value());
  EXPECT_TRUE(st->exited);
  EXPECT_EQ(st->code, 2);
  ASSERT_FALSE(pub.stderr_lines().empty());
  const std::string& line = pub.stderr_lines().back();
  EXPECT_NE(line.find("rate_hz"), std::string::npos) << line;
  EXPECT_NE(line.find("must be in"), std::string::npos) << line;
}

TEST_F(PingPair, MissingDdsProfileIsAClearError) {
  NodeProcess pub("beatsync-ping", {"pub", "--dds-profile", "nowhere"}, Env(kDomainMissingProfile));
  auto st = pub.WaitExit(10s);
  ASSERT_TRUE(st.has_value());
  EXPECT_EQ(st->code, 2);
  EXPECT_NE(pub.AllOutput().find("nowhere"), std::string::npos) << pub.AllOutput();
}

}  // namespace
}  // namespace beatsync
