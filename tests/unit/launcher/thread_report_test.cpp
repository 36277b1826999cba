// The hang report's reading of /proc (thread_report.hpp): proc(5)'s stat line, including a
// thread name with spaces and parentheses, and a report of a real process that names its
// threads, their scheduling and, asked for, where they wait.
#include "beatsync/launcher/thread_report.hpp"

#include <gtest/gtest.h>
#include <pthread.h>
#include <unistd.h>

#include <atomic>
#include <thread>

#include "beatsync/common/process.hpp"
#include "test_support.hpp"

namespace beatsync::launch {
namespace {

// A real line of /proc/PID/task/TID/stat (a Fast DDS thread at SCHED_FIFO 38 on CPU 1), its
// name changed to one with a space and a parenthesis.
const std::string kFifoLine =
    "4242 (dds.shm (7)) S 4200 4200 4200 0 -1 4194368 1053 0 0 0 317 129 0 0 -39 0 24 0 "
    "16523 1107836928 18954 18446744073709551615 1 1 0 0 0 0 0 4096 17635 0 0 0 -1 1 38 1 0 0 0 0 0 0 0 0 0 0 0 0";

TEST(ThreadReport, AStatLineGivesTheThreadsStateCpuAndScheduling) {
  const auto s = ParseTaskStat(kFifoLine);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->tid, 4242);
  EXPECT_EQ(s->name, "dds.shm (7)");
  EXPECT_EQ(s->state, 'S');
  EXPECT_EQ(s->cpu_ticks, 317 + 129);
  EXPECT_EQ(s->processor, 1);
  EXPECT_EQ(s->rt_priority, 38);
  EXPECT_EQ(s->policy, 1);
}

TEST(ThreadReport, WhatIsNotAStatLineIsRefused) {
  EXPECT_FALSE(ParseTaskStat("").has_value());
  EXPECT_FALSE(ParseTaskStat("4242 (cut short) S 1 2 3").has_value());
  EXPECT_FALSE(ParseTaskStat("no pid (x) S" + std::string(200, ' ')).has_value());
  EXPECT_FALSE(ParseTaskStat(kFifoLine.substr(0, kFifoLine.find(')'))).has_value());
}

TEST(ThreadReport, ThisProcessesThreadsAreReadByName) {
  std::atomic<bool> stop{false};
  std::thread named([&] {
    pthread_setname_np(pthread_self(), "report-test");
    while (!stop) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const auto threads = ReadThreads(static_cast<int>(getpid()));
  const std::string text = DescribeThreads({{"this-test", static_cast<int>(getpid()), false}}, std::chrono::milliseconds(100));
  stop = true;
  named.join();
  bool found = false;
  for (const auto& t : threads) found = found || t.name == "report-test";
  EXPECT_TRUE(found);
  EXPECT_GE(threads.size(), 2u);
  EXPECT_NE(text.find("report-test"), std::string::npos) << text;
  EXPECT_NE(text.find("this-test"), std::string::npos) << text;
  EXPECT_NE(text.find("OTHER"), std::string::npos) << text;  // normal scheduling, said as such
  EXPECT_EQ(text.find("stacks of"), std::string::npos) << text;  // not asked for
  EXPECT_TRUE(ReadThreads(0).empty());
}

TEST(ThreadReport, TheStacksOfAWaitingProcessShowWhereItWaits) {
  SpawnOptions o;
  o.executable = "sleep";
  o.args = {"30"};
  auto child = ChildProcess::Spawn(o);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const std::string text =
      DescribeThreads({{"sleeper", static_cast<int>(child->pid()), true}}, std::chrono::milliseconds(50));
  child->Stop(std::chrono::milliseconds(0));
  EXPECT_NE(text.find("stacks of sleeper"), std::string::npos) << text;
  EXPECT_NE(text.find("kernel stack"), std::string::npos) << text;
  if (FindExecutable("gdb").empty()) {
    EXPECT_NE(text.find("gdb is not installed"), std::string::npos) << text;
  } else {
    // sleep(1) waits in clock_nanosleep (or nanosleep), by gdb's reading of its stack.
    EXPECT_NE(text.find("nanosleep"), std::string::npos) << text;
  }
}

// The tests' HangWatch (test_support.hpp) reports with DescribeThreads: a watched part that
// does not end aborts the process with the stacks of its threads, here one that sleeps.
TEST(ThreadReport, AHangWatchThatRunsOutAbortsWithTheStacksOfTheTestsThreads) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  std::string report = "HangWatch: the sleeping part did not end within 200 ms(.|\n)*stacks of test(.|\n)*kernel stack";
  if (!FindExecutable("gdb").empty()) report += "(.|\n)*nanosleep";  // gdb's reading of the sleeper
  EXPECT_DEATH(
      {
        const testing::HangWatch watch("the sleeping part", std::chrono::milliseconds(200));
        std::this_thread::sleep_for(std::chrono::seconds(120));
      },
      report);
  const auto t0 = std::chrono::steady_clock::now();
  { const testing::HangWatch watch("a quick part", std::chrono::seconds(30)); }
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(30)) << "disarmed, it does not wait";
}

}  // namespace
}  // namespace beatsync::launch
