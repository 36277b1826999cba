// How a real-time node starts without disturbing the loop it joins.
//
// A node's first second costs about 100 ms of CPU (its participant, its endpoints and their
// discovery with every peer). At the node's own real-time priority that work preempts the
// running loop: a restarted controller (38) left gaps of 70-77 ms in the predictor's stream
// (35) and the safety monitor retracted the tool (docs/results.md, "Failover drills"). So a
// node at --rt-priority N starts every thread at kRealTimePolicy kStartRtPriority, below every
// node's loop but above ordinary processes, and raises its threads to N once its discovery
// has settled: no endpoint of it matched or unmatched for `quiet_s`, or at the latest
// `latest_s` after it started.
//
// The policy is SCHED_RR, not SCHED_FIFO. Fast DDS 2.9's writer thread (its flow controller's
// FlowControllerImpl::run) spins without sleeping while another thread of its participant
// removes a sample or holds the writer's lock. Under SCHED_FIFO a thread never yields to one of
// its own priority: two such spinners, one per core of a 2-core host, at the priority of the
// threads they waited for, held every node still starting at priority 1 for 150 s, until one
// of them was killed (docs/results.md, "The suite in ctest, run after run"). Under SCHED_RR a
// thread that runs its time slice (100 ms) goes behind the others of its priority; a thread
// that blocks, as every loop does each period, is scheduled as under SCHED_FIFO.
#pragma once

#include <optional>

namespace beatsync {

// The scheduling policy of a real-time node's threads.
inline constexpr int kRealTimePolicy = 2;  // SCHED_RR (sched.h)
// The priority a real-time node's threads start at, until the raise.
inline constexpr int kStartRtPriority = 1;

struct RealTimeRaiseOptions {
  double earliest_s = 0.3;  // never raise sooner after the start (its endpoints are being created)
  double quiet_s = 0.5;     // raise once no endpoint matched or unmatched for this long
  double latest_s = 5.0;    // raise by then whatever discovery does (a node with no peers yet)
};

// Whether to raise now: `since_start_s` after the node started, the last match or unmatch of one
// of its endpoints `since_activity_s` ago (nullopt: none yet).
bool ShouldRaiseToRealTime(const RealTimeRaiseOptions& options, double since_start_s,
                           std::optional<double> since_activity_s);

// Called by the DDS layer on every match or unmatch of one of this process's endpoints.
void NoteDiscoveryActivity();

}  // namespace beatsync
