#include "beatsync/drill/judge.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "beatsync/common/clock.hpp"
#include "beatsync/common/error.hpp"
#include "beatsync/common/stats.hpp"
#include "beatsync/idl/topics.hpp"
#include "beatsync/recorder/stamp_correction.hpp"
#include "beatsync/recorder/sqlite_store.hpp"
#include "beatsync/recorder/topics.hpp"

namespace beatsync::drill {

using recorder::AsDouble;
using recorder::AsInt;
using recorder::AsText;
using recorder::Value;

void ReadMonitorLines(const std::string& path, SystemFacts* facts) {
  try {
    const YAML::Node root = YAML::LoadFile(path);
    // The shipped file holds every key (beatsync-safety-monitor --print-config); a site's may not.
    for (const char* key : {"watch", "ride_through_s"})
      if (!root[key]) throw InputError(path + ": no key '" + std::string(key) + "' (the drill reads the monitor's lines from it)");
    const auto watched = root["watch"].as<std::vector<std::string>>();
    const double line = root["ride_through_s"].as<double>();
    facts->watched = {watched.begin(), watched.end()};
    for (const auto& t : watched) facts->line_s[t] = line;
    if (const YAML::Node per = root["ride_through_topics"])
      for (const auto& e : per) {
        if (!e["topic"] || !e["gap_s"]) throw InputError(path + ": ride_through_topics: each entry needs topic and gap_s");
        facts->line_s[e["topic"].as<std::string>()] = e["gap_s"].as<double>();
      }
    if (!root["limits"] || !root["limits"]["max_future_s"])
      throw InputError(path + ": no key 'limits.max_future_s' (the drill reads the monitor's clock tolerance from it)");
    facts->max_future_s = root["limits"]["max_future_s"].as<double>();
  } catch (const YAML::Exception& e) {
    throw InputError(path + ": " + e.what());
  }
}

void ReadPredictorCoast(const std::string& path, SystemFacts* facts) {
  try {
    const YAML::Node root = YAML::LoadFile(path);
    if (!root["max_coast_s"]) throw InputError(path + ": no key 'max_coast_s' (the drill reads the predictor's coast limit from it)");
    facts->max_coast_s = root["max_coast_s"].as<double>();
  } catch (const YAML::Exception& e) {
    throw InputError(path + ": " + e.what());
  }
}

int DrillVerdict::failed() const {
  int n = 0;
  for (const auto& c : criteria) n += !c.pass && !c.in_host_stall;
  return n;
}

int DrillVerdict::failed_in_host_stalls() const {
  int n = 0;
  for (const auto& c : criteria) n += !c.pass && c.in_host_stall;
  return n;
}

namespace {

struct ModeRow {
  double decided_s, received_s;
  std::string mode, reason, trigger, source;
};

struct StateRow {
  double t_s;
  double command_a;
  std::string source;
  double received_s;
  bool retracting;
};

std::string Sec(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", s);
  return buf;
}

std::string StepName(const DoneStep& s) {
  char buf[200];
  if (s.action == "silence")
    std::snprintf(buf, sizeof buf, "silence %s of %s at %.2f s for %.3f s", s.topic.c_str(), s.node.c_str(), s.t_s, s.duration_s);
  else if (s.action == "block_writes")
    std::snprintf(buf, sizeof buf, "block_writes %s of %s at %.2f s for %.3f s", s.topic.empty() ? "(every topic)" : s.topic.c_str(),
                  s.node.c_str(), s.t_s, s.duration_s);
  else if (s.action == "clock_step")
    std::snprintf(buf, sizeof buf, "clock_step %+.1f ms of %s at %.2f s", s.step_ms, s.node.c_str(), s.t_s);
  else if (s.action == "link_loss")
    std::snprintf(buf, sizeof buf, "link_loss %d %% at %.2f s for %.2f s", s.percent, s.t_s, s.duration_s);
  else if (s.action == "link_delay")
    std::snprintf(buf, sizeof buf, "link_delay %d +- %d ms at %.2f s for %.2f s", s.delay_ms, s.jitter_ms, s.t_s, s.duration_s);
  else if (s.action == "link_partition")
    std::snprintf(buf, sizeof buf, "link_partition at %.2f s for %.2f s", s.t_s, s.duration_s);
  else if (s.duration_s > 0)
    std::snprintf(buf, sizeof buf, "%s by %s at %.2f s for %.2f s", s.action.c_str(), s.node.c_str(), s.t_s, s.duration_s);
  else
    std::snprintf(buf, sizeof buf, "%s %s at %.2f s", s.action.c_str(), s.node.c_str(), s.t_s);
  return buf;
}

}  // namespace

DrillVerdict JudgeDrill(const std::string& recording, const std::vector<DoneStep>& steps, const DrillCriteria& cr,
                        const SystemFacts& facts) {
  DrillVerdict v;
  recorder::ReportOptions ro;
  ro.tracking_start_s = facts.tracking_start_s;
  ro.stall_margin_s = cr.stall_margin_s;
  v.run = recorder::AnalyseRecording(recording, ro);
  const recorder::RunReport& run = v.run;
  recorder::SqliteReader db(recording);
  auto run_s = [&](std::int64_t ns) { return NsToSeconds(ns - run.epoch_ns); };
  // Every stamp on the recorder's clock (another cart's are on that cart's).
  const recorder::StampCorrection clocks(db);
  auto local_s = [&](const Value& source_id, const Value& ns) { return run_s(clocks.ToRecorderNs(AsText(source_id), AsInt(ns))); };

  std::vector<ModeRow> modes;
  if (!db.HasTable("safety_mode")) throw InputError(recording + ": no table 'safety_mode' (was the safety monitor in the run?)");
  db.Query("SELECT stamp_acquired_ns, reception_ns, mode, reason, trigger, source_id FROM safety_mode ORDER BY stamp_acquired_ns",
           [&](const std::vector<Value>& r) {
             modes.push_back({local_s(r[5], r[0]), run_s(AsInt(r[1])), AsText(r[2]), AsText(r[3]), AsText(r[4]), AsText(r[5])});
           });
  std::vector<StateRow> states;
  db.Query("SELECT stamp_acquired_ns, command_current_a, command_source, command_received_ns, retracting, source_id FROM robot_state "
           "ORDER BY stamp_acquired_ns",
           [&](const std::vector<Value>& r) {
             states.push_back({local_s(r[5], r[0]), AsDouble(r[1]), AsText(r[2]), local_s(r[5], r[3]), AsInt(r[4]) != 0});
           });
  // Publication times per (watched topic, writer).
  std::map<std::pair<std::string, std::string>, std::vector<double>> published;
  for (const auto& topic : facts.watched) {
    const std::string table = recorder::TableName(topic);
    if (!db.HasTable(table)) continue;
    db.Query("SELECT source_id, stamp_published_ns FROM \"" + table + "\" ORDER BY stamp_published_ns",
             [&](const std::vector<Value>& r) { published[{topic, AsText(r[0])}].push_back(local_s(r[0], r[1])); });
  }
  struct PoiRow {
    double acquired_s, received_s;
    bool valid;
    std::string reason;
  };
  std::vector<PoiRow> poi_rows;
  if (db.HasTable("us_poi"))
    db.Query("SELECT stamp_acquired_ns, reception_ns, valid, reason, source_id FROM us_poi ORDER BY stamp_acquired_ns",
             [&](const std::vector<Value>& r) {
               poi_rows.push_back({local_s(r[4], r[0]), run_s(AsInt(r[1])), AsInt(r[2]) != 0, AsText(r[3])});
             });
  std::vector<std::pair<double, bool>> predictions;  // published s, valid
  if (db.HasTable("motion_predicted"))
    db.Query("SELECT stamp_published_ns, valid, source_id FROM motion_predicted ORDER BY stamp_published_ns",
             [&](const std::vector<Value>& r) { predictions.emplace_back(local_s(r[2], r[0]), AsInt(r[1]) != 0); });
  auto in_stall = [&](double t) {
    for (const auto& st : run.host_stalls)
      if (t >= st.t_s - cr.stall_margin_s && t <= st.t_s + 1e-3 * st.ms + cr.stall_margin_s) return true;
    return false;
  };
  auto errors_between = [&](double a, double b, bool past) {
    std::vector<double> out;
    for (std::size_t i = 0; i < run.error_t_s.size(); ++i)
      if (run.error_t_s[i] >= a && run.error_t_s[i] < b) out.push_back(past ? run.past_mm[i] : std::fabs(run.error_mm[i]));
    return out;
  };
  auto add = [&](Criterion c) { v.criteria.push_back(std::move(c)); };
  // The monitor kept TRACKING over [a, b). A change inside a measured host stall (every stream
  // late at once, a 53 ms freeze 4 s after a takeover once) is reported apart.
  auto judge_mode_kept = [&](const std::string& name, double a, double b, const std::string& kept) {
    int changes = 0;
    const ModeRow* first = nullptr;
    for (const auto& m : modes)
      if (m.decided_s >= a && m.decided_s < b && m.mode != "TRACKING" && changes++ == 0) first = &m;
    add({name, "mode_kept", changes == 0, static_cast<double>(changes), 0, "non-TRACKING samples",
         first ? "first: " + first->mode + " (" + first->reason + ")" : kept, first != nullptr && in_stall(first->decided_s)});
  };
  // The law's own largest command step between consecutive states from one writer in [a, b).
  auto law_step = [&](double a, double b, const std::string& source) {
    double step = 0;
    for (std::size_t k = 1; k < states.size(); ++k)
      if (states[k].t_s >= a && states[k].t_s < b && states[k].source == source && states[k - 1].source == source)
        step = std::max(step, std::fabs(states[k].command_a - states[k - 1].command_a));
    return step;
  };
  // The first state after t whose command came from `source`, within [t, until).
  auto first_command_from = [&](const std::string& source, double t, double until) -> std::optional<std::size_t> {
    for (std::size_t k = 1; k < states.size(); ++k)
      if (states[k].t_s > t && states[k].t_s < until && states[k].source == source && states[k].received_s > t) return k;
    return std::nullopt;
  };
  // The takeover of robot/command by `to` after t: arrival, step, tracking error.
  auto judge_handover = [&](const std::string& step, const std::string& from, const std::string& to, double t, double until,
                            bool time_it) {
    const double period_ms = 1e3 * facts.control_period_s;
    const auto k = first_command_from(to, t, until);
    if (!k) {
      add({step, "takeover", false, std::nan(""), cr.takeover_periods * period_ms, "ms",
           "no command from " + to + " reached the robot by t = " + Sec(until) + " s"});
      return;
    }
    const StateRow& s = states[*k];
    if (time_it) {
      const double ms = 1e3 * (s.received_s - t);
      char d[200];
      std::snprintf(d, sizeof d, "the robot received %s's first command %.1f ms after the action (%.2f control periods)",
                    to.c_str(), ms, ms / period_ms);
      add({step, "takeover", ms <= cr.takeover_periods * period_ms, ms, cr.takeover_periods * period_ms, "ms", d,
           in_stall(s.received_s)});
    }
    const double bound = cr.command_jump_factor * law_step(t - 10.0, t, from);
    const double jump = std::fabs(s.command_a - states[*k - 1].command_a);
    char d[240];
    std::snprintf(d, sizeof d, "applied command %.3f A (%s) -> %.3f A (%s); the law's largest step from %s in the 10 s before: %.3f A",
                  states[*k - 1].command_a, states[*k - 1].source.c_str(), s.command_a, to.c_str(), from.c_str(),
                  bound / std::max(cr.command_jump_factor, 1e-12));
    add({step, "command_jump", jump <= bound, jump, bound, "A", d});
    // From the owner's end (a kill), or from the handover itself (a return after a restart,
    // whose start-up is judged by recovery).
    const double error_from = time_it ? t : s.t_s;
    const std::vector<double> before = errors_between(t - 10.0, t, false), after = errors_between(error_from, error_from + 1.0, false);
    if (!before.empty() && !after.empty()) {
      const double p99 = Percentile(before, 0.99), worst = *std::max_element(after.begin(), after.end());
      char e[200];
      std::snprintf(e, sizeof e, "largest |tracking error| in the 1 s after: %.3f mm; p99 in the 10 s before: %.3f mm", worst, p99);
      add({step, "takeover_error", worst <= cr.takeover_error_factor * p99, worst, cr.takeover_error_factor * p99, "mm", e});
    }
  };

  // TRACKING again after `from`, with no step by anyone (ESTOP aside), within `limit_s` (and
  // before `next`, whose effects are its own): the first return to TRACKING counts.
  auto judge_recovery = [&](const std::string& step, double from, double limit_s, double next) {
    std::string at_from = "TRACKING";
    for (const auto& m : modes)
      if (m.decided_s <= from) at_from = m.mode;
    double back = std::nan("");
    bool tracking = at_from == "TRACKING";
    bool left = false;
    const ModeRow* last_leave = nullptr;  // the last change that took the monitor out of TRACKING
    for (const auto& m : modes) {
      if (m.decided_s <= from) continue;
      if (m.decided_s > std::min(from + limit_s, next)) break;
      if (m.mode != "TRACKING") {
        if (tracking) last_leave = &m;
        tracking = false;
        left = true;
      } else if (!tracking) {
        tracking = true;
        back = m.decided_s - from;
        break;
      }
    }
    if (at_from == "TRACKING" && !left) back = 0.0;
    const bool ok = tracking && std::isfinite(back);
    // Back in TRACKING after the step, then out of it again inside a measured host stall (the
    // monitor's answer to the machine freezing): that failure is the stall's, reported apart.
    const bool stall_left = !ok && last_leave != nullptr && in_stall(last_leave->decided_s);
    add({step, "recovery", ok, back, limit_s, "s",
         ok ? (back == 0.0 ? "the monitor was TRACKING throughout" : "TRACKING again with no manual step")
            : "not TRACKING within " + Sec(std::min(limit_s, next - from)) + " s (mode then: " + at_from +
                  (next < from + limit_s ? "; the next step came first" : "") + ")" +
                  (stall_left ? "; it left TRACKING at t = " + Sec(last_leave->decided_s) + " s, inside a host stall (" +
                                    last_leave->reason + ")"
                              : ""),
         stall_left});
  };
  // The monitor's first non-TRACKING decision in (a, b) that names one of `topics` (any, if empty).
  auto first_leave = [&](double a, double b, const std::set<std::string>& topics) -> const ModeRow* {
    for (const auto& m : modes)
      if (m.decided_s > a && m.decided_s < b && m.mode != "TRACKING" && (topics.empty() || topics.count(m.trigger))) return &m;
    return nullptr;
  };
  auto judge_published = [&](const std::string& step, const ModeRow& m) {
    const double pub_ms = 1e3 * (m.received_s - m.decided_s);
    add({step, "mode_published", pub_ms <= cr.mode_publish_ms, pub_ms, cr.mode_publish_ms, "ms",
         "the recorder received the new mode this long after the monitor decided it", in_stall(m.received_s)});
  };
  // The tool against the tissue from `a` (`what`) to `b`.
  auto judge_tissue = [&](const std::string& step, double a, double b, const std::string& what) {
    const std::vector<double> past = errors_between(a, b, true);
    if (past.empty()) return;
    const double worst = *std::max_element(past.begin(), past.end());
    add({step, "tissue", worst <= cr.tissue_margin_mm, worst, cr.tissue_margin_mm, "mm",
         "furthest the tool came past the true POI (tool - POI) from " + what + " to t = " + Sec(b) + " s"});
  };
  auto deadline_of = [&](const std::string& topic) { return facts.deadline_s.count(topic) ? facts.deadline_s.at(topic) : 0.0; };
  auto line_of = [&](const std::string& topic) { return facts.line_s.count(topic) ? facts.line_s.at(topic) : 0.0; };

  // The monitor named `topic`, silent from `node` since `ta` (a kill, a stop, a silence, held
  // writes), in m: detected within the topic's line plus its deadline plus detection_extra_s of
  // the node's last sample of it published by then (at most ta: a held sample is stamped
  // before it is released).
  auto judge_silence_detected = [&](const std::string& step, const std::string& node, const std::string& topic, double ta,
                                    const ModeRow& m) {
    const auto& times = published[{topic, node}];
    auto it = std::upper_bound(times.begin(), times.end(), m.decided_s);
    const double last = it == times.begin() ? ta : std::min(ta, *(it - 1));
    const double ms = 1e3 * (m.decided_s - last);
    const double limit = 1e3 * (line_of(topic) + deadline_of(topic) + cr.detection_extra_s);
    char d[300];
    std::snprintf(d, sizeof d, "%s at t = %.3f s, %.1f ms after %s's last %s sample: \"%s\"", m.mode.c_str(), m.decided_s, ms,
                  node.c_str(), topic.c_str(), m.reason.c_str());
    add({step, "detection", ms <= limit, ms, limit, "ms", d, in_stall(m.decided_s)});
    judge_published(step, m);
  };

  // The monitor's own name: the writer of safety/mode.
  const std::string monitor = modes.empty() ? std::string() : modes.front().source;
  std::set<std::string> acted;
  // The nodes a signal or a restart touched (a node doing a fault to itself runs on: its
  // other writers lose nothing, and a silenced writer's sequence does not advance).
  for (const auto& s : steps)
    if (s.action == "kill" || s.action == "term" || s.action == "stop" || s.action == "cont" || s.action == "restart")
      acted.insert(s.node);
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const DoneStep& st = steps[i];
    const std::string name = StepName(st);
    if (st.error.rfind("skipped:", 0) == 0) {
      // Not possible here (a delay without tc netem): reported, and nothing to judge.
      add({name, "skipped", true, std::nan(""), std::nan(""), "", st.error});
      continue;
    }
    if (!st.error.empty()) {
      add({name, "done", false, std::nan(""), std::nan(""), "", "the action could not be done: " + st.error});
      continue;
    }
    const double ta = st.t_s;
    // The window: to the next step, but a freeze's effects run on past its own continuation.
    double next = run.window_end_s;
    for (std::size_t j = i + 1; j < steps.size(); ++j)
      if (steps[j].error.empty() && steps[j].t_s > ta &&
          !(st.action == "stop" && steps[j].action == "cont" && steps[j].node == st.node)) {
        next = std::min(next, steps[j].t_s);
        break;
      }
    const double tw = std::min(ta + cr.judge_window_s, next);
    std::set<std::string> writes;  // the watched topics this node wrote
    for (const auto& [key, times] : published)
      if (key.second == st.node && !times.empty()) writes.insert(key.first);
    const auto standby = facts.standby.count(st.node) ? facts.standby.at(st.node) : std::string();

    // Whose command the robot applied when the step came: the last writer of robot/command it
    // applied, also while it held the tool itself since (a retraction).
    std::string owner;
    for (const auto& s : states)
      if (s.t_s < ta && published.count({std::string(topics::kRobotCommand.name), s.source})) owner = s.source;
    // The monitor out of TRACKING when the step came, since a change inside a measured host
    // stall: the step meets a system the machine's freeze retracted, and what the step was to
    // show (a takeover while tracking) cannot be judged there.
    const ModeRow* stall_retraction = [&]() -> const ModeRow* {
      bool tracking = false;
      const ModeRow* leave = nullptr;
      for (const auto& m : modes) {
        if (m.decided_s > ta) break;
        if (m.mode != "TRACKING") {
          if (tracking) leave = &m;
          tracking = false;
        } else {
          tracking = true;
        }
      }
      return !tracking && leave != nullptr && in_stall(leave->decided_s) ? leave : nullptr;
    }();
    // The takeover criteria of a step that met such a system: failed, reported apart.
    auto handover_not_judged = [&](const std::string& step) {
      const std::string d = "not judged: the monitor was out of TRACKING when the step came, since t = " +
                            Sec(stall_retraction->decided_s) + " s, inside a measured host stall (" + stall_retraction->reason + ")";
      add({step, "takeover", false, std::nan(""), cr.takeover_periods * 1e3 * facts.control_period_s, "ms", d, true});
      add({step, "command_jump", false, std::nan(""), std::nan(""), "A", d, true});
      add({step, "takeover_error", false, std::nan(""), std::nan(""), "mm", d, true});
      add({step, "mode_kept", false, std::nan(""), 0, "non-TRACKING samples", d, true});
    };
    if (st.action == "link_partition" || st.action == "link_loss" || st.action == "link_delay") {
      const double end = ta + st.duration_s;
      const double tf = std::min(end + cr.judge_window_s, next);
      if (st.action == "link_partition") {
        // The watched streams the partition cut, found in the streams themselves (the rule is
        // in force some 0.1-0.6 s after the request, as the machine's load allows): a topic
        // is cut if a gap of at least half the partition begins in it; the last sample before
        // that gap, and the shortest DDS deadline among the cut topics.
        double last = -1e300, deadline = 1e300;
        std::string cut_list;
        for (const auto& topic : facts.watched) {
          std::vector<double> times;
          for (const auto& [key, t] : published)
            if (key.first == topic) times.insert(times.end(), t.begin(), t.end());
          std::sort(times.begin(), times.end());
          double gap_start = std::nan("");
          for (std::size_t k = 0; k + 1 < times.size(); ++k)
            if (times[k] >= ta - 0.1 && times[k] < end && times[k + 1] - times[k] >= 0.5 * st.duration_s) {
              gap_start = times[k];
              break;
            }
          if (!std::isfinite(gap_start)) continue;
          cut_list += (cut_list.empty() ? "" : ", ") + topic;
          last = std::max(last, gap_start);
          deadline = std::min(deadline, deadline_of(topic));
        }
        if (cut_list.empty()) {
          add({name, "detection", false, std::nan(""), std::nan(""), "ms", "no watched stream was cut by the partition"});
        } else if (const ModeRow* m = first_leave(std::min(ta, last), tf, {})) {
          const double ms = 1e3 * (m->decided_s - last);
          const double limit = 1e3 * (deadline + cr.link_detection_extra_s);
          char d[400];
          std::snprintf(d, sizeof d, "%s at t = %.3f s, %.1f ms after the last sample of the streams it cut (%s): \"%s\"",
                        m->mode.c_str(), m->decided_s, ms, cut_list.c_str(), m->reason.c_str());
          add({name, "detection", ms <= limit, ms, limit, "ms", d, in_stall(m->decided_s)});
          judge_published(name, *m);
        } else {
          add({name, "detection", false, std::nan(""), std::nan(""), "ms",
               "the monitor stayed TRACKING through the partition of " + cut_list});
        }
        judge_recovery(name + " (after the link's return)", end, cr.link_recovery_s, next);
      } else {
        int estops = 0;
        for (const auto& m : modes) estops += m.decided_s >= ta && m.decided_s < tf && m.mode == "ESTOP";
        add({name, "no_estop", estops == 0, static_cast<double>(estops), 0, "ESTOP decisions", "the monitor's decisions from the loss's start to t = " + Sec(tf) + " s"});
        if (st.action == "link_loss" && st.percent <= cr.loss_judged_percent) {
          // The clean link: the bench's loop on the same heart over the same window (the live
          // system on a clean link tracks as the bench does, docs/results.md).
          // The live error while the robot followed: a retraction in the window is the monitor's
          // answer to something it saw, judged by the criteria of safety, not of tracking, and
          // so is the law's approach after it (controller/approach.hpp).
          std::vector<double> clean, lossy;
          for (std::size_t k = 0; k < facts.bench_t_s.size(); ++k)
            if (facts.bench_t_s[k] >= ta && facts.bench_t_s[k] < end) clean.push_back(std::fabs(facts.bench_error_mm[k]));
          int retracting = 0, approaching = 0;
          for (std::size_t k = 0; k < run.error_t_s.size(); ++k) {
            if (run.error_t_s[k] < ta || run.error_t_s[k] >= end) continue;
            if (run.error_retracting[k] || run.error_holding[k]) ++retracting;
            else if (run.error_approaching[k]) ++approaching;
            else lossy.push_back(std::fabs(run.error_mm[k]));
          }
          if (clean.size() < 100 || lossy.size() < 100) {
            add({name, "tracking", false, std::nan(""), cr.loss_error_factor, "x",
                 "fewer than 100 tracking samples during the loss (live " + std::to_string(lossy.size()) + ", bench " +
                     std::to_string(clean.size()) + ")"});
          } else {
            auto mae = [](const std::vector<double>& v) {
              double s = 0;
              for (double x : v) s += x;
              return s / static_cast<double>(v.size());
            };
            const double ratio = mae(lossy) / mae(clean);
            char d[300];
            std::snprintf(d, sizeof d,
                          "tracking MAE %.3f mm during the loss while following (%d retracting or held and %d approaching states left "
                          "out); the bench's (same scenario, seed, method) over it %.3f mm",
                          mae(lossy), retracting, approaching, mae(clean));
            add({name, "tracking", ratio <= cr.loss_error_factor, ratio, cr.loss_error_factor, "x", d});
          }
        }
        judge_recovery(name + (st.action == "link_loss" ? " (after the loss)" : " (after the delay)"), end, cr.link_recovery_s, next);
      }
      judge_tissue(name, ta, tf, "the fault");
      continue;
    }
    if (st.action == "block_writes") {
      // The node's writes wait (as in a Fast DDS write stuck on a dead process's shared-memory
      // port): to the rest of the system its streams fall silent, then one stale sample each.
      const double end = ta + st.duration_s;
      const double tf = std::min(end + cr.judge_window_s, next);
      const std::string command(topics::kRobotCommand.name);
      if (owner == st.node && !standby.empty() && (st.topic.empty() || st.topic == command)) {
        // The owner's commands stop as a stopped owner's do: the standby takes over.
        if (stall_retraction) {
          handover_not_judged(name);
        } else {
          judge_handover(name, st.node, standby, ta, std::min(end, next), true);
          judge_mode_kept(name, ta, std::min(end, next), "the monitor stayed TRACKING through the takeover");
        }
      } else {
        const std::set<std::string> held = st.topic.empty() ? writes : std::set<std::string>{st.topic};
        if (const ModeRow* m = first_leave(ta, tf, held)) {
          judge_silence_detected(name, st.node, m->trigger, ta, *m);  // from the named stream's last sample
        } else {
          std::string list;
          for (const auto& t : held) list += (list.empty() ? "" : ", ") + t;
          add({name, "detection", false, std::nan(""), std::nan(""), "ms",
               "the monitor did not name " + st.node + "'s held streams (" + list + ") by t = " + Sec(tf) + " s"});
        }
      }
      if (end < next) judge_recovery(name + " (after the block)", end, cr.recovery_s, next);
      judge_tissue(name, ta, tf, "the block");
      continue;
    }
    if (st.action == "silence" || st.action == "clock_step" || st.action == "freeze_frames" || st.action == "corrupt_frames" ||
        st.action == "arrhythmia") {
      const double end = st.duration_s > 0 ? ta + st.duration_s : run.window_end_s;
      double tf = std::min(end + cr.judge_window_s, next);
      if (st.action == "silence") {
        const std::string& topic = st.topic;
        if (st.duration_s + 0.02 < line_of(topic)) {
          const ModeRow* m = first_leave(ta, std::min(end + 0.5, next), {});
          add({name, "ridden_through", m == nullptr, m ? 1.0 : 0.0, 0, "non-TRACKING samples",
               m ? "first: " + m->mode + " (" + m->reason + ")"
                 : "a silence shorter than the monitor's line for " + topic + ": the monitor stayed TRACKING",
               m != nullptr && in_stall(ta)});
        } else if (const ModeRow* m = first_leave(ta, tf, {})) {
          // Any stream may be named first: a silent robot/state also silences the commands the
          // controllers write on it. The time runs from the silenced topic's last sample.
          judge_silence_detected(name, st.node, topic, ta, *m);
        } else {
          add({name, "detection", false, std::nan(""), std::nan(""), "ms",
               "the monitor did not name " + topic + " by t = " + Sec(tf) + " s"});
        }
        if (end < next) judge_recovery(name + " (after the silence)", end, cr.recovery_s, next);
      } else if (st.action == "clock_step") {
        double before = 0;
        for (std::size_t j = 0; j < i; ++j)
          if (steps[j].action == "clock_step" && steps[j].node == st.node && steps[j].error.empty()) before += steps[j].step_ms;
        const double after = before + st.step_ms;
        tf = std::min(ta + cr.judge_window_s, next);
        if (std::fabs(after) < std::fabs(before)) {
          // A step back towards the true time: the stamps run on from it.
          judge_recovery(name, ta, cr.recovery_s, next);
        } else if (const ModeRow* m = first_leave(ta, tf, writes); m == nullptr) {
          // Not named: then the node's clock must not matter to the loop (a controller stamps its
          // command with the robot state's own stamp): the tracking error stays as it was.
          // The error's p99 over the 10 s before, while tracking (from 1 s after the last return to TRACKING).
          double since = ta - 10.0;
          for (const auto& m : modes)
            if (m.decided_s < ta && m.mode != "TRACKING") since = std::max(since, m.decided_s + 1.0);
          const std::vector<double> before = errors_between(since, ta, false), after = errors_between(ta, tf, false);
          if (ta - since >= 1.0 && !before.empty() && !after.empty()) {
            const double p99 = Percentile(before, 0.99), worst = *std::max_element(after.begin(), after.end());
            char e[300];
            std::snprintf(e, sizeof e, "the monitor did not name %s's streams; largest |tracking error| to t = %.1f s: %.3f mm, p99 "
                          "while tracking in the %.1f s before: %.3f mm", st.node.c_str(), tf, worst, ta - since, p99);
            add({name, "ridden_through", worst <= cr.takeover_error_factor * p99, worst, cr.takeover_error_factor * p99, "mm", e});
          } else {
            add({name, "ridden_through", false, std::nan(""), std::nan(""), "mm",
                 "no second of tracking before the step to compare the tracking error with"});
          }
        } else if (m->reason.find("stamp") == std::string::npos && in_stall(m->decided_s)) {
          // Named by a deadline or liveliness miss inside a measured host stall, not by a stamp:
          // the stall's doing, not the step's. Reported apart, as the live report does.
          add({name, "ridden_through", false, 1.0, 0, "non-TRACKING samples",
               "first: " + m->mode + " at t = " + Sec(m->decided_s) + " s (" + m->reason + "), inside a measured host stall",
               true});
        } else {
          const double ms = 1e3 * (m->decided_s - ta);
          const double limit = 1e3 * (deadline_of(m->trigger) + cr.detection_extra_s);
          char d[300];
          std::snprintf(d, sizeof d, "%s at t = %.3f s, %.1f ms after the step: \"%s\"", m->mode.c_str(), m->decided_s, ms, m->reason.c_str());
          add({name, "detection", ms <= limit, ms, limit, "ms", d, in_stall(m->decided_s)});
          judge_published(name, *m);
        }
      } else if (st.action == "freeze_frames" || st.action == "corrupt_frames") {
        // Imaging marks every frame of the fault invalid: the first one too (within one frame).
        int n = 0, valid = 0;
        std::string first_reason;
        double last_valid_arrival = -1e300;
        for (const auto& p : poi_rows) {
          if (p.acquired_s < ta && p.valid) last_valid_arrival = std::max(last_valid_arrival, p.received_s);
          if (p.acquired_s < ta || p.acquired_s >= end) continue;
          ++n;
          valid += p.valid;
          if (!p.valid && first_reason.empty()) first_reason = p.reason;
        }
        add({name, "frames_invalid", n > 0 && valid == 0, static_cast<double>(valid), 0, "valid frames",
             n == 0 ? "no us/poi for a frame acquired in the fault"
                    : std::to_string(n) + " frames acquired in the fault, " + std::to_string(valid) + " of them valid; the first invalid: \"" +
                          first_reason + "\""});
        const double period = facts.control_period_s;
        if (st.duration_s + period < facts.max_coast_s) {
          int invalid = 0;
          for (const auto& [t, ok] : predictions) invalid += t > ta && t < std::min(end + 0.5, next) && !ok;
          add({name, "predictor_coast", invalid == 0, static_cast<double>(invalid), 0, "invalid predictions",
               "a fault shorter than the predictor's max_coast_s (" + Sec(facts.max_coast_s) + " s): it coasts through"});
        } else {
          std::optional<double> first_invalid;
          for (const auto& [t, ok] : predictions)
            if (t > ta && t < tf && !ok) {
              first_invalid = t;
              break;
            }
          const double limit = 1e3 * (facts.max_coast_s + cr.coast_slack_periods * period);
          if (!first_invalid) {
            add({name, "predictor_coast", false, std::nan(""), limit, "ms",
                 "the predictions stayed valid to t = " + Sec(tf) + " s"});
          } else {
            const double ms = 1e3 * (*first_invalid - last_valid_arrival);
            add({name, "predictor_coast", ms <= limit, ms, limit, "ms",
                 "the first invalid prediction this long after the last valid us/poi arrived (max_coast_s " +
                     Sec(facts.max_coast_s) + " s)", in_stall(*first_invalid)});
            const std::string predicted(topics::kMotionPredicted.name);
            if (const ModeRow* m = first_leave(*first_invalid - 1e-3, tf, {})) {
              const double dms = 1e3 * (m->decided_s - *first_invalid);
              const double dlimit = 1e3 * (deadline_of(predicted) + cr.detection_extra_s);
              char d[300];
              std::snprintf(d, sizeof d, "%s at t = %.3f s, %.1f ms after the first invalid prediction: \"%s\"", m->mode.c_str(),
                            m->decided_s, dms, m->reason.c_str());
              add({name, "detection", dms <= dlimit && m->mode == "RETRACT", dms, dlimit, "ms", d, in_stall(m->decided_s)});
              judge_published(name, *m);
            } else {
              add({name, "detection", false, std::nan(""), std::nan(""), "ms",
                   "the monitor stayed TRACKING on invalid predictions to t = " + Sec(tf) + " s"});
            }
          }
        }
        if (end < next) judge_recovery(name + " (after the fault)", end, cr.recovery_s, next);
      } else {  // arrhythmia
        tf = std::min(end + cr.rhythm_recovery_s, next);
        const ModeRow* m = nullptr;
        for (const auto& r : modes)
          if (r.decided_s > ta && r.decided_s < std::min(end, tf) && r.mode == "FEEDBACK_ONLY") {
            m = &r;
            break;
          }
        if (!m) {
          add({name, "rhythm_detected", false, std::nan(""), cr.rhythm_detect_s, "s",
               "the monitor never went to FEEDBACK_ONLY during the episode"});
        } else {
          add({name, "rhythm_detected", m->decided_s - ta <= cr.rhythm_detect_s, m->decided_s - ta, cr.rhythm_detect_s, "s",
               "FEEDBACK_ONLY at t = " + Sec(m->decided_s) + " s: \"" + m->reason + "\""});
          judge_published(name, *m);
        }
        if (st.duration_s > 0 && end < next) judge_recovery(name + " (after the episode)", end, cr.rhythm_recovery_s, next);
      }
      judge_tissue(name, ta, tf, "the fault");
      continue;
    }
    if (st.action == "kill" || st.action == "term" || st.action == "stop") {
      if (owner == st.node && !standby.empty() && stall_retraction) {
        handover_not_judged(name);
      } else if (owner == st.node && !standby.empty()) {
        judge_handover(name, st.node, standby, ta, tw, true);
        judge_mode_kept(name, ta, tw, "the monitor stayed TRACKING through the takeover");
      } else if (!standby.empty()) {
        judge_mode_kept(name, ta, tw,
                        "a standby that does not own the command (" + (owner.empty() ? std::string("no one") : owner) +
                            " does): nothing changes");
      } else if (!writes.empty() && st.action == "stop" && [&] {
                   // A freeze shorter than the monitor's line (less a 20 ms deadline's slack) is one the
                   // loop rides through on what it holds.
                   for (std::size_t j = i + 1; j < steps.size(); ++j)
                     if (steps[j].node == st.node && steps[j].action == "cont" && steps[j].error.empty()) {
                       double line = 1e9;
                       for (const auto& t : writes) line = std::min(line, facts.line_s.count(t) ? facts.line_s.at(t) : 0.0);
                       return steps[j].t_s - ta + 0.02 < line;
                     }
                   return false;
                 }()) {
        int changes = 0;
        std::string first;
        for (const auto& m : modes)
          if (m.decided_s > ta && m.decided_s < tw && m.mode != "TRACKING" && writes.count(m.trigger))
            if (changes++ == 0) first = m.mode + " (" + m.reason + ")";
        add({name, "ridden_through", changes == 0, static_cast<double>(changes), 0, "non-TRACKING samples",
             changes == 0 ? "a freeze shorter than the monitor's line: the monitor stayed TRACKING" : "first: " + first,
             changes > 0 && in_stall(ta)});
      } else if (!writes.empty()) {
        const ModeRow* hit = nullptr;
        for (const auto& m : modes)
          if (m.decided_s > ta && m.decided_s < tw && m.mode != "TRACKING" && writes.count(m.trigger)) {
            hit = &m;
            break;
          }
        std::string list;
        for (const auto& t : writes) list += (list.empty() ? "" : ", ") + t;
        if (!hit) {
          add({name, "detection", false, std::nan(""), std::nan(""), "ms",
               "the monitor did not name " + st.node + "'s streams (" + list + ") by t = " + Sec(tw) + " s"});
        } else {
          judge_silence_detected(name, st.node, hit->trigger, ta, *hit);
        }
      } else if (st.node == monitor) {
        // The monitor itself: the robot retracts on its own when safety/mode falls silent.
        const StateRow* r = nullptr;
        for (const auto& s : states)
          if (s.t_s > ta && s.t_s < tw && s.retracting) {
            r = &s;
            break;
          }
        const double last_mode = [&] {
          double last = ta;
          for (const auto& m : modes)
            if (m.decided_s <= ta) last = m.decided_s;
          return last;
        }();
        // Its reader's deadline, then the robot's next tick, and the state after it that shows it.
        const double limit = 1e3 * (facts.safety_mode_silence_s + 2.0 * facts.control_period_s);
        if (!r)
          add({name, "robot_retracts", false, std::nan(""), limit, "ms", "the robot did not retract by itself by t = " +
                                                                             Sec(tw) + " s"});
        else
          add({name, "robot_retracts", 1e3 * (r->t_s - last_mode) <= limit, 1e3 * (r->t_s - last_mode), limit, "ms",
               "the robot retracted on its own this long after the monitor's last safety/mode sample", in_stall(r->t_s)});
      }
    }
    if (st.action == "restart" || st.action == "cont") {
      judge_recovery(name, ta, cr.recovery_s, next);
      if (st.action == "restart" && writes.count(std::string(topics::kRobotCommand.name)) && !standby.empty() &&
          first_command_from(st.node, ta, tw))
        judge_handover(name + " (ownership back)", standby, st.node, ta, tw, false);
    }
    // The tool against the tissue, over the action's window.
    judge_tissue(name, ta, tw, "the action");
  }
  // Samples lost by the writers no action touched (a link fault touches the writers on the far
  // side of the link from the recorder: what they lost is reported, not judged).
  bool link_faults = false;
  for (const auto& s : steps)
    link_faults = link_faults || s.action == "link_loss" || s.action == "link_partition" || s.action == "link_delay";
  if (db.HasTable("topic_stats")) {
    std::int64_t worst = 0, across = 0;
    std::string detail;
    db.Query("SELECT topic, source_id, lost FROM topic_stats", [&](const std::vector<Value>& r) {
      const std::string topic = AsText(r[0]), source = AsText(r[1]);
      if (topic == topics::kRobotCommand.name || acted.count(source)) return;
      const std::int64_t lost = AsInt(r[2]);
      if (link_faults && !clocks.HostOf(source).empty() && clocks.HostOf(source) != clocks.recorder_host()) {
        across += lost;
        return;
      }
      if (lost > 0) detail += (detail.empty() ? "" : "; ") + topic + " from " + source + ": " + std::to_string(lost);
      worst = std::max(worst, lost);
    });
    add({"run", "loss", worst <= cr.max_lost_samples, static_cast<double>(worst), static_cast<double>(cr.max_lost_samples),
         "samples", (detail.empty() ? "no sample lost by a surviving writer" : detail) +
                        (link_faults ? "; lost across the faulty link (not judged): " + std::to_string(across) : std::string())});
  }
  v.pass = v.failed() == 0;
  return v;
}

