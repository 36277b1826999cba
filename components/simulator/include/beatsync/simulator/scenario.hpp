// A scenario: the simulated world (heart, breathing, ECG, position sensor, surgeon) and the
// name of the system that runs in it (config/system/, beatsync/system/system.hpp). Loaded from config/scenarios/<name>.yaml or any file
// of the same shape; `beatsync-bench scenario show NAME` prints one fully resolved.
//
// Units: motion in millimetres, time in seconds, ECG in millivolts (as the papers report).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "beatsync/common/config.hpp"
#include "beatsync/haptic_master/surgeon_script.hpp"
#include "beatsync/simulator/ultrasound.hpp"

namespace beatsync::sim {

// A change of the mean heart rate at t_s, reached linearly over ramp_s (0: a step).
struct RateChange {
  double t_s = 0.0;
  double rate_bpm = 60.0;
  double ramp_s = 0.0;
  static void Describe(config::Schema<RateChange>& s);
};

// Heart-rate variability of the RR process.
struct HrvConfig {
  double rsa_fraction = 0.02;         // respiratory sinus arrhythmia: RR modulation at the breathing rate
  double random_sd_fraction = 0.02;   // random RR variation, sd as a fraction of RR
  double random_correlation = 0.5;    // beat-to-beat correlation of the random part (AR(1))
  static void Describe(config::Schema<HrvConfig>& s);
};

// Motion of the POI within a beat.
// How a beat's motion fits its RR interval.
enum class DiastoleTiming {
  kStretched,  // the beat's whole motion spans its own RR: systole scales with sqrt(RR), the
               // rest of the motion is compressed or stretched uniformly to the next beat
  kPaced,      // systole and relaxation run at the pace set by the previous RR (known when the
               // beat starts); the diastasis absorbs the difference; a beat cut short by an early
               // ventricular beat hands its wall position to that beat's contraction
};

struct BeatMotionConfig {
  double peak_to_peak_mm = 10.0;      // template peak-to-peak (used when rms_mm is 0)
  double rms_mm = 0.0;                // if > 0: scale the heartbeat component to this RMS instead
  int harmonics = 8;                  // Fourier harmonics of the beat template
  double systole_s = 0.30;            // systole duration at the initial rate (scales with sqrt(RR))
  double emd_s = 0.17;                // electromechanical delay: R wave to motion onset
  double amplitude_sd = 0.03;         // beat-to-beat amplitude variation (fraction)
  double shape_sd = 0.04;             // beat-to-beat shape variation (fraction of each harmonic)
  DiastoleTiming diastole = DiastoleTiming::kStretched;  // how a beat's motion fits its RR
  static void Describe(config::Schema<BeatMotionConfig>& s);
};

struct HeartConfig {
  double rate_bpm = 64.0;             // mean heart rate at t = 0
  std::vector<RateChange> rate_changes;
  HrvConfig hrv;
  BeatMotionConfig motion;
  std::string mitdb_record;           // if set: beat times and types from this MIT-BIH record (path without extension)
  double mitdb_start_s = 0.0;         // where in the record the run starts
  static void Describe(config::Schema<HeartConfig>& s);
};

struct BreathingConfig {
  double rate_hz = 0.25;              // breathing frequency
  double rate_sd_fraction = 0.05;     // breath-to-breath period variation
  double rms_mm = 0.0;                // baseline shift RMS (0: no breathing motion)
  double amplitude_modulation = 0.1;  // heartbeat amplitude modulation depth at the breathing rate
  static void Describe(config::Schema<BreathingConfig>& s);
};

struct EcgConfig {
  double sample_rate_hz = 360.0;
  double r_amplitude_mv = 1.2;
  double noise_mv = 0.015;            // white noise sd
  double baseline_wander_mv = 0.08;   // wander amplitude at the breathing rate
  double powerline_mv = 0.0;          // 50 Hz interference amplitude
  double block_s = 0.02;              // samples per published block
  static void Describe(config::Schema<EcgConfig>& s);
};

// The POI position sensor: ultrasound imaging, an optical tracker or sonomicrometry.
struct SensorConfig {
  double rate_hz = 34.0;              // frame / sample rate
  double delay_s = 0.111;             // acquisition + processing delay (frame time to availability)
  double delay_jitter_s = 0.0;        // uniform jitter added to the delay
  double noise_mm = 0.1;              // measurement noise sd
  double dropout_probability = 0.0;   // a frame yields no measurement
  double outlier_probability = 0.0;   // a measurement is off by about outlier_mm
  double outlier_mm = 3.0;
  static void Describe(config::Schema<SensorConfig>& s);
};

// An annotated beat time: 'N' a normal (sinus) beat, 'V' a ventricular one (a PVC: no P wave,
// a wide QRS and its own motion), 'A' a supraventricular premature one (normal QRS).
struct AnnotatedBeat {
  double time_s;
  char type;
};

// Arrhythmia episodes: random premature beats on top of the RR process, or the real beat
// sequence of an MIT-BIH record.
struct ArrhythmiaConfig {
  double pvc_probability = 0.0;       // chance that a beat is a premature ventricular contraction
  double pvc_prematurity = 0.35;      // a PVC comes this fraction of RR early, then a compensatory pause
  // A WFDB record (path without extension, relative to the scenario file's folder) whose
  // reference annotations (.atr; the rate from its .hea, else 360 Hz) give the beat times and
  // labels from record_from_s on, replacing the RR process: V, E and F beats are ventricular, A,
  // a, J, S, j and e supraventricular, the rest normal. Empty: the RR process.
  std::string record;
  double record_from_s = 0.0;         // where in the record the scenario starts, s
  // An episode within the RR process: the record's beats begin at this run time (0: they
  // replace the RR process from the start) ...
  double record_at_s = 0.0;
  double record_for_s = 0.0;          // ... and last this long, then the RR process resumes (0: to the end), s
  static void Describe(config::Schema<ArrhythmiaConfig>& s);
};

// The beat sequence of a record (ArrhythmiaConfig::record) from from_s for duration_s, times
// from from_s, labels mapped as above. Throws InputError naming the file on a missing or short
// record.
std::vector<AnnotatedBeat> ReadRecordedBeats(const std::string& record_base, double from_s, double duration_s);

// An episode spliced into the RR process (ArrhythmiaConfig::record_at_s, record_for_s): the
// process's beats before at_s; the episode's (times from its start), its first beat where the
// process's next beat would have come; after for_s of the episode (0: never) the process again,
// its next beat one of its own intervals after the episode's last.
std::vector<AnnotatedBeat> SpliceEpisode(const std::vector<AnnotatedBeat>& rr_process, const std::vector<AnnotatedBeat>& episode,
                                         double at_s, double for_s);

// Reads arrhythmia.record into recorded_beats (a relative record from `base_dir`): what
// LoadScenario does, for a scenario changed after loading. Throws InputError naming the file.
void LoadRecordedBeats(const std::string& base_dir, Scenario* scenario);

enum class PaperTable { kNone, kBowthorpe2016, kBowthorpeMultirate, kBebek2007 };

struct Scenario {
  std::string name = "custom";
  std::string source;                 // the paper and section it reproduces
  PaperTable paper = PaperTable::kNone;  // which paper's table the bench prints beside ours
  std::int64_t seed = 1;
  double duration_s = 60.0;
  double poi_offset_mm = 0.0;         // mean POI position in the robot frame
  HeartConfig heart;
  BreathingConfig breathing;
  ArrhythmiaConfig arrhythmia;
  EcgConfig ecg;
  SensorConfig sensor;
  UltrasoundConfig image;             // the B-mode frames the sensor's ultrasound scanner makes
  haptic::SurgeonScriptConfig surgeon;  // the scripted surgeon (the haptic master's script source)
  // The system it runs under (config/system/NAME.yaml or a path): the loop, the nominal sensor
  // timing and the method the live nodes run. The bench and beatsync-live load it.
  std::string system = "bowthorpe2016-us";
  // The bench's own rows (method files, config/methods/NAME.yaml); empty: the system's method.
  std::vector<std::string> bench_methods;
  // The bench runs the safety monitor's cardiac state machine on the detected waves, and its
  // rows drop the prediction while it is in F (FEEDBACK_ONLY), as the live controllers do.
  bool bench_safety_monitor = false;
  // Filled by LoadScenario from arrhythmia.record (not a key of the file).
  std::vector<AnnotatedBeat> recorded_beats;
  static void Describe(config::Schema<Scenario>& s);
};

// Resolves NAME (config/scenarios/NAME.yaml under config_dir) or a path to a YAML file, then
// applies each "path=value" override and the seed (if seed >= 0). Throws config::ConfigError.
Scenario LoadScenario(const std::string& name_or_file, const std::string& config_dir,
                      const std::vector<std::string>& overrides = {}, std::int64_t seed = -1);

const char* ToString(PaperTable p);

}  // namespace beatsync::sim
