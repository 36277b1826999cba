// What a recording says about the run (no DDS): the tracking error from the truth and the
// robot (the bench's metrics, the bench's definition: (tool - POI) - surgeon offset), the
// latency of each stage of the pipeline from the stamps, the one-way DDS latency to the
// recorder per topic, deadline misses and samples lost per topic, CPU per node.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "beatsync/common/stats.hpp"

namespace beatsync::recorder {

struct ReportOptions {
  double tracking_start_s = 5.0;  // tracking error from this run time (the bench's warm-up)
  double end_s = 0.0;             // ... to this run time (0: the end of the recording)
  double stall_margin_s = 0.1;    // a deadline miss this close to a host stall is the stall's
  double max_truth_gap_s = 0.05;  // a robot state farther than this from sim/truth's samples has no known error
};

struct HopLatency {
  std::string hop;       // imaging, predictor, controller, robot
  std::string measures;  // what the interval spans
  Summary ms;            // milliseconds
  std::vector<double> samples_ms;  // each interval, ms, in the recording's order (to pool runs)
};

struct TopicSummary {
  std::string topic;
  std::int64_t samples = 0;
  double rate_hz = 0;
  std::int64_t lost = 0;             // by sequence number, per writer (-1: not countable)
  std::int64_t deadline_misses = 0;  // the recorder's reader, from the run's start (t = 0)
  std::int64_t deadline_misses_before_start = 0;  // ... before it, while the nodes start and match
  std::int64_t deadline_misses_in_host_stalls = 0;  // of those, within stall_margin_s of a host stall
  Summary transport_ms;              // recorder reception - writer's stamp_published
};

struct NodeCpu {
  std::string node;
  double mean_percent = 0, max_percent = 0;
  std::int64_t max_rss_kb = 0;
};

struct SafetyChange {
  double t_s = 0;
  std::string mode, reason;
};

// A security/event sample: a refusal the safety monitor published (an unauthorised writer of
// robot/command, a participant whose authentication failed).
struct SecurityEventSeen {
  double t_s = 0;  // published, run time
  std::string source, kind, topic, detail;
};

struct HostStallSeen {
  double t_s = 0;   // when the probe's wake-up was due, run time
  double ms = 0;    // how late it came
};

struct RunReport {
  std::string path;
  std::map<std::string, std::string> run;  // the run table (epoch_ns, scenario, seed, ...)
  std::int64_t epoch_ns = 0;
  double first_s = 0, last_s = 0;          // the robot's first and last state, run time
  double window_start_s = 0, window_end_s = 0;
  ErrorMetrics tracking;                   // mm
  ErrorMetrics tracking_following;         // mm, the states in which the robot was neither retracting, holding nor approaching
  std::vector<double> error_t_s, error_mm; // the trace the metrics come from
  std::vector<double> past_mm;             // ... and tool - true POI there, mm (> 0: beyond the tissue surface)
  std::vector<bool> error_retracting;      // ... and whether the robot was retracting there
  std::vector<bool> error_approaching;     // ... or the law closing in after a re-engagement (approaching_states)
  std::vector<bool> error_holding;         // ... or the robot holding the tool itself (holding_states)
  // The furthest the tool came past the true POI in the window (tool - POI, mm; above 0 is
  // beyond the tissue surface), and when.
  double max_past_tissue_mm = -1e300, max_past_tissue_t_s = 0;
  std::vector<HopLatency> hops;
  std::vector<TopicSummary> topics;
  std::int64_t samples_lost = 0;
  std::vector<NodeCpu> cpu;
  std::vector<SafetyChange> safety;
  // Per host other than the recorder's: the median of the recorder's estimates of its clock
  // against the recorder's (ns; every other stamp above is corrected by them), and how many.
  std::map<std::string, std::pair<std::int64_t, std::size_t>> clock_offsets;
  int retracting_states = 0;               // robot/state samples with retracting set in the window
  // ... and under a command the law computed short of the reference, closing in after the robot
  // re-engaged the tool (robot/command's approach_standoff_m > 0: controller/approach.hpp)
  int approaching_states = 0;
  // ... and under no controller's command, not retracting: the robot holding the tool itself
  // (before the first engagement, or after a retraction until a controller's command comes),
  // its command_source not a writer of robot/command
  int holding_states = 0;
  // Whose commands the robot applied: robot/state samples (the whole recording) per
  // command_source, the robot's own ("robot": holding or retracting) among them.
  std::map<std::string, std::int64_t> command_sources;
  std::vector<SecurityEventSeen> security_events;  // the whole recording, in order
  int states_without_truth = 0;            // robot states in the window left out: no sim/truth around them
  std::string host_probe;                  // how the recorder's stall probe ran ("": no probe)
  std::vector<HostStallSeen> host_stalls;  // the whole recording
  double stall_margin_s = 0;               // ReportOptions::stall_margin_s
  // The safety monitor's retractions (TRACKING -> RETRACT), and of those, the ones within
  // stall_margin_s of a host stall: its answer to the machine freezing.
  int safety_retractions = 0;
  int safety_retractions_in_host_stalls = 0;
  // Deadline misses (all topics) not within stall_margin_s of a host stall.
  std::int64_t deadline_misses_unexplained() const {
    std::int64_t n = 0;
    for (const auto& t : topics) n += t.deadline_misses - t.deadline_misses_in_host_stalls;
    return n;
  }
};

// Throws InputError naming the file and the table if the recording lacks what it needs.
RunReport AnalyseRecording(const std::string& path, const ReportOptions& options);

// The report as text tables.
std::string FormatReport(const RunReport& report);

}  // namespace beatsync::recorder
