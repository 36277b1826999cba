// beatsync-ecg-eval: scores the streaming detector on WFDB records (MIT-BIH) beat by beat
// after ANSI/AAMI EC57, its P and T waves on the simulator's synthetic ECG, or (--rhythm) the
// safety monitor's cardiac state machine on the detected waves against the ectopic beats.
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "beatsync/common/json_output.hpp"
#include "beatsync/common/node.hpp"
#include "beatsync/common/stats.hpp"
#include "beatsync/ecg_detector/detector.hpp"
#include "beatsync/ecg_detector/scorer.hpp"
#include "beatsync/ecg_detector/two_lead.hpp"
#include "beatsync/ecg_detector/wfdb.hpp"
#include "beatsync/safety_monitor/cardiac_state.hpp"
#include "beatsync/simulator/ecg.hpp"

namespace beatsync::ecg {
namespace {

struct RecordResult {
  std::string record;
  BeatScore whole, ec57;
  double duration_s = 0;
  double detect_s = 0;
  RhythmScore rhythm;
};

// The state machine on the waves as the live monitor gets them: in the order the detector
// decided them, time moving on in the detector's 20 ms blocks between them. Returns the F
// episodes.
std::vector<RhythmEpisode> RunStateMachine(const std::vector<EcgWaveEvent>& waves,
                                           const safety::CardiacStateConfig& config, double duration_s) {
  safety::CardiacStateMachine machine(config);
  std::vector<RhythmEpisode> episodes;
  double tick = 0;
  auto observe = [&](double now) {
    if (machine.irregular() && (episodes.empty() || episodes.back().end_s < 1e17))
      episodes.push_back({machine.irregular_since_s(), 1e18, safety::ToString(machine.cause()), machine.reason()});
    else if (!machine.irregular() && !episodes.empty() && episodes.back().end_s > 1e17)
      episodes.back().end_s = now;
  };
  for (const EcgWaveEvent& w : waves) {
    for (; tick + 0.02 <= w.detected_s; tick += 0.02) {
      machine.Tick(tick + 0.02);
      observe(tick + 0.02);
    }
    machine.OnWave(w);
    observe(w.detected_s);
  }
  for (; tick < duration_s; tick += 0.02) {
    machine.Tick(tick + 0.02);
    observe(tick + 0.02);
  }
  return episodes;
}

RecordResult Evaluate(const std::string& base, const std::string& name, int lead, int second_lead,
                      const DetectorOptions& options, const TwoLeadOptions& two_lead,
                      const safety::CardiacStateConfig* rhythm) {
  const wfdb::Record rec = wfdb::ReadRecord(base, "atr");
  if (lead < 0) {
    // The modified limb lead II where the record has it (record 114 has its leads swapped).
    lead = 0;
    for (int i = 0; i < rec.header.num_signals; ++i)
      if (rec.header.signals[static_cast<std::size_t>(i)].description == "MLII") lead = i;
  }
  if (lead < 0 || lead >= rec.header.num_signals)
    throw InputError(base + ".hea: no lead " + std::to_string(lead) + " (" + std::to_string(rec.header.num_signals) + " signals)");
  if (second_lead == -2) second_lead = lead == 0 ? 1 : 0;  // "other": the record's other lead
  if (second_lead >= rec.header.num_signals || second_lead == lead)
    throw InputError(base + ".hea: no second lead " + std::to_string(second_lead) + " besides lead " +
                     std::to_string(lead) + " (" + std::to_string(rec.header.num_signals) + " signals)");
  const double fs = rec.header.sampling_frequency;
  auto physical = [&](int l) {
    std::vector<float> v(rec.samples[static_cast<std::size_t>(l)].size());
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<float>(rec.Physical(l, i));
    return v;
  };
  const std::vector<float> x = physical(lead);
  const std::vector<float> x2 = second_lead >= 0 ? physical(second_lead) : std::vector<float>{};
  std::vector<double> beats;
  std::vector<AnnotatedBeat> labelled;
  std::string rhythm_now;
  std::vector<Interval> vf;  // ventricular flutter / fibrillation: '[' .. ']'
  for (const auto& a : rec.annotations) {
    const double t = static_cast<double>(a.sample) / fs;
    if (wfdb::IsBeat(a.code)) {
      beats.push_back(t);
      labelled.push_back({t, wfdb::Mnemonic(a.code), rhythm_now});
    }
    if (wfdb::Mnemonic(a.code) == '+') rhythm_now = a.aux.substr(0, a.aux.find('\0'));
    if (a.code == 32) vf.push_back({t, 1e18});
    if (a.code == 33 && !vf.empty()) vf.back().end_s = t;
  }
  std::vector<EcgWaveEvent> waves;
  const auto t0 = std::chrono::steady_clock::now();
  // Blocks of 20 ms, as the live system streams them.
  const std::size_t block = std::max<std::size_t>(1, static_cast<std::size_t>(0.02 * fs));
  if (second_lead >= 0) {
    TwoLeadDetector det(fs, options, two_lead);
    for (std::size_t i = 0; i < x.size(); i += block)
      det.Push(x.data() + i, x2.data() + i, std::min(block, x.size() - i), static_cast<double>(i) / fs, &waves);
  } else {
    EcgDetector det(fs, options);
    for (std::size_t i = 0; i < x.size(); i += block)
      det.Push(x.data() + i, std::min(block, x.size() - i), static_cast<double>(i) / fs, &waves);
  }
  RecordResult r;
  r.detect_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.record = name;
  r.duration_s = static_cast<double>(x.size()) / fs;
  r.whole = ScoreBeats(beats, waves, 0.15, 0.0, 1e18, vf);
  r.ec57 = ScoreBeats(beats, waves, 0.15, 300.0, 1e18, vf);
  if (rhythm) r.rhythm = ScoreRhythm(labelled, RunStateMachine(waves, *rhythm, r.duration_s), r.duration_s, 0.4, 10, vf);
  return r;
}

std::vector<std::string> RecordsOf(const std::string& db, const std::string& list) {
  std::vector<std::string> out;
  if (!list.empty()) {
    std::stringstream ss(list);
    std::string r;
    while (std::getline(ss, r, ',')) out.push_back(r);
    return out;
  }
  std::ifstream in(db + "/RECORDS");
  if (in) {
    std::string r;
    while (in >> r) out.push_back(r);
    return out;
  }
  for (const auto& e : std::filesystem::directory_iterator(db))
    if (e.path().extension() == ".hea") out.push_back(e.path().stem().string());
  std::sort(out.begin(), out.end());
  return out;
}

nlohmann::json ScoreJson(const BeatScore& s) {
  return {{"tp", s.tp}, {"fn", s.fn}, {"fp", s.fp}, {"se", s.sensitivity_pct()}, {"ppv", s.ppv_pct()}};
}

nlohmann::json RhythmJson(const RhythmScore& s, bool list_errors) {
  std::vector<double> ms;
  for (double d : s.delay_s) ms.push_back(1e3 * d);
  const Summary d = Summarize(ms);
  nlohmann::json j = {{"ectopic_beats", s.ectopic}, {"found", s.found}, {"sensitivity_pct", s.sensitivity_pct()},
                      {"entries", s.entries}, {"false_entries", s.false_entries},
                      {"false_entries_in_sinus_rhythm", s.false_in_sinus}, {"hours", s.hours},
                      {"false_alarms_per_hour", s.false_per_hour()}, {"time_in_f_pct", s.time_in_f_pct()}, {"delay_ms_median", ms.empty() ? 0.0 : d.p50},
                      {"delay_ms_p95", ms.empty() ? 0.0 : d.p95}, {"delays", ms.size()},
                      {"false_entries_by_cause", s.false_by_cause}};
  if (list_errors) {
    j["missed_s"] = s.missed_s;
    j["false_entry_s"] = s.false_entry_s;
    j["episodes"] = nlohmann::json::array();
    for (const auto& e : s.episodes)
      j["episodes"].push_back({{"begin_s", e.begin_s}, {"end_s", std::min(e.end_s, 3600.0 * s.hours)}, {"reason", e.reason}});
  }
  return j;
}

void PrintRhythm(std::FILE* out, const std::vector<RecordResult>& results, const RhythmScore& total) {
  std::fprintf(out, "\nRhythm: the cardiac state machine's entries into F against the ectopic beats (A a J S V E F)\n");
  std::fprintf(out, "%-8s | %7s %7s %8s | %7s %7s %8s | %9s %9s | %6s\n", "record", "ectopic", "found", "Se %", "entries",
               "false", "false/h", "delay p50", "p95 ms", "F %");
  auto row = [&](const std::string& name, const RhythmScore& s) {
    std::vector<double> ms;
    for (double d : s.delay_s) ms.push_back(1e3 * d);
    const Summary d = Summarize(ms);
    std::fprintf(out, "%-8s | %7ld %7ld %8.2f | %7ld %7ld %8.2f | %9.0f %9.0f | %6.1f\n", name.c_str(), s.ectopic, s.found,
                 s.sensitivity_pct(), s.entries, s.false_entries, s.false_per_hour(), ms.empty() ? 0.0 : d.p50,
                 ms.empty() ? 0.0 : d.p95, s.time_in_f_pct());
  };
  for (const auto& r : results) row(r.record, r.rhythm);
  row("total", total);
  std::fprintf(out, "false entries: %ld (%ld where the reference rhythm is sinus or paced), %.1f h; by cause:", total.false_entries,
               total.false_in_sinus, total.hours);
  for (const auto& [cause, n] : total.false_by_cause) std::fprintf(out, " %s %ld,", cause.c_str(), n);
  std::fprintf(out, "\n");
}

int RunDatabase(const std::string& db, const std::string& list, int lead, int second_lead, const std::string& json_path,
                const DetectorOptions& options, const TwoLeadOptions& two_lead, bool list_errors,
                const safety::CardiacStateConfig* rhythm) {
  const auto records = RecordsOf(db, list);
  if (records.empty()) throw InputError(db + ": no records (no RECORDS file and no .hea)");
  std::vector<RecordResult> results;
  BeatScore whole, ec57;
  RhythmScore rhythm_total;
  double duration = 0, detect = 0;
  for (std::size_t i = 0; i < records.size(); ++i) {
    std::fprintf(stderr, "\recg-eval: %zu/%zu %s   ", i + 1, records.size(), records[i].c_str());
    std::fflush(stderr);
    results.push_back(Evaluate(db + "/" + records[i], records[i], lead, second_lead, options, two_lead, rhythm));
    whole.Add(results.back().whole);
    rhythm_total.Add(results.back().rhythm);
    ec57.Add(results.back().ec57);
    duration += results.back().duration_s;
    detect += results.back().detect_s;
  }
  std::fprintf(stderr, "\n");
  std::vector<double> lat_ms;
  for (double l : whole.latency_s) lat_ms.push_back(1000.0 * l);
  const Summary lat = Summarize(lat_ms);
  const bool quiet = json_path == "-";
  std::FILE* out = quiet ? stderr : stdout;
  std::fprintf(out, "%-8s | %7s %5s %5s %8s %8s | %7s %5s %5s %8s %8s\n", "record", "TP", "FN", "FP", "Se %", "+P %",
               "TP", "FN", "FP", "Se %", "+P %");
  std::fprintf(out, "%-8s | %-38s | %-38s\n", "", "whole record", "EC57 (first 5 min excluded)");
  for (const auto& r : results)
    std::fprintf(out, "%-8s | %7ld %5ld %5ld %8.3f %8.3f | %7ld %5ld %5ld %8.3f %8.3f\n", r.record.c_str(), r.whole.tp,
                 r.whole.fn, r.whole.fp, r.whole.sensitivity_pct(), r.whole.ppv_pct(), r.ec57.tp, r.ec57.fn, r.ec57.fp,
                 r.ec57.sensitivity_pct(), r.ec57.ppv_pct());
  std::fprintf(out, "%-8s | %7ld %5ld %5ld %8.3f %8.3f | %7ld %5ld %5ld %8.3f %8.3f\n", "gross", whole.tp, whole.fn,
               whole.fp, whole.sensitivity_pct(), whole.ppv_pct(), ec57.tp, ec57.fn, ec57.fp, ec57.sensitivity_pct(),
               ec57.ppv_pct());
  std::fprintf(out, "detection latency (decision - beat): median %.1f ms, p95 %.1f ms; %.0f x real time (%.1f h of ECG in %.2f s)\n",
               lat.p50, lat.p95, duration / detect, duration / 3600, detect);
  if (rhythm) PrintRhythm(out, results, rhythm_total);
  nlohmann::json j;
  j["records"] = nlohmann::json::array();
  for (const auto& r : results) {
    nlohmann::json jr = ScoreJson(r.whole);
    jr["record"] = r.record;
    jr["ec57"] = ScoreJson(r.ec57);
    if (list_errors) {
      jr["fn_s"] = r.whole.fn_times_s;  // the missed reference beats, s from the record's start
      jr["fp_s"] = r.whole.fp_times_s;  // the detections that match no beat
    }
    j["records"].push_back(jr);
  }
  j["gross"] = ScoreJson(whole);
  j["gross"]["latency_ms_median"] = lat.p50;
  j["gross"]["latency_ms_p95"] = lat.p95;
  j["gross_ec57"] = ScoreJson(ec57);
  j["realtime_factor"] = duration / detect;
  if (rhythm) {
    nlohmann::json rj = {{"records", nlohmann::json::array()}, {"total", RhythmJson(rhythm_total, false)}};
    for (const auto& r : results) {
      nlohmann::json jr = RhythmJson(r.rhythm, list_errors);
      jr["record"] = r.record;
      rj["records"].push_back(jr);
    }
    j["rhythm"] = rj;
  }
  WriteJson(json_path, j);
  return 0;
}

int RunSynthetic(const std::string& config_dir, const std::string& scenario, const std::vector<double>& noise_levels,
                 double rate, std::int64_t seeds, const DetectorOptions& options, const std::string& json_path) {
  std::FILE* out = json_path == "-" ? stderr : stdout;
  nlohmann::json j = {{"scenario", scenario}, {"rate_hz", rate}, {"seeds", seeds}, {"rows", nlohmann::json::array()}};
  std::fprintf(out, "P and T waves on the simulated ECG (%g Hz, 60 s per seed, %lld seeds, %s heart)\n", rate,
              static_cast<long long>(seeds), scenario.c_str());
  std::fprintf(out, "%-9s | %-34s | %-34s | %-20s\n", "noise mV", "P: Se %, error mean +- sd ms", "T: Se %, error mean +- sd ms",
              "QRS: Se %, +P %");
  for (double noise : noise_levels) {
    WaveScore p, t;
    BeatScore q;
    for (std::int64_t seed = 1; seed <= seeds; ++seed) {
      const sim::Scenario sc = sim::LoadScenario(
          scenario, config_dir,
          {"ecg.noise_mv=" + std::to_string(noise), "ecg.sample_rate_hz=" + std::to_string(rate), "duration_s=60"}, seed);
      sim::HeartSimulator heart(sc);
      sim::EcgSynthesizer ecg(sc, heart);
      EcgDetector det(rate, options);
      std::vector<EcgWaveEvent> waves;
      const auto x = ecg.Next(static_cast<std::size_t>(60 * rate));
      det.Push(x.data(), x.size(), 0.0, &waves);
      std::vector<double> tp, tt, tq;
      for (const auto& w : ecg.waves()) {
        if (w.kind == EcgWaveKind::kP) tp.push_back(w.time_s);
        if (w.kind == EcgWaveKind::kT) tt.push_back(w.time_s);
        if (w.kind == EcgWaveKind::kQrs) tq.push_back(w.time_s);
      }
      auto add = [](WaveScore& a, const WaveScore& b) {
        a.truth += b.truth;
        a.matched += b.matched;
        a.extra += b.extra;
        a.timing_error_s.insert(a.timing_error_s.end(), b.timing_error_s.begin(), b.timing_error_s.end());
      };
      // From 3 s (the detector learns for 2 s) to 59 s.
      add(p, ScoreWaves(tp, waves, EcgWaveKind::kP, 0.1, 3, 59));
      add(t, ScoreWaves(tt, waves, EcgWaveKind::kT, 0.1, 3, 59));
      q.Add(ScoreBeats(tq, waves, 0.15, 3, 59));
    }
    auto ms = [](const WaveScore& s) {
      std::vector<double> v;
      for (double e : s.timing_error_s) v.push_back(1000 * e);
      return Summarize(v);
    };
    const Summary ps = ms(p), ts = ms(t);
    std::fprintf(out, "%-9.3f | %6.2f, %+6.1f +- %5.1f (%ld extra) | %6.2f, %+6.1f +- %5.1f (%ld extra) | %6.2f, %6.2f\n", noise,
                p.sensitivity_pct(), ps.mean, ps.stddev, p.extra, t.sensitivity_pct(), ts.mean, ts.stddev, t.extra,
                q.sensitivity_pct(), q.ppv_pct());
    auto wave = [](const WaveScore& w, const Summary& e) {
      return nlohmann::json{{"sensitivity_pct", w.sensitivity_pct()}, {"error_ms_mean", e.mean},
                            {"error_ms_sd", e.stddev}, {"extra", w.extra}};
    };
    j["rows"].push_back({{"noise_mv", noise}, {"p", wave(p, ps)}, {"t", wave(t, ts)},
                         {"qrs", {{"sensitivity_pct", q.sensitivity_pct()}, {"ppv_pct", q.ppv_pct()}}}});
  }
  WriteJson(json_path, j);
  return 0;
}

}  // namespace
}  // namespace beatsync::ecg

