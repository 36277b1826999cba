#include "beatsync/recorder/run_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <unordered_map>

#include "beatsync/common/clock.hpp"
#include "beatsync/common/error.hpp"
#include "beatsync/recorder/sqlite_store.hpp"
#include "beatsync/recorder/stamp_correction.hpp"
#include "beatsync/idl/topics.hpp"
#include "beatsync/recorder/topics.hpp"

namespace beatsync::recorder {

namespace {
std::int64_t I(const Value& v) { return AsInt(v); }
double D(const Value& v) { return AsDouble(v); }
std::string S(const Value& v) { return AsText(v); }

void Require(const SqliteReader& db, const std::string& path, const std::string& table) {
  if (!db.HasTable(table)) throw InputError(path + ": no table '" + table + "' (is it a beatsync recording of a whole run?)");
}

Summary Ms(std::vector<double>& v) { return Summarize(v); }
}  // namespace

RunReport AnalyseRecording(const std::string& path, const ReportOptions& options) {
  SqliteReader db(path);
  RunReport r;
  r.path = path;
  for (const char* t : {"run", "robot_state", "sim_truth", "surgeon_command"}) Require(db, path, t);
  db.Query("SELECT key, value FROM run", [&](const std::vector<Value>& v) { r.run[S(v[0])] = S(v[1]); });
  if (!r.run.count("epoch_ns")) throw InputError(path + ": table 'run' has no epoch_ns");
  r.epoch_ns = std::stoll(r.run["epoch_ns"]);
  auto run_s = [&](std::int64_t ns) { return NsToSeconds(ns - r.epoch_ns); };
  // Every stamp on the recorder's clock: a stamp of another host's is on that host's clock.
  const StampCorrection clocks(db);
  auto local = [&](const Value& source_id, const Value& ns) { return clocks.ToRecorderNs(S(source_id), I(ns)); };
  r.clock_offsets = clocks.MedianOffsets();

  // Tracking error at every robot state: (tool - POI) - surgeon offset, with the truth
  // interpolated at the state's time and the surgeon's latest command (what the law saw).
  std::vector<double> truth_t, truth_poi, surgeon_t, surgeon_off;
  db.Query("SELECT stamp_acquired_ns, poi_m, source_id FROM sim_truth ORDER BY stamp_acquired_ns", [&](const std::vector<Value>& v) {
    truth_t.push_back(run_s(local(v[2], v[0])));
    truth_poi.push_back(D(v[1]));
  });
  db.Query("SELECT stamp_acquired_ns, offset_m, source_id FROM surgeon_command ORDER BY stamp_acquired_ns",
           [&](const std::vector<Value>& v) {
             surgeon_t.push_back(run_s(local(v[2], v[0])));
             surgeon_off.push_back(D(v[1]));
           });
  if (truth_t.size() < 2) throw InputError(path + ": sim_truth has fewer than 2 samples");
  if (surgeon_t.empty()) throw InputError(path + ": surgeon_command is empty");
  // The commands the law computed short of the surgeon's reference, closing in after the robot
  // re-engaged the tool (controller/approach.hpp): a state under one of them is approaching,
  // not following.
  std::set<std::pair<std::string, std::int64_t>> approach_commands;
  if (db.HasTable("robot_command") && db.HasColumn("robot_command", "approach_standoff_m"))
    db.Query("SELECT source_id, seq FROM robot_command WHERE approach_standoff_m > 0",
             [&](const std::vector<Value>& v) { approach_commands.insert({S(v[0]), I(v[1])}); });
  // The controllers: the writers of robot/command. A state under another source's command (the
  // robot's own) is the robot holding the tool itself, not following.
  std::set<std::string> controllers;
  if (db.HasTable("robot_command"))
    db.Query("SELECT DISTINCT source_id FROM robot_command", [&](const std::vector<Value>& v) { controllers.insert(S(v[0])); });
  struct State {
    double t;
    double y;
    bool retracting;
    bool approaching;
    bool holding;
  };
  std::vector<State> states;
  const bool with_sources = !controllers.empty() && db.HasColumn("robot_state", "command_source");
  const std::string applied = with_sources ? ", command_source, command_seq" : "";
  db.Query("SELECT stamp_acquired_ns, position_m, retracting, source_id" + applied + " FROM robot_state ORDER BY stamp_acquired_ns",
           [&](const std::vector<Value>& v) {
             const bool retracting = I(v[2]) != 0;
             const bool approaching = !retracting && v.size() > 4 && approach_commands.count({S(v[4]), I(v[5])}) > 0;
             const bool holding = !retracting && v.size() > 4 && controllers.count(S(v[4])) == 0;
             states.push_back({run_s(local(v[3], v[0])), D(v[1]), retracting, approaching, holding});
             if (v.size() > 4) ++r.command_sources[S(v[4])];
           });
  if (states.empty()) throw InputError(path + ": robot_state is empty");
  r.first_s = states.front().t;
  r.last_s = states.back().t;
  r.window_start_s = options.tracking_start_s;
  r.window_end_s = options.end_s > 0 ? options.end_s : std::min(r.last_s, truth_t.back());
  std::vector<double> errors, errors_following;
  std::size_t ti = 0, si = 0;
  for (const State& s : states) {
    if (s.t < r.window_start_s || s.t > r.window_end_s) continue;
    while (ti + 2 < truth_t.size() && truth_t[ti + 1] < s.t) ++ti;
    while (si + 1 < surgeon_t.size() && surgeon_t[si + 1] <= s.t) ++si;
    // No truth around this state (the simulator's samples did not reach the recorder: a cut
    // cart link): the error is not known there, and holding the last truth would invent one.
    if (truth_t[ti + 1] - truth_t[ti] > options.max_truth_gap_s || s.t > truth_t[ti + 1] + options.max_truth_gap_s) {
      ++r.states_without_truth;
      continue;
    }
    const double f = std::clamp((s.t - truth_t[ti]) / (truth_t[ti + 1] - truth_t[ti]), 0.0, 1.0);
    const double poi = truth_poi[ti] + f * (truth_poi[ti + 1] - truth_poi[ti]);
    const double e_mm = 1e3 * ((s.y - poi) - surgeon_off[si]);
    if (1e3 * (s.y - poi) > r.max_past_tissue_mm) {
      r.max_past_tissue_mm = 1e3 * (s.y - poi);
      r.max_past_tissue_t_s = s.t;
    }
    errors.push_back(e_mm);
    if (!s.retracting && !s.approaching && !s.holding) errors_following.push_back(e_mm);
    r.error_t_s.push_back(s.t);
    r.error_retracting.push_back(s.retracting);
    r.error_approaching.push_back(s.approaching);
    r.error_holding.push_back(s.holding);
    r.error_mm.push_back(e_mm);
    r.past_mm.push_back(1e3 * (s.y - poi));
    r.retracting_states += s.retracting;
    r.approaching_states += s.approaching;
    r.holding_states += s.holding;
  }
  if (errors.empty())
    throw InputError(path + ": no robot state between t = " + std::to_string(r.window_start_s) + " s and " +
                     std::to_string(r.window_end_s) + " s (a run shorter than the warm-up?)");
  r.tracking = ComputeErrorMetrics(errors);
  if (!errors_following.empty()) r.tracking_following = ComputeErrorMetrics(errors_following);

  // The pipeline's stages, from the stamps.
  auto hop = [&](std::string name, std::string what, std::vector<double> v) {
    std::vector<double> samples = v;
    r.hops.push_back({std::move(name), std::move(what), Ms(v), std::move(samples)});
  };
  if (db.HasTable("us_frame") && db.HasTable("us_poi")) {
    std::unordered_map<std::int64_t, std::int64_t> frame_pub;
    db.Query("SELECT seq, stamp_published_ns, source_id FROM us_frame",
             [&](const std::vector<Value>& v) { frame_pub[I(v[0])] = local(v[2], v[1]); });
    std::vector<double> d;
    db.Query("SELECT frame_seq, stamp_published_ns, source_id FROM us_poi", [&](const std::vector<Value>& v) {
      auto it = frame_pub.find(I(v[0]));
      if (it != frame_pub.end()) d.push_back(1e-6 * static_cast<double>(local(v[2], v[1]) - it->second));
    });
    hop("imaging", "us/frame published -> its us/poi published (DDS + tracker)", d);
  }
  if (db.HasTable("us_poi") && db.HasTable("motion_predicted")) {
    std::vector<std::pair<std::int64_t, std::int64_t>> poi, pred;  // (seq, published)
    db.Query("SELECT seq, stamp_published_ns, source_id FROM us_poi ORDER BY stamp_published_ns",
             [&](const std::vector<Value>& v) { poi.push_back({I(v[0]), local(v[2], v[1])}); });
    db.Query("SELECT poi_seq, stamp_published_ns, source_id FROM motion_predicted ORDER BY stamp_published_ns",
             [&](const std::vector<Value>& v) { pred.push_back({I(v[0]), local(v[2], v[1])}); });
    std::vector<double> d;
    std::size_t j = 0;
    for (const auto& [seq, pub] : poi) {
      while (j < pred.size() && (pred[j].second < pub || pred[j].first < seq)) ++j;
      if (j < pred.size()) d.push_back(1e-6 * static_cast<double>(pred[j].second - pub));
    }
    hop("predictor", "us/poi published -> first motion/predicted using it (DDS + wait for the tick + estimator)", d);
  }
  if (db.HasTable("robot_command")) {
    std::unordered_map<std::int64_t, std::int64_t> state_pub;
    db.Query("SELECT seq, stamp_published_ns, source_id FROM robot_state",
             [&](const std::vector<Value>& v) { state_pub[I(v[0])] = local(v[2], v[1]); });
    std::vector<double> d;
    std::map<std::pair<std::string, std::int64_t>, std::int64_t> cmd_pub;
    db.Query("SELECT state_seq, stamp_published_ns, source_id, seq FROM robot_command", [&](const std::vector<Value>& v) {
      auto it = state_pub.find(I(v[0]));
      if (it != state_pub.end()) d.push_back(1e-6 * static_cast<double>(local(v[2], v[1]) - it->second));
      cmd_pub[{S(v[2]), I(v[3])}] = local(v[2], v[1]);
    });
    hop("controller", "robot/state published -> robot/command published (DDS + law)", d);
    std::vector<double> rx;
    std::map<std::pair<std::string, std::int64_t>, bool> seen;
    db.Query("SELECT command_source, command_seq, command_received_ns, source_id FROM robot_state WHERE command_received_ns > 0",
             [&](const std::vector<Value>& v) {
               const std::pair<std::string, std::int64_t> key{S(v[0]), I(v[1])};
               if (seen[key]) return;
               seen[key] = true;
               auto it = cmd_pub.find(key);
               if (it != cmd_pub.end()) rx.push_back(1e-6 * static_cast<double>(local(v[3], v[2]) - it->second));
             });
    hop("robot", "robot/command published -> received by the robot (DDS)", rx);
  }

  // Per topic: samples, rate, loss by sequence number, deadline misses, transport latency.
  std::map<std::string, std::int64_t> lost, misses, misses_in_stalls, misses_before_start;
  if (db.HasTable("topic_stats"))
    db.Query("SELECT topic, sum(lost) FROM topic_stats GROUP BY topic", [&](const std::vector<Value>& v) { lost[S(v[0])] = I(v[1]); });
  // The host's stalls, as the recorder's probe saw them (a thread above every node's priority
  // waking late: the machine froze), and the deadline misses they explain.
  r.host_probe = r.run.count("host_probe") ? r.run.at("host_probe") : "";
  r.stall_margin_s = options.stall_margin_s;
  if (db.HasTable("host_stalls"))
    db.Query("SELECT due_system_ns, late_ms FROM host_stalls ORDER BY due_system_ns",
             [&](const std::vector<Value>& v) { r.host_stalls.push_back({run_s(I(v[0])), D(v[1])}); });
  auto in_stall = [&](double t) {
    for (const auto& st : r.host_stalls)
      if (t >= st.t_s - options.stall_margin_s && t <= st.t_s + st.ms / 1e3 + options.stall_margin_s) return true;
    return false;
  };
  if (db.HasTable("events"))
    db.Query("SELECT topic, system_ns, count_change FROM events WHERE kind = 'deadline_missed' AND side = 'reader'",
             [&](const std::vector<Value>& v) {
               const double t = run_s(I(v[1]));
               // Before t = 0 the streams have not started: the nodes are starting and matching.
               if (t < 0) {
                 misses_before_start[S(v[0])] += I(v[2]);
                 return;
               }
               misses[S(v[0])] += I(v[2]);
               if (in_stall(t)) misses_in_stalls[S(v[0])] += I(v[2]);
             });
  std::string topics = r.run.count("topics") ? r.run["topics"] : "";
  std::size_t pos = 0;
  while (!topics.empty() && pos != std::string::npos) {
    const auto comma = topics.find(',', pos);
    const std::string topic = topics.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    pos = comma == std::string::npos ? comma : comma + 1;
    std::string table = topic;
    for (char& c : table)
      if (c == '/') c = '_';
    if (!db.HasTable(table)) continue;
    TopicSummary t;
    t.topic = topic;
    std::vector<double> tr;
    std::int64_t first = 0, last = 0;
    db.Query("SELECT reception_ns, stamp_published_ns, source_id FROM \"" + table + "\" ORDER BY reception_ns",
             [&](const std::vector<Value>& v) {
      if (t.samples == 0) first = I(v[0]);
      last = I(v[0]);
      ++t.samples;
      tr.push_back(1e-6 * static_cast<double>(I(v[0]) - local(v[2], v[1])));
    });
    t.rate_hz = t.samples > 1 ? static_cast<double>(t.samples - 1) / NsToSeconds(last - first) : 0.0;
    // robot/command is exclusive: the recorder sees the owner's samples only, so a writer's
    // gaps are the times it did not own the topic, not losses.
    t.lost = topic == beatsync::topics::kRobotCommand.name ? -1 : lost[topic];
    t.deadline_misses = misses[topic];
    t.deadline_misses_in_host_stalls = misses_in_stalls[topic];
    t.deadline_misses_before_start = misses_before_start[topic];
    t.transport_ms = Summarize(tr);
    if (t.lost > 0) r.samples_lost += t.lost;
    r.topics.push_back(t);
  }
  if (db.HasTable(TableName(beatsync::topics::kHealth.name)))
    db.Query("SELECT node, avg(cpu_percent), max(cpu_percent), max(rss_kb) FROM health WHERE status != 'STOPPING' GROUP BY node ORDER BY node",
             [&](const std::vector<Value>& v) { r.cpu.push_back({S(v[0]), D(v[1]), D(v[2]), I(v[3])}); });
  if (db.HasTable(TableName(beatsync::topics::kSecurityEvent.name)))
    db.Query("SELECT stamp_published_ns, source_id, kind, topic, detail FROM " + TableName(beatsync::topics::kSecurityEvent.name) +
                 " ORDER BY stamp_published_ns",
             [&](const std::vector<Value>& v) {
               r.security_events.push_back({run_s(local(v[1], v[0])), S(v[1]), S(v[2]), S(v[3]), S(v[4])});
             });
  if (db.HasTable("safety_mode")) {
    std::string last_mode, last_reason;
    db.Query("SELECT stamp_published_ns, mode, reason, source_id FROM safety_mode ORDER BY stamp_published_ns", [&](const std::vector<Value>& v) {
      if (S(v[1]) == last_mode && S(v[2]) == last_reason) return;
      last_mode = S(v[1]);
      last_reason = S(v[2]);
      const bool retraction = !r.safety.empty() && r.safety.back().mode == "TRACKING" && last_mode == "RETRACT";
      r.safety.push_back({run_s(local(v[3], v[0])), last_mode, last_reason});
      if (retraction) {
        ++r.safety_retractions;
        if (in_stall(r.safety.back().t_s)) ++r.safety_retractions_in_host_stalls;
      }
    });
  }
  return r;
}

std::string FormatReport(const RunReport& r) {
  std::string out;
  char line[512];
  auto add = [&](const char* fmt, auto... a) {
    std::snprintf(line, sizeof line, fmt, a...);
    out += line;
  };
  auto get = [&](const char* k) { return r.run.count(k) ? r.run.at(k) : std::string("?"); };
  add("\nLive tracking, %s (seed %s, method '%s'): error = (tool - POI) - surgeon offset, mm, t = %.1f .. %.1f s\n",
      get("scenario").c_str(), get("seed").c_str(), get("method").c_str(), r.window_start_s, r.window_end_s);
  add("  %8s %8s %8s %8s %8s\n", "MAE", "ISE", "peak", "RMS", "samples");
  add("  %8.3f %8.3f %8.3f %8.3f %8zu\n", r.tracking.mae, r.tracking.ise, r.tracking.peak, r.tracking.rms, r.tracking.count);
  if (r.retracting_states > 0 || r.approaching_states > 0 || r.holding_states > 0) {
    add("  (the robot was retracting in %d of those states, holding the tool itself in %d, and the law closing in after a "
        "re-engagement in %d; the others:)\n",
        r.retracting_states, r.holding_states, r.approaching_states);
    const ErrorMetrics& f = r.tracking_following;
    add("  %8.3f %8.3f %8.3f %8.3f %8zu  while following\n", f.mae, f.ise, f.peak, f.rms, f.count);
  }
  add("  tool past the tissue (tool - true POI, > 0 beyond the surface): furthest %.3f mm at t = %.2f s\n",
      r.max_past_tissue_mm, r.max_past_tissue_t_s);
  if (r.states_without_truth > 0)
    add("  (%d robot states left out: no sim/truth around them, e.g. the cart link cut)\n", r.states_without_truth);
  add("\nPipeline stages, ms (from the samples' stamps)\n");
  add("  %-11s %7s %7s %7s %7s  %s\n", "hop", "p50", "p99", "max", "n", "spans");
  for (const auto& h : r.hops)
    add("  %-11s %7.3f %7.3f %7.3f %7zu  %s\n", h.hop.c_str(), h.ms.p50, h.ms.p99, h.ms.max, h.ms.count, h.measures.c_str());
  add("\nTopics: one-way DDS latency to the recorder (reception - published), deadline misses, loss\n");
  add("  %-18s %8s %8s %8s %8s %9s %6s\n", "topic", "samples", "rate Hz", "p50 ms", "p99 ms", "deadline", "lost");
  for (const auto& t : r.topics) {
    char lost[32];
    if (t.lost < 0) std::snprintf(lost, sizeof lost, "%s", "n/a*");
    else std::snprintf(lost, sizeof lost, "%lld", static_cast<long long>(t.lost));
    add("  %-18s %8lld %8.1f %8.3f %8.3f %9lld %6s\n", t.topic.c_str(), static_cast<long long>(t.samples), t.rate_hz,
        t.transport_ms.p50, t.transport_ms.p99, static_cast<long long>(t.deadline_misses), lost);
  }
  add("  (* robot/command has exclusive ownership: the recorder sees only the owner's samples)\n");
  if (!r.command_sources.empty()) {
    add("  robot states by the command they applied (command_source):");
    for (const auto& [source, n] : r.command_sources) add(" %s %lld", source.c_str(), static_cast<long long>(n));
    add("\n");
  }
  add("  security events (security/event): %zu\n", r.security_events.size());
  std::size_t shown_events = 0;
  for (const auto& e : r.security_events)
    if (shown_events++ < 12)
      add("    t = %.2f s %s: %s %s %s\n", e.t_s, e.source.c_str(), e.kind.c_str(), e.topic.c_str(), e.detail.c_str());
  if (r.security_events.size() > 12) add("    ...\n");
  for (const auto& [host, o] : r.clock_offsets)
    add("  host %s: its clock %+.3f ms from the recorder's (median of %zu estimates); its stamps corrected by it\n", host.c_str(),
        1e-6 * static_cast<double>(o.first), o.second);
  if (!r.host_probe.empty()) {
    std::int64_t total = 0;
    for (const auto& t : r.topics) total += t.deadline_misses;
    const std::int64_t unexplained = r.deadline_misses_unexplained();
    double worst = 0;
    for (const auto& st : r.host_stalls) worst = std::max(worst, st.ms);
    add("\nHost stalls (the recorder's probe: %s): %zu", r.host_probe.c_str(), r.host_stalls.size());
    if (!r.host_stalls.empty()) {
      add(", worst %.1f ms; at t =", worst);
      std::size_t shown = 0;
      for (const auto& st : r.host_stalls)
        if (shown++ < 12) add(" %.2f s (%.0f ms)", st.t_s, st.ms);
      if (r.host_stalls.size() > 12) add(" ...");
    }
    add("\n  deadline misses: %lld, of which %lld within %.0f ms of a host stall, %lld not\n", static_cast<long long>(total),
        static_cast<long long>(total - unexplained), r.stall_margin_s * 1e3, static_cast<long long>(unexplained));
    if (r.safety_retractions > 0)
      add("  safety retractions: %d, of which %d within %.0f ms of a host stall\n", r.safety_retractions,
          r.safety_retractions_in_host_stalls, r.stall_margin_s * 1e3);
  }
  std::int64_t before_start = 0;
  for (const auto& t : r.topics) before_start += t.deadline_misses_before_start;
  if (before_start > 0) {
    add("  deadline misses before t = 0 (nodes starting and matching, not counted above):");
    for (const auto& t : r.topics)
      if (t.deadline_misses_before_start > 0)
        add(" %s %lld", t.topic.c_str(), static_cast<long long>(t.deadline_misses_before_start));
    add("\n");
  }
  if (!r.cpu.empty()) {
    add("\nCPU per node, %% of one core (2 Hz health samples)\n");
    for (const auto& c : r.cpu)
      add("  %-20s mean %5.1f  max %5.1f  rss %6.1f MiB\n", c.node.c_str(), c.mean_percent, c.max_percent,
          static_cast<double>(c.max_rss_kb) / 1024.0);
  }
  if (!r.safety.empty()) {
    add("\nSafety mode changes\n");
    for (const auto& s : r.safety) add("  t = %7.3f s  %-9s %s\n", s.t_s, s.mode.c_str(), s.reason.c_str());
  }
  return out;
}

}  // namespace beatsync::recorder