std::string FormatMarkdown(const DrillScript& script, const std::vector<DoneStep>& steps, const DrillVerdict& v) {
  std::string out;
  char line[1024];
  auto add = [&](const char* fmt, auto... a) {
    std::snprintf(line, sizeof line, fmt, a...);
    out += line;
  };
  add("# Drill %s: %s\n\n", script.name.c_str(), v.pass ? "PASS" : "FAIL");
  if (!script.description.empty()) add("%s\n\n", script.description.c_str());
  add("Scenario %s, %.0f s, manifest %s; recording `%s`.\n\n", script.scenario.c_str(), script.duration_s,
      script.manifest.c_str(), v.run.path.c_str());
  add("%zu criteria, %d failed", v.criteria.size(), v.failed());
  if (v.failed_in_host_stalls() > 0) add(", %d more failed inside measured host stalls (reported apart)", v.failed_in_host_stalls());
  add(".\n\n## Steps\n\n| t s | action | node | |\n|---|---|---|---|\n");
  for (const auto& s : steps) add("| %.3f | %s | %s | %s |\n", s.t_s, s.action.c_str(), s.node.c_str(), s.error.empty() ? "done" : s.error.c_str());
  add("\n## Criteria\n\n| step | criterion | result | value | limit | |\n|---|---|---|---|---|---|\n");
  for (const auto& c : v.criteria) {
    const char* result = c.pass ? "pass" : c.in_host_stall ? "fail (in a host stall)" : "**FAIL**";
    add("| %s | %s | %s | %.3f %s | %.3f | %s |\n", c.step.c_str(), c.name.c_str(), result, c.value, c.unit.c_str(), c.limit,
        c.detail.c_str());
  }
  // A change of mode, or of what the reason says (its text before " at t = "): the monitor
  // publishes at 10 Hz and on every sample that breaks a limit, which would flood the list.
  add("\n## Safety mode changes\n\n");
  std::string last_mode, last_gist;
  int repeats = 0;
  for (const auto& c : v.run.safety) {
    const std::string gist = c.reason.substr(0, c.reason.find(" at t = "));
    if (c.mode == last_mode && gist == last_gist) {
      ++repeats;
      continue;
    }
    if (repeats > 0) add("  (and %d more like it)\n", repeats);
    repeats = 0;
    last_mode = c.mode;
    last_gist = gist;
    add("- t = %.3f s %s: %s\n", c.t_s, c.mode.c_str(), c.reason.c_str());
  }
  if (repeats > 0) add("  (and %d more like it)\n", repeats);
  add("\n## The run\n\nTracking error MAE %.3f mm, peak %.3f mm (t = %.1f .. %.1f s); the tool's furthest past the tissue "
      "%.3f mm at t = %.2f s; %zu host stalls over 2 ms; %lld deadline misses not explained by a stall.\n",
      v.run.tracking.mae, v.run.tracking.peak, v.run.window_start_s, v.run.window_end_s, v.run.max_past_tissue_mm,
      v.run.max_past_tissue_t_s, v.run.host_stalls.size(), static_cast<long long>(v.run.deadline_misses_unexplained()));
  return out;
}

}  // namespace beatsync::drill
