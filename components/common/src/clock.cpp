#include "beatsync/common/clock.hpp"

#include <cerrno>
#include <ctime>

#include "beatsync/common/fault_injection.hpp"

namespace beatsync {

namespace {
std::int64_t ReadClock(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerSecond + ts.tv_nsec;
}
}  // namespace

std::int64_t RealClock::SystemNowNs() const {
  const std::int64_t raw = ReadClock(CLOCK_REALTIME);
  return raw + NodeFaultClockStepNs(raw);  // a drill's clock step (0 in a normal run)
}

std::int64_t RealClock::SteadyNowNs() const { return ReadClock(CLOCK_MONOTONIC); }

void RealClock::SleepUntilSteadyNs(std::int64_t steady_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(steady_ns / kNsPerSecond);
  ts.tv_nsec = static_cast<long>(steady_ns % kNsPerSecond);
  // Absolute sleep: periodic loops built on it do not drift.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

void SimulatedClock::AdvanceTo(std::int64_t steady_ns) {
  std::int64_t now = steady_ns_.load();
  while (steady_ns > now && !steady_ns_.compare_exchange_weak(now, steady_ns)) {
  }
}

}  // namespace beatsync
