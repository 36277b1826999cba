#include "beatsync/common/fault_injection.hpp"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cerrno>
#include <ctime>
#include <filesystem>
#include <memory>
#include <random>

#include "beatsync/common/clock.hpp"

namespace beatsync {

using config::InRange;

const char* ToString(FaultKind kind) {
  switch (kind) {
    case FaultKind::kSilence: return "silence";
    case FaultKind::kClockStep: return "clock_step";
    case FaultKind::kFreezeFrames: return "freeze_frames";
    case FaultKind::kCorruptFrames: return "corrupt_frames";
    case FaultKind::kArrhythmia: return "arrhythmia";
    case FaultKind::kBlockWrites: return "block_writes";
  }
  return "?";
}

void FaultStep::Describe(config::Schema<FaultStep>& s) {
  s.Field("at_s", &FaultStep::at_s, "run time the fault begins, s (a clock_step may come before the start: a clock that disagrees from the first stamp)",
          InRange(-3600.0, 86400.0));
  s.Check("at_s", [](const FaultStep& f) -> std::string {
    return f.at_s < 0 && f.fault != FaultKind::kClockStep ? std::string("must be >= 0 for ") + ToString(f.fault) : "";
  });
  s.Enum("fault", &FaultStep::fault, "what is done",
         {{"silence", FaultKind::kSilence},
          {"clock_step", FaultKind::kClockStep},
          {"freeze_frames", FaultKind::kFreezeFrames},
          {"corrupt_frames", FaultKind::kCorruptFrames},
          {"arrhythmia", FaultKind::kArrhythmia},
          {"block_writes", FaultKind::kBlockWrites}});
  s.Field("topic", &FaultStep::topic, "silence: the topic whose writes are dropped; block_writes: the topic held (empty: all)");
  s.Field("duration_s", &FaultStep::duration_s, "how long (arrhythmia: 0 is to the end), s", InRange(0.0, 86400.0));
  s.Field("step_ms", &FaultStep::step_ms, "clock_step: the step of the node's system clock, ms", InRange(-1e7, 1e7));
  s.Enum("corruption", &FaultStep::corruption, "corrupt_frames: how",
         {{"noise", FrameCorruption::kNoise}, {"truncate", FrameCorruption::kTruncate}});
  s.Field("record", &FaultStep::record, "arrhythmia: WFDB record, path without extension");
  s.Field("record_from_s", &FaultStep::record_from_s, "arrhythmia: where in the record the episode starts, s",
          InRange(0.0, 1e6));
  s.Check("topic", [](const FaultStep& f) -> std::string {
    return f.fault == FaultKind::kSilence && f.topic.empty() ? "is required for a silence" : "";
  });
  s.Check("duration_s", [](const FaultStep& f) -> std::string {
    const bool needs = f.fault == FaultKind::kSilence || f.fault == FaultKind::kBlockWrites ||
                       f.fault == FaultKind::kFreezeFrames || f.fault == FaultKind::kCorruptFrames;
    return needs && f.duration_s <= 0 ? std::string("must be > 0 for ") + ToString(f.fault) : "";
  });
  s.Check("step_ms", [](const FaultStep& f) -> std::string {
    return f.fault == FaultKind::kClockStep && f.step_ms == 0 ? "must not be 0 for a clock_step" : "";
  });
  s.Check("record", [](const FaultStep& f) -> std::string {
    return f.fault == FaultKind::kArrhythmia && f.record.empty() ? "is required for an arrhythmia" : "";
  });
}

std::string FaultStep::Describe() const {
  char buf[400];
  switch (fault) {
    case FaultKind::kSilence:
      std::snprintf(buf, sizeof buf, "silence of %s at %.3f s for %.3f s", topic.c_str(), at_s, duration_s);
      break;
    case FaultKind::kBlockWrites:
      std::snprintf(buf, sizeof buf, "writes of %s held at %.3f s for %.3f s", topic.empty() ? "every topic" : topic.c_str(),
                    at_s, duration_s);
      break;
    case FaultKind::kClockStep: std::snprintf(buf, sizeof buf, "clock step of %+.3f ms at %.3f s", step_ms, at_s); break;
    case FaultKind::kFreezeFrames: std::snprintf(buf, sizeof buf, "frozen frames at %.3f s for %.3f s", at_s, duration_s); break;
    case FaultKind::kCorruptFrames:
      std::snprintf(buf, sizeof buf, "corrupted frames (%s) at %.3f s for %.3f s",
                    corruption == FrameCorruption::kNoise ? "noise" : "truncate", at_s, duration_s);
      break;
    case FaultKind::kArrhythmia:
      std::snprintf(buf, sizeof buf, "arrhythmia from %s at %.1f s of the record, at %.3f s for %.3f s (0: to the end)",
                    record.c_str(), record_from_s, at_s, duration_s);
      break;
  }
  return buf;
}

void FaultPlan::Describe(config::Schema<FaultPlan>& s) {
  s.List("faults", &FaultPlan::faults, "the timed faults, in any order");
  s.Check("faults", [](const FaultPlan& p) -> std::string {
    int episodes = 0;
    for (const auto& f : p.faults) episodes += f.fault == FaultKind::kArrhythmia;
    return episodes > 1 ? "at most one arrhythmia episode per plan" : "";
  });
}

bool FaultPlan::Silenced(const std::string& topic, double run_s) const {
  for (const auto& f : faults)
    if (f.fault == FaultKind::kSilence && f.topic == topic && run_s >= f.at_s && run_s < f.at_s + f.duration_s) return true;
  return false;
}

double FaultPlan::WriteReleaseS(const std::string& topic, double run_s) const {
  double release = run_s;
  // Overlapping blocks chain: a write released by one into another waits for that one too.
  for (bool extended = true; extended;) {
    extended = false;
    for (const auto& f : faults)
      if (f.fault == FaultKind::kBlockWrites && (f.topic.empty() || f.topic == topic) && release >= f.at_s &&
          release < f.at_s + f.duration_s) {
        release = f.at_s + f.duration_s;
        extended = true;
      }
  }
  return release;
}

std::int64_t FaultPlan::ClockStepNs(double run_s) const {
  double ms = 0;
  for (const auto& f : faults)
    if (f.fault == FaultKind::kClockStep && run_s >= f.at_s) ms += f.step_ms;
  return SecondsToNs(1e-3 * ms);
}

const FaultStep* FaultPlan::FrameFault(double acquired_s) const {
  for (const auto& f : faults)
    if ((f.fault == FaultKind::kFreezeFrames || f.fault == FaultKind::kCorruptFrames) && acquired_s >= f.at_s &&
        acquired_s < f.at_s + f.duration_s)
      return &f;
  return nullptr;
}

const FaultStep* FaultPlan::Arrhythmia() const {
  for (const auto& f : faults)
    if (f.fault == FaultKind::kArrhythmia) return &f;
  return nullptr;
}

FaultPlan LoadFaultPlan(const std::string& path) {
  FaultPlan plan = config::LoadFile<FaultPlan>(path);
  for (auto& f : plan.faults)
    if (!f.record.empty() && std::filesystem::path(f.record).is_relative())
      f.record = (std::filesystem::path(path).parent_path() / f.record).lexically_normal().string();
  return plan;
}

namespace {
struct InstalledFaults {
  FaultPlan plan;
  std::int64_t epoch_ns = 0;
};
// Set once, before the node starts any thread; never freed (the process's lifetime).
std::atomic<const InstalledFaults*> g_installed{nullptr};

std::int64_t RawSystemNs() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerSecond + ts.tv_nsec;
}
}  // namespace

