// How a real-time node starts without disturbing the loop it joins.
//
// A node's first second costs about 100 ms of CPU (its participant, its endpoints and their
// discovery with every peer). At the node's own SCHED_FIFO priority that work preempts the
// running loop: a restarted controller (38) left gaps of 70-77 ms in the predictor's stream
// (35) and the safety monitor retracted the tool (docs/results.md, "Failover drills"). So a
// node at --rt-priority N starts every thread at SCHED_FIFO kStartFifoPriority, below every
// node's loop but above ordinary processes, and raises its threads to N once its discovery
// has settled: no endpoint of it matched or unmatched for `quiet_s`, or at the latest
// `latest_s` after it started.
#pragma once

#include <optional>

namespace beatsync {

// The SCHED_FIFO priority a real-time node's threads start at, until the raise.
inline constexpr int kStartFifoPriority = 1;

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
