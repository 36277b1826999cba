#include "beatsync/common/host_stall_probe.hpp"

#include <pthread.h>
#include <sched.h>

#include <cerrno>
#include <cstring>
#include <future>

#include <spdlog/fmt/fmt.h>

namespace beatsync {

std::optional<std::int64_t> StallDetector::OnWake(std::int64_t woke_ns) {
  ++wakeups_;
  const std::int64_t late = woke_ns - due_ns_;
  if (late > max_late_ns_) max_late_ns_ = late;
  std::optional<std::int64_t> stall;
  if (late > threshold_ns_) stall = late;
  due_ns_ += period_ns_;
  if (due_ns_ <= woke_ns) due_ns_ = woke_ns + period_ns_;  // skip the slots the stall swallowed
  return stall;
}

HostStallProbe::HostStallProbe(Clock& clock, HostStallProbeOptions options, OnStall on_stall)
    : clock_(clock), options_(options), on_stall_(std::move(on_stall)) {
  std::promise<std::string> started;
  auto described = started.get_future();
  thread_ = std::thread([this, &started] {
    std::string where;
    if (options_.cpu >= 0) {
      cpu_set_t set;
      CPU_ZERO(&set);
      CPU_SET(options_.cpu, &set);
      const int rc = pthread_setaffinity_np(pthread_self(), sizeof set, &set);
      where = rc == 0 ? fmt::format("CPU {}, ", options_.cpu) : fmt::format("CPU {} refused ({}), ", options_.cpu, std::strerror(rc));
    }
    std::string how = "the caller's scheduling";
    if (options_.priority > 0) {
      sched_param p{};
      p.sched_priority = options_.priority;
      const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
      how = rc == 0 ? fmt::format("SCHED_FIFO {}", options_.priority)
                    : fmt::format("normal scheduling (SCHED_FIFO {} refused: {}; stalls include scheduling delay)",
                                  options_.priority, std::strerror(rc));
    }
    started.set_value(fmt::format("{}{}, every {:g} ms, stall > {:g} ms", where, how, options_.period_s * 1e3,
                                  options_.threshold_s * 1e3));
    Loop();
  });
  description_ = described.get();
}

HostStallProbe::~HostStallProbe() { Stop(); }

std::vector<int> AllowedCpus() {
  std::vector<int> cpus;
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0)
    for (int c = 0; c < CPU_SETSIZE; ++c)
      if (CPU_ISSET(c, &set)) cpus.push_back(c);
  return cpus;
}

void HostStallProbe::Stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void HostStallProbe::Loop() {
  const auto period_ns = static_cast<std::int64_t>(options_.period_s * 1e9);
  StallDetector detector(period_ns, static_cast<std::int64_t>(options_.threshold_s * 1e9));
  detector.Start(clock_.SteadyNowNs() + period_ns);
  while (!stop_.load(std::memory_order_relaxed)) {
    const std::int64_t due = detector.due_ns();
    clock_.SleepUntilSteadyNs(due);
    const std::int64_t woke = clock_.SteadyNowNs();
    const std::int64_t system_now = clock_.SystemNowNs();
    const auto stall = detector.OnWake(woke);
    wakeups_ = detector.wakeups();
    max_late_ns_ = detector.max_late_ns();
    if (stall && on_stall_) on_stall_({system_now - (woke - due), *stall / 1e6, options_.cpu});
  }
}

}  // namespace beatsync
