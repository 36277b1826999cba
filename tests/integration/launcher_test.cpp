// beatsync-launch runs a manifest's nodes, prefixes their output, stops them cleanly, and
// reports a node that dies.
#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>
#include <regex>

#include "test_support.hpp"

namespace beatsync {
namespace {

using namespace std::chrono_literals;
using testing::NodeProcess;

// One domain per test (165 up): ctest runs these tests side by side, and two ping manifests in
// one domain would count each other's samples.
std::vector<std::pair<std::string, std::string>> Env(int domain) {
  return {{"BEATSYNC_DOMAIN", std::to_string(domain)}, {"BEATSYNC_CONFIG_DIR", testing::ConfigDir()}};
}

class Launcher : public ::testing::Test {
 protected:
  void TearDown() override { testing::CleanSharedMemory(); }
};

bool AnyLine(const std::vector<std::string>& lines, const std::string& a, const std::string& b = "") {
  for (const auto& l : lines)
    if (l.find(a) != std::string::npos && l.find(b) != std::string::npos) return true;
  return false;
}

TEST_F(Launcher, RunsThePingManifestForADuration) {
  NodeProcess launch("beatsync-launch", {testing::SourceDir() + "/deploy/manifests/ping.yaml", "--duration", "3"}, Env(165));
  auto st = launch.WaitExit(30s);
  ASSERT_TRUE(st.has_value()) << launch.AllOutput();
  EXPECT_TRUE(st->Success()) << st->Describe() << "\n" << launch.AllOutput();
  EXPECT_TRUE(AnyLine(launch.stdout_lines(), "[ping-sub]", "samples in")) << launch.AllOutput();
  EXPECT_TRUE(AnyLine(launch.stdout_lines(), "[ping-pub]", "published")) << launch.AllOutput();
  EXPECT_FALSE(AnyLine(launch.stderr_lines(), "died")) << launch.AllOutput();
}

TEST_F(Launcher, ReportsANodeThatDiesAndFails) {
  const std::string manifest = testing::WriteTempFile("dies.yaml", R"(name: dies
nodes:
  - name: sleeper
    executable: /bin/sleep
    args: ["30"]
    pass_name: false
  - name: quitter
    executable: /bin/sh
    args: ["-c", "echo about to fail; echo why it fails >&2; exit 7"]
    pass_name: false
)");
  NodeProcess launch("beatsync-launch", {manifest, "--duration", "20"}, Env(166));
  auto st = launch.WaitExit(30s);
  ASSERT_TRUE(st.has_value()) << launch.AllOutput();
  EXPECT_EQ(st->code, 1) << launch.AllOutput();
  EXPECT_TRUE(AnyLine(launch.stderr_lines(), "quitter died", "exit 7")) << launch.AllOutput();
  EXPECT_TRUE(AnyLine(launch.stdout_lines(), "[quitter] about to fail")) << launch.AllOutput();
  // After the outcome table, each node that did not end cleanly: its last stderr lines again.
  EXPECT_TRUE(AnyLine(launch.stderr_lines(), "quitter ended exit 7; its last 1 stderr line(s)")) << launch.AllOutput();
  EXPECT_TRUE(AnyLine(launch.stderr_lines(), "launch:   [quitter] why it fails")) << launch.AllOutput();
  EXPECT_TRUE(AnyLine(launch.stderr_lines(), "sleeper ended killed by SIGTERM and wrote nothing on stderr"))
      << launch.AllOutput();
}

// A node that crashes says so on stderr with its stack, function names included, and still
// ends by the signal (the launcher's and the tests' verdicts rest on that).
TEST_F(Launcher, ACrashingNodeReportsTheSignalAndItsStack) {
  NodeProcess ping("beatsync-ping", {"sub"}, Env(167));
  std::this_thread::sleep_for(1s);
  ASSERT_TRUE(ping.process().Signal(SIGSEGV));
  auto st = ping.WaitExit(10s);
  ASSERT_TRUE(st.has_value()) << ping.AllOutput();
  EXPECT_FALSE(st->exited) << st->Describe();
  EXPECT_EQ(st->signal, SIGSEGV) << st->Describe();
  EXPECT_TRUE(AnyLine(ping.stderr_lines(), "SIGSEGV; stack")) << ping.AllOutput();
  EXPECT_TRUE(AnyLine(ping.stderr_lines(), "beatsync-ping(main+")) << ping.AllOutput();
}

TEST_F(Launcher, SigtermStopsEveryNode) {
  NodeProcess launch("beatsync-launch", {testing::SourceDir() + "/deploy/manifests/ping.yaml"}, Env(168));
  std::this_thread::sleep_for(2s);  // let the pair start and match
  ASSERT_TRUE(launch.process().Signal(SIGTERM));
  auto st = launch.WaitExit(20s);
  ASSERT_TRUE(st.has_value()) << launch.AllOutput();
  EXPECT_TRUE(st->Success()) << st->Describe() << "\n" << launch.AllOutput();
  EXPECT_TRUE(AnyLine(launch.stderr_lines(), "ping-sub", "exit 0")) << launch.AllOutput();
  EXPECT_TRUE(AnyLine(launch.stderr_lines(), "ping-pub", "exit 0")) << launch.AllOutput();
}

// A process that has ended (gone, or a zombie nobody has reaped yet).
bool Ended(int pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  const auto close = text.rfind(')');
  return close == std::string::npos || text.compare(close + 2, 1, "Z") == 0;
}

// A launcher killed outright (SIGKILL: a test's timeout, an operator) takes its nodes with it:
// they get SIGTERM from the kernel (PR_SET_PDEATHSIG) and stop, rather than run on unseen.
TEST_F(Launcher, ItsNodesEndWhenTheLauncherIsKilled) {
  NodeProcess launch("beatsync-launch", {testing::SourceDir() + "/deploy/manifests/ping.yaml"}, Env(196));
  std::vector<int> pids;
  const std::regex started(R"(launch: started (\S+) \(pid (\d+)\))");
  while (pids.size() < 2) {
    const auto line = launch.WaitForLogLine([&](const std::string& l) { return std::regex_search(l, started); }, 10s);
    ASSERT_TRUE(line.has_value()) << launch.AllOutput();
    std::smatch m;
    std::regex_search(*line, m, started);
    pids.push_back(std::stoi(m[2]));
  }
  std::this_thread::sleep_for(1s);
  for (int pid : pids) ASSERT_FALSE(Ended(pid)) << "node pid " << pid << " ended before the launcher";
  ASSERT_TRUE(launch.process().Signal(SIGKILL));
  const auto until = std::chrono::steady_clock::now() + 10s;
  for (int pid : pids) {
    while (!Ended(pid) && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(50ms);
    EXPECT_TRUE(Ended(pid)) << "node pid " << pid << " still runs 10 s after its launcher was killed";
    if (!Ended(pid)) kill(pid, SIGKILL);
  }
}

TEST_F(Launcher, ANodeWithARunningStandbyDoesNotEndTheRun) {
  const std::string manifest = testing::WriteTempFile("standby.yaml", R"(name: standby
nodes:
  - name: primary
    executable: /bin/sh
    args: ["-c", "sleep 0.5; exit 3"]
    pass_name: false
    standby: backup
  - name: backup
    executable: /bin/sh
    args: ["-c", "trap 'exit 0' TERM; sleep 30 & wait"]
    pass_name: false
)");
  NodeProcess launch("beatsync-launch", {manifest, "--duration", "2"}, Env(169));
  auto st = launch.WaitExit(30s);
  ASSERT_TRUE(st.has_value()) << launch.AllOutput();
  EXPECT_EQ(st->code, 0) << launch.AllOutput();
  EXPECT_TRUE(AnyLine(launch.stderr_lines(), "primary died", "exit 3")) << launch.AllOutput();
  EXPECT_TRUE(AnyLine(launch.stderr_lines(), "primary's standby backup carries on")) << launch.AllOutput();
  EXPECT_FALSE(AnyLine(launch.stderr_lines(), "a required node died")) << launch.AllOutput();
}

TEST_F(Launcher, TimedActionsKillAndRestartANode) {
  const std::string manifest = testing::WriteTempFile("actions.yaml", R"(name: actions
nodes:
  - name: sleeper
    executable: /bin/sh
    args: ["-c", "trap 'exit 0' TERM; sleep 30 & wait"]
    pass_name: false
)");
  NodeProcess launch("beatsync-launch", {manifest, "--duration", "3", "--action", "1:kill:sleeper", "--action",
                                         "2:restart:sleeper", "--action", "2.5:stop:sleeper"},
                     Env(170));
  auto st = launch.WaitExit(30s);
  ASSERT_TRUE(st.has_value()) << launch.AllOutput();
  EXPECT_EQ(st->code, 0) << "a node an action ended is not a death\n" << launch.AllOutput();
  EXPECT_TRUE(AnyLine(launch.stderr_lines(), "kill sleeper")) << launch.AllOutput();
  EXPECT_TRUE(AnyLine(launch.stderr_lines(), "sleeper ended (killed by SIGKILL), as the drill's action asked")) << launch.AllOutput();
  EXPECT_TRUE(AnyLine(launch.stderr_lines(), "restarted sleeper")) << launch.AllOutput();
  EXPECT_TRUE(AnyLine(launch.stderr_lines(), "stop sleeper")) << launch.AllOutput();
  // The stopped process is continued and stopped cleanly at the end.
  EXPECT_TRUE(AnyLine(launch.stderr_lines(), "sleeper", "exit 0")) << launch.AllOutput();
}

TEST_F(Launcher, AnActionOnAnUnknownNodeIsRefusedBeforeAnythingStarts) {
  const std::string manifest = testing::WriteTempFile("unknown.yaml", R"(name: unknown
nodes:
  - name: sleeper
    executable: /bin/sleep
    args: ["30"]
    pass_name: false
)");
  NodeProcess launch("beatsync-launch", {manifest, "--duration", "3", "--action", "1:kill:nobody"}, Env(171));
  auto st = launch.WaitExit(30s);
  ASSERT_TRUE(st.has_value()) << launch.AllOutput();
  EXPECT_NE(st->code, 0);
  EXPECT_TRUE(AnyLine(launch.stderr_lines(), "node 'nobody' is not a node this run")) << launch.AllOutput();
  EXPECT_FALSE(AnyLine(launch.stderr_lines(), "started sleeper")) << launch.AllOutput();
  NodeProcess bad("beatsync-launch", {manifest, "--duration", "3", "--action", "1:explode:sleeper"}, Env(171));
  auto st2 = bad.WaitExit(30s);
  ASSERT_TRUE(st2.has_value());
  EXPECT_TRUE(AnyLine(bad.stderr_lines(), "action 'explode' must be one of kill, term, stop, cont, restart")) << bad.AllOutput();
}

TEST_F(Launcher, BadManifestNamesTheKey) {
  const std::string manifest = testing::WriteTempFile("bad.yaml", "name: bad\nnodes:\n  - name: a\n    exe: x\n");
  NodeProcess launch("beatsync-launch", {manifest}, Env(172));
  auto st = launch.WaitExit(10s);
  ASSERT_TRUE(st.has_value());
  EXPECT_EQ(st->code, 2);
  EXPECT_TRUE(AnyLine(launch.stderr_lines(), "nodes[0].exe", "unknown key")) << launch.AllOutput();
}

}  // namespace
}  // namespace beatsync
