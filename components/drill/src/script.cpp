#include "beatsync/drill/script.hpp"

#include <algorithm>

namespace beatsync::drill {

using config::InRange;

void DrillStep::Describe(config::Schema<DrillStep>& s) {
  s.Field("at_s", &DrillStep::at_s, "run time of the action (from the epoch), s", InRange(0.0, 86400.0));
  s.Field("action", &DrillStep::action, "what is done to the node",
          config::OneOf({"kill", "term", "stop", "cont", "restart", "silence", "block_writes", "clock_step", "freeze_frames", "corrupt_frames",
                         "arrhythmia", "link_loss", "link_partition", "link_delay"}));
  s.Field("node", &DrillStep::node, "a node of the manifest (none for a link fault)");
  s.Check("node", [](const DrillStep& d) -> std::string {
    if (d.IsLinkFault()) return d.node.empty() ? "" : "a link fault has no node (got '" + d.node + "')";
    return d.node.empty() ? "is required for " + d.action : "";
  });
  s.Field("percent", &DrillStep::percent, "link_loss: packets dropped each way, %", config::IntInRange(0, 100));
  s.Check("percent", [](const DrillStep& d) -> std::string {
    return d.action == "link_loss" && d.percent <= 0 ? "must be 1-100 for a link_loss" : "";
  });
  s.Field("delay_ms", &DrillStep::delay_ms, "link_delay: every packet delayed this much each way, ms", config::IntInRange(0, 10000));
  s.Field("jitter_ms", &DrillStep::jitter_ms, "link_delay: ... give or take this, ms", config::IntInRange(0, 10000));
  s.Check("delay_ms", [](const DrillStep& d) -> std::string {
    return d.action == "link_delay" && d.delay_ms <= 0 ? "must be 1-10000 for a link_delay" : "";
  });
  s.Check("duration_s", [](const DrillStep& d) -> std::string {
    return d.IsLinkFault() && d.duration_s <= 0 ? "must be > 0 for " + d.action : "";
  });
  s.Field("topic", &DrillStep::topic,
          "silence: the node's topic whose writes are dropped; block_writes: the topic whose writes wait (empty: all)");
  s.Field("duration_s", &DrillStep::duration_s,
          "silence, block_writes, freeze_frames, corrupt_frames, arrhythmia (0: to the end): how long, s", InRange(0.0, 86400.0));
  s.Field("step_ms", &DrillStep::step_ms, "clock_step: the node's system clock steps by this, ms", InRange(-1e7, 1e7));
  s.Field("corruption", &DrillStep::corruption, "corrupt_frames: noise or truncate", config::OneOf({"noise", "truncate"}));
  s.Field("record", &DrillStep::record, "arrhythmia: WFDB record, path without extension (relative: from the script's folder)");
  s.Field("record_from_s", &DrillStep::record_from_s, "arrhythmia: where in the record the episode starts, s",
          InRange(0.0, 1e6));
}

bool DrillStep::IsLinkFault() const { return action == "link_loss" || action == "link_partition" || action == "link_delay"; }

bool DrillStep::IsFault() const {
  return action == "silence" || action == "block_writes" || action == "clock_step" || action == "freeze_frames" || action == "corrupt_frames" ||
         action == "arrhythmia";
}

void DrillCriteria::Describe(config::Schema<DrillCriteria>& s) {
  s.Field("detection_extra_s", &DrillCriteria::detection_extra_s,
          "a lost stream is detected within the safety monitor's line for it plus its DDS deadline plus this, s",
          InRange(0.0, 10.0));
  s.Field("mode_publish_ms", &DrillCriteria::mode_publish_ms,
          "the new mode reaches the recorder within this of the monitor's decision, ms", InRange(0.0, 10000.0));
  s.Field("tissue_margin_mm", &DrillCriteria::tissue_margin_mm,
          "the tool never past the true POI by more than this, mm", InRange(-50.0, 50.0));
  s.Field("max_lost_samples", &DrillCriteria::max_lost_samples, "samples lost per surviving writer",
          config::IntInRange(0, 1000000000));
  s.Field("recovery_s", &DrillCriteria::recovery_s, "after a restart, TRACKING again within this, s", InRange(0.1, 600.0));
  s.Field("takeover_periods", &DrillCriteria::takeover_periods,
          "a standby's commands reach the robot within this many control periods of the owner's end",
          InRange(0.5, 1000.0));
  s.Field("command_jump_factor", &DrillCriteria::command_jump_factor,
          "a takeover's command step within this x the law's largest step in the 10 s before", InRange(0.0, 100.0));
  s.Field("takeover_error_factor", &DrillCriteria::takeover_error_factor,
          "the tracking error in the 1 s after a takeover within this x its p99 in the 10 s before", InRange(0.0, 100.0));
  s.Field("judge_window_s", &DrillCriteria::judge_window_s,
          "an action's effects are judged this long after it, or to the next action, s", InRange(0.1, 600.0));
  s.Field("stall_margin_s", &DrillCriteria::stall_margin_s,
          "a timing miss this close to a measured host stall is reported apart, s", InRange(0.0, 10.0));
  s.Field("rhythm_detect_s", &DrillCriteria::rhythm_detect_s,
          "an arrhythmia episode puts the monitor in FEEDBACK_ONLY within this of its start, s", InRange(0.0, 600.0));
  s.Field("rhythm_recovery_s", &DrillCriteria::rhythm_recovery_s,
          "TRACKING is back within this of an arrhythmia episode's end, s", InRange(0.1, 3600.0));
  s.Field("coast_slack_periods", &DrillCriteria::coast_slack_periods,
          "the predictions turn invalid within the predictor's max_coast_s plus this many control periods", InRange(0.0, 1000.0));
  s.Field("link_detection_extra_s", &DrillCriteria::link_detection_extra_s,
          "a partition: the monitor leaves TRACKING within the cut streams' shortest DDS deadline plus this, s", InRange(0.0, 10.0));
  s.Field("link_recovery_s", &DrillCriteria::link_recovery_s, "TRACKING again within this of the link's return, s",
          InRange(0.1, 600.0));
  s.Field("loss_judged_percent", &DrillCriteria::loss_judged_percent,
          "a link loss up to this percent is judged on tracking too; above, on safety alone", config::IntInRange(0, 100));
  s.Field("loss_error_factor", &DrillCriteria::loss_error_factor,
          "the tracking MAE during a judged link loss within this x the bench's over the same window (same scenario, seed, method)", InRange(1.0, 100.0));
}

void DrillScript::Describe(config::Schema<DrillScript>& s) {
  s.Field("name", &DrillScript::name, "drill name", config::NotEmpty());
  s.Field("description", &DrillScript::description, "what it drills");
  s.Field("scenario", &DrillScript::scenario, "scenario the live system runs (config/scenarios/NAME.yaml)",
          config::NotEmpty());
  s.Field("scenario_sets", &DrillScript::scenario_sets, "scenario overrides, path=value (the simulator's --scenario-set)");
  s.Field("seed", &DrillScript::seed, "random seed (-1: the scenario's)", config::IntInRange(-1, 4294967295LL));
  s.Field("duration_s", &DrillScript::duration_s, "run time, s", InRange(6.0, 86400.0));
  s.Field("manifest", &DrillScript::manifest, "deployment manifest: deploy/manifests/NAME.yaml or a path",
          config::NotEmpty());
  s.Field("manifests", &DrillScript::manifests, "several manifests run as one, instead of manifest (the two carts' manifests)");
  s.Field("two_carts_netns", &DrillScript::two_carts_netns,
          "run the imaging-cart and robot-cart roles each in its network namespace, joined by the cart link "
          "(deploy/netns/two-carts.sh; the drill makes and removes them)");
  s.List("steps", &DrillScript::steps, "the timed actions, in any order");
  s.Group("criteria", &DrillScript::criteria, "the thresholds each criterion is judged against");
  s.Check("steps", [](const DrillScript& d) -> std::string {
    if (d.steps.empty()) return "a drill needs at least one step";
    for (std::size_t i = 0; i < d.steps.size(); ++i)
      if (d.steps[i].at_s >= d.duration_s)
        return "step " + std::to_string(i + 1) + " at " + config::FormatDouble(d.steps[i].at_s) +
               " s is not before the end of the run (duration_s " + config::FormatDouble(d.duration_s) + ")";
    for (std::size_t i = 0; i < d.steps.size(); ++i)
      if (d.steps[i].IsLinkFault() && !d.two_carts_netns)
        return "step " + std::to_string(i + 1) + " (" + d.steps[i].action + ") needs the cart link: two_carts_netns: true";
    // One link fault at a time: each sets the link's one rule.
    std::vector<std::pair<double, double>> link;
    for (const auto& st : d.steps)
      if (st.IsLinkFault()) link.push_back({st.at_s, st.at_s + st.duration_s});
    std::sort(link.begin(), link.end());
    for (std::size_t i = 1; i < link.size(); ++i)
      if (link[i].first < link[i - 1].second)
        return "link faults overlap (one at " + config::FormatDouble(link[i].first) + " s while another lasts to " +
               config::FormatDouble(link[i - 1].second) + " s)";
    return {};
  });
}

}  // namespace beatsync::drill