const FaultPlan* NodeFaults() {
  const InstalledFaults* f = g_installed.load(std::memory_order_acquire);
  return f ? &f->plan : nullptr;
}

void InstallNodeFaults(const FaultPlan& plan, std::int64_t epoch_ns) {
  auto* f = new InstalledFaults{plan, epoch_ns};
  delete g_installed.exchange(f, std::memory_order_acq_rel);
}

std::int64_t NodeFaultClockStepNs(std::int64_t raw_system_ns) {
  const InstalledFaults* f = g_installed.load(std::memory_order_acquire);
  if (f == nullptr) return 0;
  return f->plan.ClockStepNs(NsToSeconds(raw_system_ns - f->epoch_ns));
}

bool NodeFaultSilenced(const std::string& topic) {
  const InstalledFaults* f = g_installed.load(std::memory_order_acquire);
  return f != nullptr && f->plan.Silenced(topic, NsToSeconds(RawSystemNs() - f->epoch_ns));
}

void NodeFaultWaitOutWriteBlock(const std::string& topic) {
  const InstalledFaults* f = g_installed.load(std::memory_order_acquire);
  if (f == nullptr) return;
  const std::int64_t now = RawSystemNs();
  const double run_s = NsToSeconds(now - f->epoch_ns);
  const double release_s = f->plan.WriteReleaseS(topic, run_s);
  if (release_s <= run_s) return;
  // Held on the raw clock, as the block is timed: a clock_step of the node does not move it.
  const std::int64_t until = f->epoch_ns + SecondsToNs(release_s);
  timespec ts{static_cast<time_t>(until / kNsPerSecond), static_cast<long>(until % kNsPerSecond)};
  while (clock_nanosleep(CLOCK_REALTIME, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

void ApplyFrameFault(const FaultStep& fault, const std::vector<std::uint8_t>& last_good, std::uint64_t seed,
                     std::vector<std::uint8_t>* pixels) {
  if (fault.fault == FaultKind::kFreezeFrames) {
    if (last_good.size() == pixels->size()) *pixels = last_good;
  } else if (fault.fault == FaultKind::kCorruptFrames) {
    if (fault.corruption == FrameCorruption::kNoise) {
      // The frame's own grey levels in random places: no black or saturated frame to give it
      // away, only the lost structure.
      std::mt19937_64 rng(seed);
      std::shuffle(pixels->begin(), pixels->end(), rng);
    } else {
      pixels->resize(pixels->size() / 2);
    }
  }
}

}  // namespace beatsync