int main(int argc, char** argv) {
  using namespace beatsync;
  CLI::App app{"beatsync-ecg-eval: score the ECG wave detector (EC57 on WFDB records; P/T on synthetic ECG)"};
  std::string db, records, json_path, config_dir = DefaultConfigDir();
  int lead = -1;
  bool synthetic = false, list_errors = false;
  std::vector<std::string> sets;
  std::vector<double> noise = {0.01, 0.03, 0.1, 0.2};
  double rate = 360;
  std::int64_t seeds = 5;
  app.add_option("--db", db, "Folder of WFDB records (e.g. data/mitdb, from PhysioNet: docs/operations.md)");
  app.add_option("--records", records, "Comma-separated records (default: the folder's RECORDS)");
  app.add_option("--lead", lead, "Signal to detect on (default: the one named MLII, else 0)");
  std::string second_lead = "none";
  std::vector<std::string> two_lead_sets;
  app.add_option("--second-lead", second_lead,
                 "Also detect on this signal and fill the beats the first lead missed: an index, 'other' (the "
                 "record's other lead) or 'none'")
      ->capture_default_str();
  app.add_option("--two-lead-set", two_lead_sets, "Override one two-lead option: key=value (repeatable), e.g. min_agreement=0.9");
  app.add_option("--json", json_path, "Write the scores as JSON (- for stdout)");
  app.add_option("--set", sets, "Override one detector option: key=value (repeatable), e.g. threshold_fraction=0.25");
  app.add_flag("--errors", list_errors,
               "JSON: list each record's missed beats (fn_s) and false detections (fp_s); with --rhythm its missed "
               "ectopic beats (missed_s) and false entries into F (false_entry_s)");
  bool rhythm = false;
  std::vector<std::string> rhythm_sets;
  auto* rhythm_flag = app.add_flag("--rhythm", rhythm,
                                   "Also run the safety monitor's cardiac state machine on the waves and score its "
                                   "entries into F (irregularity) against the ectopic beats");
  app.add_option("--rhythm-set", rhythm_sets,
                 "Override one state-machine option: key=value (repeatable; the safety monitor's 'cardiac' keys)")
      ->needs(rhythm_flag);
  auto* synthetic_flag = app.add_flag("--synthetic", synthetic, "Score P and T waves on the simulated ECG instead");
  app.add_option("--noise", noise, "Synthetic: noise levels, mV")->capture_default_str()->needs(synthetic_flag);
  app.add_option("--rate", rate, "Synthetic: sampling rate, Hz")->capture_default_str()->needs(synthetic_flag);
  app.add_option("--seeds", seeds, "Synthetic: seeds per noise level")->capture_default_str()->needs(synthetic_flag);
  std::string scenario = "bowthorpe2016-us";
  app.add_option("--scenario", scenario, "Synthetic: the scenario whose heart beats (name or YAML file)")
      ->capture_default_str()
      ->needs(synthetic_flag);
  app.add_option("--config-dir", config_dir, "Root of config/")->capture_default_str();
  return RunProgram("beatsync-ecg-eval", app, [&] {
    app.parse(argc, argv);
    ecg::DetectorOptions options;
    for (const auto& a : sets) config::ApplyOverride(options, a);
    if (synthetic) return ecg::RunSynthetic(config_dir, scenario, noise, rate, seeds, options, json_path);
    if (db.empty()) throw InputError("give --db DIR (or --synthetic)");
    try {
      ecg::TwoLeadOptions two_lead;
      for (const auto& a : two_lead_sets) config::ApplyOverride(two_lead, a, "--two-lead-set");
      int second = -1;
      if (second_lead == "other") {
        second = -2;
      } else if (second_lead != "none") {
        try {
          std::size_t used = 0;
          second = std::stoi(second_lead, &used);
          if (used != second_lead.size() || second < 0) throw std::invalid_argument("");
        } catch (const std::exception&) {
          throw InputError("--second-lead '" + second_lead + "': give a signal index, 'other' or 'none'");
        }
      }
      safety::CardiacStateConfig cardiac;
      for (const auto& a : rhythm_sets) config::ApplyOverride(cardiac, a, "--rhythm-set");
      return ecg::RunDatabase(db, records, lead, second, json_path, options, two_lead, list_errors,
                              rhythm ? &cardiac : nullptr);
    } catch (const wfdb::WfdbError& e) {
      throw InputError(e.what());
    }
  });
}
