// Sees the host freeze: a thread at a high SCHED_FIFO priority that wakes every millisecond
// and reports each wake-up later than a threshold. When a thread above every node's priority
// wakes 15 ms late, the whole machine (the hypervisor, the kernel) stalled, not the nodes; the
// recorder writes these stalls beside the deadline misses so the report can tell them apart.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "beatsync/common/clock.hpp"

namespace beatsync {

struct HostStallProbeOptions {
  double period_s = 0.001;     // wake-up period, s
  double threshold_s = 0.005;  // a wake-up this much after its slot is a stall, s
  int priority = 90;           // SCHED_FIFO priority of the probe thread (0: the caller's scheduling)
  int cpu = -1;                // pin the probe to this CPU (-1: anywhere); a VM can freeze one vCPU alone
};

struct HostStall {
  std::int64_t due_system_ns = 0;  // when the wake-up was due (system clock)
  double late_ms = 0;              // how late it came
  int cpu = -1;                    // the CPU the probe is pinned to (-1: not pinned)
};

// The CPUs this process may run on (one probe each sees a stall of any of them).
std::vector<int> AllowedCpus();

// The pure part: one wake-up at a time. A stall spanning many slots is reported once; the
// slots it swallowed are skipped, not reported as a train of smaller stalls.
class StallDetector {
 public:
  StallDetector(std::int64_t period_ns, std::int64_t threshold_ns) : period_ns_(period_ns), threshold_ns_(threshold_ns) {}
  // The next slot's steady time, given the first one.
  void Start(std::int64_t first_due_ns) { due_ns_ = first_due_ns; }
  std::int64_t due_ns() const { return due_ns_; }
  // The thread woke at woke_ns for slot due_ns(): the stall if late, and the next slot.
  std::optional<std::int64_t> OnWake(std::int64_t woke_ns);
  std::uint64_t wakeups() const { return wakeups_; }
  std::int64_t max_late_ns() const { return max_late_ns_; }

 private:
  std::int64_t period_ns_, threshold_ns_;
  std::int64_t due_ns_ = 0;
  std::uint64_t wakeups_ = 0;
  std::int64_t max_late_ns_ = 0;
};

class HostStallProbe {
 public:
  using OnStall = std::function<void(const HostStall&)>;
  // Starts the probe thread; on_stall runs on it (keep it short: enqueue, do not block).
  HostStallProbe(Clock& clock, HostStallProbeOptions options, OnStall on_stall);
  ~HostStallProbe();
  HostStallProbe(const HostStallProbe&) = delete;
  HostStallProbe& operator=(const HostStallProbe&) = delete;
  void Stop();
  // What the probe runs at, e.g. "SCHED_FIFO 90, 1 ms, stall > 5 ms" (or why not FIFO).
  const std::string& description() const { return description_; }
  std::uint64_t wakeups() const { return wakeups_.load(); }
  double max_late_ms() const { return max_late_ns_.load() / 1e6; }

 private:
  void Loop();
  Clock& clock_;
  HostStallProbeOptions options_;
  OnStall on_stall_;
  std::string description_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> wakeups_{0};
  std::atomic<std::int64_t> max_late_ns_{0};
  std::thread thread_;
};

}  // namespace beatsync
