// Fault injection for failover drills (beatsync-drill): a node started with --faults FILE does
// the file's timed faults to itself. Without --faults nothing of it is active; a normal run
// cannot reach it (no topic, no signal, no environment variable turns it on).
//
//   silence         the node's writer of `topic` drops every write for duration_s
//   clock_step      the node's system clock (every stamp it writes, its run time) steps by
//                   step_ms from at_s on; steps add up. At an at_s before the start (< 0) the
//                   node's clock disagrees from its first stamp: another host's clock
//   freeze_frames   the frames acquired for duration_s repeat the last good frame's pixels
//                   (fresh stamps: a frozen scanner image), by the node that writes us/frame
//   corrupt_frames  the frames acquired for duration_s are corrupted (corruption: noise, the
//                   frame's own pixels in random places; truncate, the pixel data cut to half)
//   block_writes    every write of the node's writer of `topic` (of all its writers when topic is
//                   empty) from at_s to at_s + duration_s is stamped, then held until the end
//                   of that time and sent late: a write that waits in Fast DDS, as one does
//                   for 1 s on the shared-memory port of a process killed holding its lock
//   arrhythmia      the simulated heart beats the record's annotated beats from record_from_s
//                   on, starting at at_s, for duration_s (0: to the end) (the simulator)
//
// FaultPlan is pure (run time in, what is active out); the node layer installs one plan per
// process (InstallNodeFaults), which RealClock and dds::Writer consult.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "beatsync/common/config.hpp"

namespace beatsync {

enum class FaultKind { kSilence, kClockStep, kFreezeFrames, kCorruptFrames, kArrhythmia, kBlockWrites };
const char* ToString(FaultKind kind);

enum class FrameCorruption { kNoise, kTruncate };

struct FaultStep {
  double at_s = 0;                  // run time the fault begins, s
  FaultKind fault = FaultKind::kSilence;  // what is done
  std::string topic;                // silence: the topic whose writes are dropped; block_writes: the topic (empty: all)
  double duration_s = 0;            // silence, block_writes, freeze_frames, corrupt_frames, arrhythmia (0: to the end): how long, s
  double step_ms = 0;               // clock_step: the step of the node's system clock, ms
  FrameCorruption corruption = FrameCorruption::kNoise;  // corrupt_frames: how
  std::string record;               // arrhythmia: WFDB record, path without extension (absolute, or from the plan's folder)
  double record_from_s = 0;         // arrhythmia: where in the record the episode starts, s
  static void Describe(config::Schema<FaultStep>& s);
  // "silence of us/poi at 12.000 s for 0.300 s", ...
  std::string Describe() const;
};

struct FaultPlan {
  std::vector<FaultStep> faults;
  static void Describe(config::Schema<FaultPlan>& s);

  // Whether writes of `topic` are dropped at run time t.
  bool Silenced(const std::string& topic, double run_s) const;
  // The run time at which a write of `topic` made at run time t may go on: t itself when no
  // block_writes holds it, else the end of the block (of the last of overlapping blocks).
  double WriteReleaseS(const std::string& topic, double run_s) const;
  // The sum of the clock steps due by run time t, ns.
  std::int64_t ClockStepNs(double run_s) const;
  // The freeze or corruption of the frame acquired at run time t (null: none).
  const FaultStep* FrameFault(double acquired_s) const;
  // The arrhythmia episode (null: none; the plan holds at most one).
  const FaultStep* Arrhythmia() const;
};

// Loads a plan; a relative record is taken from the file's folder. Throws ConfigError naming
// the file and key.
FaultPlan LoadFaultPlan(const std::string& path);

// The process's plan (StartNode installs it from --faults, with the run's epoch from
// BEATSYNC_RUN_EPOCH_NS, which it requires). Null in a normal run.
const FaultPlan* NodeFaults();
void InstallNodeFaults(const FaultPlan& plan, std::int64_t epoch_ns);
// For RealClock and dds::Writer: the clock step at a raw (unstepped) system time, and whether
// a topic's writes are dropped now (run time from the raw clock); 0 and false without a plan.
std::int64_t NodeFaultClockStepNs(std::int64_t raw_system_ns);
bool NodeFaultSilenced(const std::string& topic);
// For dds::Writer: waits out a block_writes of `topic` due now (returns at once without one).
void NodeFaultWaitOutWriteBlock(const std::string& topic);

// What the frame fault does to 8-bit grey pixels (in place): freeze copies `last_good` over
// them (when it has the same size), noise shuffles them (from `seed`), truncate halves them.
void ApplyFrameFault(const FaultStep& fault, const std::vector<std::uint8_t>& last_good, std::uint64_t seed,
                     std::vector<std::uint8_t>* pixels);

}  // namespace beatsync
