// Judging a drill from its recording: for each action, what the safety monitor did and how
// fast, where the tool was against the tissue, the standby's takeover, the recovery after a
// restart; over the run, the samples lost by the writers that survived. Pure: the recording
// and what was done in; the criteria out.
#pragma once

#include <limits>
#include <optional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "beatsync/drill/script.hpp"
#include "beatsync/recorder/run_report.hpp"

namespace beatsync::drill {

// An action as it was done (the launcher's record, in run time).
struct DoneStep {
  double t_s = 0;
  std::string action;  // kill, term, stop, cont, restart; or a fault the node did (DrillStep::IsFault)
  std::string node;
  std::string error;   // why it could not be done (empty: done)
  std::string topic;       // silence: its topic
  double duration_s = 0;   // a fault's duration (arrhythmia 0: to the end), s
  double step_ms = 0;      // clock_step: the step, ms
  int percent = 0;         // link_loss: packets dropped each way, %
  int delay_ms = 0;        // link_delay: the delay and its jitter, ms
  int jitter_ms = 0;
};

// What the judge knows of the system beyond the recording.
struct SystemFacts {
  double control_period_s = 0.01;
  double tracking_start_s = 5.0;
  std::set<std::string> watched;           // the topics the safety monitor watches
  std::map<std::string, double> line_s;    // its ride-through line per watched topic, s
  std::map<std::string, double> deadline_s;  // each watched topic's DDS deadline (its reader profile), s
  std::map<std::string, std::string> standby;  // node -> the node that takes over its work
  double safety_mode_silence_s = 0.25;     // the robot retracts on its own when safety/mode is silent this long
  double max_future_s = 0.005;             // the monitor's tolerance for a stamp after its now, s
  double max_coast_s = 0.3;                // the predictor's predictions are valid this long after the last valid us/poi, s
  // The bench's tracking error on the same scenario, seed and method (bench::RunTrackLikeTheLiveRun):
  // the clean-link reference a link loss is judged against (empty: none run).
  std::vector<double> bench_t_s, bench_error_mm;
};

// The safety monitor's lines from its config file (config/components/safety_monitor.yaml).
void ReadMonitorLines(const std::string& monitor_config_path, SystemFacts* facts);
// The predictor's coast limit from its config file (config/components/motion_predictor.yaml).
void ReadPredictorCoast(const std::string& predictor_config_path, SystemFacts* facts);

struct Criterion {
  std::string step;  // "kill controller-primary at 12.00 s", or "run"
  std::string name;  // detection, mode_published, tissue, takeover, command_jump, takeover_error, mode_kept, recovery, loss
  bool pass = false;
  double value = std::numeric_limits<double>::quiet_NaN();
  double limit = std::numeric_limits<double>::quiet_NaN();
  std::string unit;
  std::string detail;
  bool in_host_stall = false;  // failed within stall_margin_s of a measured host stall: reported apart
};

struct DrillVerdict {
  bool pass = false;  // every criterion passed, or failed only inside a measured host stall
  std::vector<Criterion> criteria;
  recorder::RunReport run;
  int failed() const;
  int failed_in_host_stalls() const;
};

DrillVerdict JudgeDrill(const std::string& recording, const std::vector<DoneStep>& steps, const DrillCriteria& criteria,
                        const SystemFacts& facts);

// The report: the verdict, one line per criterion, the mode changes and the run's figures.
std::string FormatMarkdown(const DrillScript& script, const std::vector<DoneStep>& steps, const DrillVerdict& verdict);

}  // namespace beatsync::drill
