#include "beatsync/simulator/scenario.hpp"

#include <algorithm>
#include <filesystem>

#include "beatsync/common/error.hpp"
#include "beatsync/ecg_detector/wfdb.hpp"

namespace beatsync::sim {

using config::InRange;
using config::IntInRange;
using config::NonNegative;
using config::Positive;
using config::Schema;

void RateChange::Describe(Schema<RateChange>& s) {
  s.Field("t_s", &RateChange::t_s, "when the change starts, s", NonNegative());
  s.Field("rate_bpm", &RateChange::rate_bpm, "new mean heart rate, bpm", InRange(20.0, 250.0));
  s.Field("ramp_s", &RateChange::ramp_s, "reached linearly over this time, s (0: a step)", NonNegative());
}

void HrvConfig::Describe(Schema<HrvConfig>& s) {
  s.Field("rsa_fraction", &HrvConfig::rsa_fraction, "respiratory sinus arrhythmia, fraction of RR", InRange(0.0, 0.3));
  s.Field("random_sd_fraction", &HrvConfig::random_sd_fraction, "random RR variation sd, fraction of RR",
          InRange(0.0, 0.3));
  s.Field("random_correlation", &HrvConfig::random_correlation, "AR(1) beat-to-beat correlation of the random part",
          InRange(0.0, 0.99));
}

void BeatMotionConfig::Describe(Schema<BeatMotionConfig>& s) {
  s.Field("peak_to_peak_mm", &BeatMotionConfig::peak_to_peak_mm, "heartbeat motion peak-to-peak, mm",
          InRange(0.0, 50.0));
  s.Field("rms_mm", &BeatMotionConfig::rms_mm, "if > 0, heartbeat motion RMS instead of peak-to-peak, mm",
          InRange(0.0, 30.0));
  s.Field("harmonics", &BeatMotionConfig::harmonics, "Fourier harmonics of the beat template",
          [](const int& h) { return (h >= 6 && h <= 40) ? std::string() : std::string("must be in [6, 40]"); });
  s.Field("systole_s", &BeatMotionConfig::systole_s, "systole duration at the initial rate, s", InRange(0.1, 0.6));
  s.Field("emd_s", &BeatMotionConfig::emd_s, "electromechanical delay, R wave to motion onset, s", InRange(0.0, 0.4));
  s.Field("amplitude_sd", &BeatMotionConfig::amplitude_sd, "beat-to-beat amplitude variation, fraction",
          InRange(0.0, 0.5));
  s.Field("shape_sd", &BeatMotionConfig::shape_sd, "beat-to-beat shape variation, fraction", InRange(0.0, 0.5));
  s.Enum("diastole", &BeatMotionConfig::diastole,
         "how a beat's motion fits its RR: stretched (over its own RR) or paced (at the previous RR's "
         "pace, the diastasis absorbing the rest)",
         {{"stretched", DiastoleTiming::kStretched}, {"paced", DiastoleTiming::kPaced}});
  s.Check("peak_to_peak_mm", [](const BeatMotionConfig& m) {
    return (m.peak_to_peak_mm > 0 || m.rms_mm > 0) ? std::string()
                                                   : std::string("either peak_to_peak_mm or rms_mm must be > 0");
  });
}

void HeartConfig::Describe(Schema<HeartConfig>& s) {
  s.Field("rate_bpm", &HeartConfig::rate_bpm, "mean heart rate at t = 0, bpm", InRange(20.0, 250.0));
  s.List("rate_changes", &HeartConfig::rate_changes, "scheduled rate steps and ramps");
  s.Group("hrv", &HeartConfig::hrv, "heart-rate variability");
  s.Group("motion", &HeartConfig::motion, "POI motion within a beat");
  s.Field("mitdb_record", &HeartConfig::mitdb_record,
          "MIT-BIH record (path without extension) for real beat times and types; empty: the RR process");
  s.Field("mitdb_start_s", &HeartConfig::mitdb_start_s, "start offset in the record, s", NonNegative());
  s.Check("rate_changes", [](const HeartConfig& h) -> std::string {
    for (std::size_t i = 1; i < h.rate_changes.size(); ++i)
      if (h.rate_changes[i].t_s < h.rate_changes[i - 1].t_s) return "must be in increasing t_s";
    return {};
  });
}

void BreathingConfig::Describe(Schema<BreathingConfig>& s) {
  s.Field("rate_hz", &BreathingConfig::rate_hz, "breathing frequency, Hz", InRange(0.05, 1.0));
  s.Field("rate_sd_fraction", &BreathingConfig::rate_sd_fraction, "breath-to-breath period variation",
          InRange(0.0, 0.3));
  s.Field("rms_mm", &BreathingConfig::rms_mm, "baseline shift RMS, mm (0: none)", InRange(0.0, 30.0));
  s.Field("amplitude_modulation", &BreathingConfig::amplitude_modulation,
          "heartbeat amplitude modulation depth at the breathing rate", InRange(0.0, 0.5));
}

void EcgConfig::Describe(Schema<EcgConfig>& s) {
  s.Field("sample_rate_hz", &EcgConfig::sample_rate_hz, "ECG sampling rate, Hz", InRange(100.0, 10000.0));
  s.Field("r_amplitude_mv", &EcgConfig::r_amplitude_mv, "R wave amplitude, mV", InRange(0.1, 5.0));
  s.Field("noise_mv", &EcgConfig::noise_mv, "white noise sd, mV", InRange(0.0, 2.0));
  s.Field("baseline_wander_mv", &EcgConfig::baseline_wander_mv, "baseline wander amplitude, mV", InRange(0.0, 2.0));
  s.Field("powerline_mv", &EcgConfig::powerline_mv, "50 Hz interference amplitude, mV", InRange(0.0, 1.0));
  s.Field("block_s", &EcgConfig::block_s, "duration of one published block of samples, s", InRange(0.001, 1.0));
}

void SensorConfig::Describe(Schema<SensorConfig>& s) {
  s.Field("rate_hz", &SensorConfig::rate_hz, "frame / sample rate, Hz", InRange(1.0, 5000.0));
  s.Field("delay_s", &SensorConfig::delay_s, "acquisition + processing delay, s", InRange(0.0, 2.0));
  s.Field("delay_jitter_s", &SensorConfig::delay_jitter_s, "uniform jitter added to the delay, s", InRange(0.0, 0.5));
  s.Field("noise_mm", &SensorConfig::noise_mm, "measurement noise sd, mm", InRange(0.0, 10.0));
  s.Field("dropout_probability", &SensorConfig::dropout_probability, "chance a frame gives no measurement",
          InRange(0.0, 0.9));
  s.Field("outlier_probability", &SensorConfig::outlier_probability, "chance a measurement is an outlier",
          InRange(0.0, 0.5));
  s.Field("outlier_mm", &SensorConfig::outlier_mm, "outlier size, mm", InRange(0.0, 50.0));
}

void ArrhythmiaConfig::Describe(Schema<ArrhythmiaConfig>& s) {
  s.Field("pvc_probability", &ArrhythmiaConfig::pvc_probability, "chance a beat is a premature ventricular beat",
          InRange(0.0, 0.5));
  s.Field("pvc_prematurity", &ArrhythmiaConfig::pvc_prematurity, "how early a PVC comes, fraction of RR",
          InRange(0.05, 0.7));
  s.Field("record", &ArrhythmiaConfig::record,
          "WFDB record (path without extension, from the scenario's folder) whose annotated beats replace the RR "
          "process (empty: the RR process)");
  s.Field("record_from_s", &ArrhythmiaConfig::record_from_s, "where in the record the scenario starts, s",
          InRange(0.0, 1e6));
  s.Field("record_at_s", &ArrhythmiaConfig::record_at_s,
          "the record's beats begin at this run time, within the RR process (0: they replace it from the start), s",
          InRange(0.0, 86400.0));
  s.Field("record_for_s", &ArrhythmiaConfig::record_for_s,
          "the record's beats last this long, then the RR process resumes (0: to the end), s", InRange(0.0, 86400.0));
}

std::vector<AnnotatedBeat> SpliceEpisode(const std::vector<AnnotatedBeat>& rr, const std::vector<AnnotatedBeat>& episode,
                                         double at_s, double for_s) {
  std::vector<AnnotatedBeat> out;
  std::size_t i = 0;
  for (; i < rr.size() && rr[i].time_s < at_s; ++i) out.push_back(rr[i]);
  if (episode.empty()) return rr;
  // The episode's first beat where the process's next one would have come.
  const double first = i < rr.size() ? rr[i].time_s : (out.empty() ? at_s : out.back().time_s + 1.0);
  const double shift = first - episode.front().time_s;
  double last = first;
  for (const auto& b : episode) {
    if (for_s > 0 && b.time_s - episode.front().time_s >= for_s) break;
    out.push_back({b.time_s + shift, b.type});
    last = b.time_s + shift;
  }
  if (for_s <= 0) return out;
  // The process again, its next beat one of its own intervals after the episode's last.
  std::size_t j = i;
  while (j < rr.size() && rr[j].time_s <= last) ++j;
  if (j >= rr.size()) return out;
  const double interval = j > 0 ? rr[j].time_s - rr[j - 1].time_s : 1.0;
  const double resume_shift = last + interval - rr[j].time_s;
  for (; j < rr.size(); ++j) out.push_back({rr[j].time_s + resume_shift, rr[j].type});
  return out;
}

void LoadRecordedBeats(const std::string& base_dir, Scenario* s) {
  s->recorded_beats.clear();
  if (s->arrhythmia.record.empty()) return;
  std::filesystem::path record = s->arrhythmia.record;
  if (record.is_relative()) record = std::filesystem::path(base_dir) / record;
  const double span = s->arrhythmia.record_for_s > 0 ? s->arrhythmia.record_for_s
                                                     : std::max(1.0, s->duration_s - s->arrhythmia.record_at_s);
  s->recorded_beats = ReadRecordedBeats(record.lexically_normal().string(), s->arrhythmia.record_from_s, span);
}

std::vector<AnnotatedBeat> ReadRecordedBeats(const std::string& base, double from_s, double duration_s) {
  double rate = 360.0;
  try {
    if (std::filesystem::exists(base + ".hea")) {
      const auto hea = wfdb::ReadFileBytes(base + ".hea");
      rate = wfdb::ParseHeader(std::string(hea.begin(), hea.end()), base + ".hea").sampling_frequency;
    }
    std::vector<AnnotatedBeat> out;
    double last = -1;
    for (const auto& a : wfdb::ParseAnnotations(wfdb::ReadFileBytes(base + ".atr"), base + ".atr")) {
      if (!wfdb::IsBeat(a.code)) continue;
      const double t = static_cast<double>(a.sample) / rate;
      last = t;
      if (t < from_s || t > from_s + duration_s + 10.0) continue;
      char type = 'N';
      switch (wfdb::Mnemonic(a.code)) {
        case 'V': case 'E': case 'F': type = 'V'; break;
        case 'A': case 'a': case 'J': case 'S': case 'j': case 'e': type = 'A'; break;
        default: break;
      }
      out.push_back({t - from_s, type});
    }
    if (last < from_s + duration_s)
      throw InputError(base + ".atr: the record's beats end at " + config::FormatDouble(last) + " s, before record_from_s + duration_s = " +
                       config::FormatDouble(from_s + duration_s) + " s");
    return out;
  } catch (const wfdb::WfdbError& e) {
    throw InputError(std::string("arrhythmia.record: ") + e.what());
  }
}

void Scenario::Describe(Schema<Scenario>& s) {
  s.Field("name", &Scenario::name, "scenario name", config::NotEmpty());
  s.Field("source", &Scenario::source, "the paper and section it reproduces");
  s.Enum("paper", &Scenario::paper, "paper table printed beside ours",
         {{"none", PaperTable::kNone},
          {"bowthorpe2016", PaperTable::kBowthorpe2016},
          {"bowthorpe-multirate", PaperTable::kBowthorpeMultirate},
          {"bebek2007", PaperTable::kBebek2007}});
  s.Field("seed", &Scenario::seed, "random seed", IntInRange(0, 1'000'000'000));
  s.Field("duration_s", &Scenario::duration_s, "simulated duration, s", InRange(1.0, 7200.0));
  s.Field("poi_offset_mm", &Scenario::poi_offset_mm, "mean POI position in the robot frame, mm",
          InRange(-200.0, 200.0));
  s.Group("heart", &Scenario::heart, "the heart: beat times and motion");
  s.Group("breathing", &Scenario::breathing, "respiratory motion");
  s.Group("arrhythmia", &Scenario::arrhythmia, "premature beats");
  s.Group("ecg", &Scenario::ecg, "the simulated ECG");
  s.Group("sensor", &Scenario::sensor, "POI position sensor");
  s.Group("image", &Scenario::image, "synthetic ultrasound frames");
  s.Group("surgeon", &Scenario::surgeon, "scripted surgeon");
  s.Field("system", &Scenario::system, "system it runs under (config/system/NAME.yaml or a path)", config::NotEmpty());
  s.Field("bench_methods", &Scenario::bench_methods, "the bench's own rows: method files (empty: the system's method)");
  s.Field("bench_safety_monitor", &Scenario::bench_safety_monitor,
          "the bench runs the cardiac state machine and drops the prediction while it is in F");
}

Scenario LoadScenario(const std::string& name_or_file, const std::string& config_dir,
                      const std::vector<std::string>& overrides, std::int64_t seed) {
  const std::string path = config::ResolveNamedFile(name_or_file, config_dir, "scenarios", "scenario");
  Scenario s = config::LoadFile<Scenario>(path);
  for (const auto& o : overrides) config::ApplyOverride(s, o);
  if (seed >= 0) config::ApplyOverride(s, "seed=" + std::to_string(seed));
  LoadRecordedBeats(std::filesystem::path(path).parent_path().string(), &s);
  return s;
}

imaging::ScannerCalibration ScannerCalibrationOf(const Scenario& scenario) {
  imaging::ScannerCalibration c;
  c.registration = scenario.image.registration;
  c.axis_offset_mm = scenario.image.poi_mean_mm - scenario.poi_offset_mm;
  return c;
}

const char* ToString(PaperTable p) {
  switch (p) {
    case PaperTable::kNone: return "none";
    case PaperTable::kBowthorpe2016: return "bowthorpe2016";
    case PaperTable::kBowthorpeMultirate: return "bowthorpe-multirate";
    case PaperTable::kBebek2007: return "bebek2007";
  }
  return "?";
}

}  // namespace beatsync::sim
