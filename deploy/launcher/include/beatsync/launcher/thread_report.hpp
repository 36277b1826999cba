// What the threads of the nodes are doing, read from /proc, for a node that hangs in its start:
// each thread's state, scheduling and share of a CPU over a short interval (a real-time thread
// that never sleeps starves every thread below it, on a host with few cores), and where a
// thread waits (its kernel stack, and the user stacks by gdb where gdb is installed).
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace beatsync::launch {

struct ThreadSample {
  int tid = 0;
  std::string name;        // comm
  char state = '?';        // R running, S sleeping, D uninterruptible, T stopped, ...
  long long cpu_ticks = 0; // utime + stime, clock ticks
  int processor = -1;      // the CPU it last ran on
  int rt_priority = 0;     // SCHED_FIFO/RR priority (0: not real-time)
  int policy = 0;          // SCHED_OTHER 0, SCHED_FIFO 1, SCHED_RR 2, ...
};

// One line of /proc/PID/task/TID/stat (proc(5)); nullopt when it is not one.
std::optional<ThreadSample> ParseTaskStat(const std::string& line);

// The threads of `pid` now (empty: the process is gone).
std::vector<ThreadSample> ReadThreads(int pid);

struct WatchedProcess {
  std::string node;
  int pid = 0;
  bool stacks = false;  // also its kernel and user stacks (the node that hangs)
};

// A report of every thread of `processes`: two readings `interval` apart give each thread's
// CPU share; the busiest threads first. Stacks for the processes that ask for them.
std::string DescribeThreads(const std::vector<WatchedProcess>& processes, std::chrono::milliseconds interval);

}  // namespace beatsync::launch
