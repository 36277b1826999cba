// A failover drill: the scenario and manifest the live system runs, the timed actions on its
// nodes, and the thresholds its judgement uses (deploy/drills/*.yaml, beatsync-drill).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "beatsync/common/config.hpp"

namespace beatsync::drill {

// A timed action: a signal or a restart (the launcher does it), a fault the node does to
// itself, started with --faults (beatsync/common/fault_injection.hpp): silence, block_writes, clock_step,
// freeze_frames, corrupt_frames, arrhythmia; or a fault of the cart link between the two
// carts' namespaces (the drill does it, deploy/netns/two-carts.sh): link_loss, link_partition,
// link_delay (where the kernel has tc netem; else the step is reported as skipped).
struct DrillStep {
  double at_s = 0;     // run time (from the epoch), s
  std::string action;  // kill, term, stop, cont, restart; silence, block_writes, clock_step, freeze_frames, corrupt_frames, arrhythmia;
                       // link_loss, link_partition, link_delay
  std::string node;    // a node of the manifest (none for a link fault)
  std::string topic;          // silence: the node's topic whose writes are dropped; block_writes: whose writes wait (empty: all)
  double duration_s = 0;      // silence, block_writes, freeze_frames, corrupt_frames, arrhythmia (0: to the end), link faults: how long, s
  int percent = 0;            // link_loss: packets dropped each way, %
  int delay_ms = 0;           // link_delay: every packet delayed this much each way, ms
  int jitter_ms = 0;          // link_delay: ... give or take this, ms
  double step_ms = 0;         // clock_step: the node's system clock steps by this, ms
  std::string corruption = "noise";  // corrupt_frames: noise or truncate
  std::string record;         // arrhythmia: WFDB record, path without extension (relative: from the script's folder)
  double record_from_s = 0;   // arrhythmia: where in the record the episode starts, s
  bool IsFault() const;       // a fault the node does itself (not the launcher's)
  bool IsLinkFault() const;   // a fault of the cart link (the drill's)
  static void Describe(config::Schema<DrillStep>& s);
};

struct DrillCriteria {
  double detection_extra_s = 0.0;    // a lost stream is detected within the monitor's line for it plus its DDS deadline plus this, s
  double mode_publish_ms = 20.0;     // the new mode reaches the recorder within this of the monitor's decision, ms
  double tissue_margin_mm = 0.0;     // the tool never past the true POI by more than this, mm
  std::int64_t max_lost_samples = 0; // samples lost per surviving writer
  double recovery_s = 10.0;          // after a restart: TRACKING again within this, s
  double takeover_periods = 3.0;     // a standby's commands reach the robot within this many control periods of the owner's end
  double command_jump_factor = 1.0;  // a takeover's command step within this x the law's largest step in the 10 s before
  double takeover_error_factor = 2.0;  // the tracking error in the 1 s after a takeover within this x its p99 in the 10 s before
  double judge_window_s = 5.0;       // an action's effects are judged this long after it (or to the next action), s
  double stall_margin_s = 0.1;       // a timing miss this close to a measured host stall is reported apart, s
  double rhythm_detect_s = 5.0;      // an arrhythmia episode puts the monitor in FEEDBACK_ONLY within this of its start, s
  double rhythm_recovery_s = 30.0;   // ... and TRACKING is back within this of its end (the recovery beats), s
  double coast_slack_periods = 5.0;  // the predictor's predictions turn invalid within max_coast_s plus this many control periods
  double link_detection_extra_s = 0.02;  // a partition: the monitor leaves TRACKING within the cut streams' shortest DDS deadline plus this, s
  double link_recovery_s = 5.0;      // TRACKING again within this of the link's return, s
  int loss_judged_percent = 1;       // a link loss up to this % is judged on tracking too; above, on safety alone
  double loss_error_factor = 1.1;    // ... the tracking MAE during it within this x the bench's (same scenario, seed, method) over it
  static void Describe(config::Schema<DrillCriteria>& s);
};

struct DrillScript {
  std::string name;
  std::string description;
  std::string scenario = "bowthorpe2016-us";  // config/scenarios/NAME.yaml
  std::int64_t seed = -1;                     // -1: the scenario's
  std::vector<std::string> scenario_sets;     // scenario overrides, path=value (the simulator's --scenario-set)
  double duration_s = 25.0;                   // run time, s
  std::string manifest = "single-host";       // deploy/manifests/NAME.yaml, or a path
  std::vector<std::string> manifests;         // several run as one, instead of manifest (the two carts)
  bool two_carts_netns = false;               // each cart's nodes in its network namespace (deploy/netns/two-carts.sh)
  std::vector<DrillStep> steps;
  DrillCriteria criteria;
  static void Describe(config::Schema<DrillScript>& s);
};

}  // namespace beatsync::drill
