#include "beatsync/simulator/heart.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace beatsync::sim {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kMarginS = 5.0;  // beats and breaths are drawn this far past the duration

// Smooth 0 -> 1 over [a, b] (raised cosine).
double Ramp(double x, double a, double b) {
  if (x <= a) return 0.0;
  if (x >= b) return 1.0;
  return 0.5 - 0.5 * std::cos(std::numbers::pi * (x - a) / (b - a));
}

// Breathing waveform over one breath, phase in [0, 1): inspiration a little shorter than
// expiration, as a fundamental plus a second harmonic.
double BreathShape(double phase) { return std::sin(kTwoPi * phase) + 0.25 * std::sin(2.0 * kTwoPi * phase + 0.5); }
constexpr double kBreathShapeRms = 0.72886898685566255;  // sqrt(0.5 + 0.25^2 / 2)
}  // namespace

std::vector<AnnotatedBeat> DrawRrProcess(const Scenario& sc, std::mt19937_64& rng) {
  const HeartConfig& h = sc.heart;
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  auto rate_at = [&](double t) {
    double rate = h.rate_bpm;
    for (const auto& c : h.rate_changes) {
      if (t < c.t_s) break;
      const double from = rate;
      rate = (c.ramp_s > 0 && t < c.t_s + c.ramp_s) ? from + (c.rate_bpm - from) * (t - c.t_s) / c.ramp_s : c.rate_bpm;
    }
    return rate;
  };
  // Breathing phase for RSA: the same nominal frequency as the breathing motion.
  const double rsa_phase = uniform(rng) * kTwoPi;
  std::vector<AnnotatedBeat> beats;
  double t = uniform(rng) * 60.0 / h.rate_bpm;  // first R wave somewhere in the first beat
  double e = 0.0;
  const double rho = h.hrv.random_correlation;
  while (t < sc.duration_s + kMarginS) {
    const double nominal_rr = 60.0 / rate_at(t);
    e = rho * e + std::sqrt(1.0 - rho * rho) * h.hrv.random_sd_fraction * normal(rng);
    // RSA: RR shortens during inspiration (heart rate up).
    const double rsa = -h.hrv.rsa_fraction * std::sin(kTwoPi * sc.breathing.rate_hz * t + rsa_phase);
    const double rr = std::max(0.25, nominal_rr * (1.0 + rsa) * (1.0 + e));
    beats.push_back({t, 'N'});
    if (!beats.empty() && sc.arrhythmia.pvc_probability > 0 && uniform(rng) < sc.arrhythmia.pvc_probability) {
      // A premature ventricular beat, then the compensatory pause: the next sinus beat comes
      // when it would have come without the PVC.
      beats.push_back({t + rr * (1.0 - sc.arrhythmia.pvc_prematurity), 'V'});
      t += 2.0 * rr;
    } else {
      t += rr;
    }
  }
  return beats;
}

HeartSimulator::HeartSimulator(const Scenario& scenario) : scenario_(scenario) {
  std::mt19937_64 rng(static_cast<std::uint64_t>(scenario.seed) * 0x9E3779B97F4A7C15ULL + 1);
  const ArrhythmiaConfig& a = scenario.arrhythmia;
  const bool episode = a.record_at_s > 0 || a.record_for_s > 0;
  std::vector<AnnotatedBeat> times;
  if (scenario.recorded_beats.empty()) times = DrawRrProcess(scenario, rng);
  else if (!episode) times = scenario.recorded_beats;
  else times = SpliceEpisode(DrawRrProcess(scenario, rng), scenario.recorded_beats, a.record_at_s, a.record_for_s);
  beats_.reserve(times.size());
  for (std::size_t i = 0; i < times.size(); ++i) {
    Beat b;
    b.r_time_s = times[i].time_s;
    b.type = times[i].type;
    b.rr_s = i + 1 < times.size() ? times[i + 1].time_s - times[i].time_s : 60.0 / scenario.heart.rate_bpm;
    beats_.push_back(b);
  }
  BuildTemplate();
  DrawBeatVariation(rng);
  DrawBreaths(rng);
}

HeartSimulator::HeartSimulator(const Scenario& scenario, const std::vector<AnnotatedBeat>& times)
    : scenario_(scenario) {
  std::mt19937_64 rng(static_cast<std::uint64_t>(scenario.seed) * 0x9E3779B97F4A7C15ULL + 1);
  for (std::size_t i = 0; i < times.size(); ++i) {
    Beat b;
    b.r_time_s = times[i].time_s;
    b.type = times[i].type;
    b.rr_s = i + 1 < times.size() ? times[i + 1].time_s - times[i].time_s : 60.0 / scenario.heart.rate_bpm;
    beats_.push_back(b);
  }
  BuildTemplate();
  DrawBeatVariation(rng);
  DrawBreaths(rng);
}

void HeartSimulator::BuildTemplate() {
  const BeatMotionConfig& m = scenario_.heart.motion;
  reference_rr_s_ = 60.0 / scenario_.heart.rate_bpm;
  systole_fraction_ = std::clamp(m.systole_s / reference_rr_s_, 0.15, 0.6);
  const double fs = systole_fraction_;
  // The motion of a point on the ventricular wall over one beat (phase from motion onset):
  // a small dip in isovolumic contraction, the ejection stroke, rapid relaxation in early
  // diastole, slow diastasis, and the atrial kick just before the next beat.
  auto shape = [fs](double p) {
    const double contraction = -0.05 * std::sin(std::numbers::pi * std::clamp(p / (0.15 * fs), 0.0, 1.0));
    const double ejection = Ramp(p, 0.12 * fs, fs);
    const double relaxation = 0.72 * Ramp(p, fs, fs + 0.22);
    const double diastasis = 0.12 * Ramp(p, fs + 0.22, 0.82);
    const double atrial = 0.10 * std::sin(std::numbers::pi * std::clamp((p - 0.84) / 0.14, 0.0, 1.0));
    return contraction + ejection - relaxation - diastasis + atrial;
  };
  // Harmonics 1..H by DFT of the shape on a fine grid (the truncation makes it smooth).
  const int grid = 4096;
  const int harmonics = m.harmonics;
  template_.assign(static_cast<std::size_t>(harmonics) + 1, {0.0, 0.0});
  for (int k = 0; k < grid; ++k) {
    const double p = static_cast<double>(k) / grid;
    const double v = shape(p);
    for (int h = 1; h <= harmonics; ++h)
      template_[static_cast<std::size_t>(h)] += v * std::exp(std::complex<double>(0.0, -kTwoPi * h * p));
  }
  for (auto& c : template_) c *= 2.0 / grid;
  // Normalise to unit peak-to-peak (or to the RMS asked for).
  double lo = 1e9, hi = -1e9, sq = 0.0;
  for (int k = 0; k < grid; ++k) {
    const double v = EvalShape(template_, static_cast<double>(k) / grid);
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    sq += v * v;
  }
  for (auto& c : template_) c /= (hi - lo);
  const double rms_unit = std::sqrt(sq / grid) / (hi - lo);
  scale_mm_ = m.rms_mm > 0 ? m.rms_mm / rms_unit : m.peak_to_peak_mm;
  baseline_ = EvalShape(template_, 0.0);
  breathing_scale_mm_ = scenario_.breathing.rms_mm / kBreathShapeRms;
}

void HeartSimulator::DrawBeatVariation(std::mt19937_64& rng) {
  const BeatMotionConfig& m = scenario_.heart.motion;
  std::normal_distribution<double> normal(0.0, 1.0);
  for (Beat& b : beats_) {
    b.amplitude = std::max(0.2, 1.0 + m.amplitude_sd * normal(rng));
    b.shape = template_;
    for (std::size_t h = 1; h < b.shape.size(); ++h) {
      const double gain = 1.0 + m.shape_sd * normal(rng);
      const double phase = m.shape_sd * normal(rng);
      b.shape[h] *= gain * std::exp(std::complex<double>(0.0, phase));
    }
    // A premature ventricular beat fills less and contracts abnormally: smaller, wider stroke.
    if (b.type == 'V') {
      b.amplitude *= 0.6;
      for (std::size_t h = 1; h < b.shape.size(); ++h)
        b.shape[h] *= std::exp(std::complex<double>(0.0, 0.3 * static_cast<double>(h)));
    }
  }
}

void HeartSimulator::DrawBreaths(std::mt19937_64& rng) {
  const BreathingConfig& br = scenario_.breathing;
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  double t = -uniform(rng) / br.rate_hz;
  while (t < scenario_.duration_s + kMarginS) {
    breath_onsets_.push_back(t);
    t += std::max(0.5, (1.0 + br.rate_sd_fraction * normal(rng)) / br.rate_hz);
  }
  breath_onsets_.push_back(t);
}

double HeartSimulator::EvalShape(const std::vector<std::complex<double>>& c, double phase) const {
  // Re(sum c_h e^{i h a}): the harmonics by rotation from one sin/cos (angle addition).
  const std::complex<double> step = std::polar(1.0, kTwoPi * phase);
  std::complex<double> rot = step;
  double v = 0.0;
  for (std::size_t h = 1; h < c.size(); ++h) {
    v += (c[h] * rot).real();
    rot *= step;
  }
  return v;
}

double HeartSimulator::TemplateAt(double phase) const { return EvalShape(template_, phase); }

int HeartSimulator::BeatIndexAt(double t_s) const {
  auto it = std::upper_bound(beats_.begin(), beats_.end(), t_s,
                             [](double t, const Beat& b) { return t < b.r_time_s; });
  return static_cast<int>(it - beats_.begin()) - 1;
}

double HeartSimulator::ScheduledRateBpm(double t) const {
  double rate = scenario_.heart.rate_bpm;
  for (const auto& c : scenario_.heart.rate_changes) {
    if (t < c.t_s) break;
    rate = (c.ramp_s > 0 && t < c.t_s + c.ramp_s) ? rate + (c.rate_bpm - rate) * (t - c.t_s) / c.ramp_s : c.rate_bpm;
  }
  return rate;
}

double HeartSimulator::BreathingMm(double t_s, double* phase) const {
  auto it = std::upper_bound(breath_onsets_.begin(), breath_onsets_.end(), t_s);
  if (it == breath_onsets_.begin() || it == breath_onsets_.end()) {
    *phase = 0.0;
    return 0.0;
  }
  const double start = *(it - 1);
  const double p = (t_s - start) / (*it - start);
  *phase = p;
  return breathing_scale_mm_ * BreathShape(p);
}

int HeartSimulator::MotionAt(double t_s, double breath_phase, double* phase, double* gain, double* carry_mm) const {
  const double emd = scenario_.heart.motion.emd_s;
  *carry_mm = 0.0;
  // The motion of beat n runs from its onset O_n = R_n + emd to O_{n+1}.
  const int motion_beat = BeatIndexAt(t_s - emd);
  if (motion_beat < 0) return -1;
  const Beat& b = beats_[static_cast<std::size_t>(motion_beat)];
  const double tau = t_s - (b.r_time_s + emd);
  // Breathing modulates the heartbeat's amplitude (paper 002 sec. I-B, after Cuvillon 2005).
  *gain = scale_mm_ * (1.0 + scenario_.breathing.amplitude_modulation * std::sin(kTwoPi * breath_phase));
  if (scenario_.heart.motion.diastole == DiastoleTiming::kStretched) {
    const double duration = b.rr_s;
    // Systole keeps roughly its duration (scaling with sqrt(RR), as QT does); diastole absorbs the rest.
    const double ts = std::min(systole_fraction_ * reference_rr_s_ * std::sqrt(duration / reference_rr_s_),
                               0.8 * duration);
    const double fs = systole_fraction_;
    *phase = tau < ts ? fs * tau / ts : fs + (1.0 - fs) * (tau - ts) / (duration - ts);
    return motion_beat;
  }
  *phase = PacedPhase(motion_beat, tau);
  // A beat cut short (the next one came before its motion ended) leaves the wall where it was;
  // this beat's contraction starts from there, the handed-over offset fading over its systole.
  if (motion_beat > 0) {
    const Beat& prev = beats_[static_cast<std::size_t>(motion_beat - 1)];
    const double cut_phase = PacedPhase(motion_beat - 1, prev.rr_s);
    if (cut_phase < 1.0) {
      const double left = prev.amplitude * (EvalShape(prev.shape, cut_phase) - EvalShape(prev.shape, 0.0));
      *carry_mm = *gain * left * (1.0 - Ramp(tau, 0.0, PacedSystoleS(motion_beat)));
    }
  }
  return motion_beat;
}

double HeartSimulator::PacedSystoleS(int beat) const {
  // The pace is the previous RR's: what the heart has when the beat starts (the first beat: its own).
  const double pace = beats_[static_cast<std::size_t>(beat > 0 ? beat - 1 : beat)].rr_s;
  return std::min(systole_fraction_ * reference_rr_s_ * std::sqrt(pace / reference_rr_s_), 0.8 * pace);
}

double HeartSimulator::PacedPhase(int beat, double tau) const {
  const Beat& b = beats_[static_cast<std::size_t>(beat)];
  const double pace = beats_[static_cast<std::size_t>(beat > 0 ? beat - 1 : beat)].rr_s;
  const double ts = PacedSystoleS(beat);
  const double fs = systole_fraction_;
  // Systole, relaxation and diastasis at the pace's rate.
  auto free_phase = [&](double t) { return t < ts ? fs * t / ts : fs + (1.0 - fs) * (t - ts) / (pace - ts); };
  // The atrial kick (the template's last part) follows the next beat's P wave, so it ends at the
  // next beat's motion onset and lasts what it lasts at the pace; the diastasis holds until it
  // starts. A ventricular beat has no P wave: the motion runs on until that beat cuts it.
  constexpr double kDiastasisEnd = 0.82;
  const bool next_has_p = beat + 1 < static_cast<int>(beats_.size()) && beats_[static_cast<std::size_t>(beat) + 1].type != 'V';
  if (!next_has_p) return std::min(free_phase(tau), 1.0);
  const double atrial_s = (1.0 - kDiastasisEnd) * (pace - ts) / (1.0 - fs);
  const double atrial_start = std::max(0.0, b.rr_s - atrial_s);
  if (tau < atrial_start) return std::min(free_phase(tau), kDiastasisEnd);
  const double from = std::min(free_phase(atrial_start), kDiastasisEnd);
  return std::min(1.0, from + (1.0 - from) * (tau - atrial_start) / (b.rr_s - atrial_start));
}

HeartTruth HeartSimulator::At(double t_s) const {
  HeartTruth out;
  double breath_phase = 0.0;
  out.breathing_mm = BreathingMm(t_s, &breath_phase);
  double phase = 0.0, gain = 0.0, carry_mm = 0.0;
  const int motion_beat = MotionAt(t_s, breath_phase, &phase, &gain, &carry_mm);
  if (motion_beat >= 0) {
    const Beat& b = beats_[static_cast<std::size_t>(motion_beat)];
    const double g = baseline_ + b.amplitude * (EvalShape(b.shape, phase) - EvalShape(b.shape, 0.0));
    out.heartbeat_mm = gain * g + carry_mm;
  } else {
    out.heartbeat_mm = scale_mm_ * baseline_;
  }
  out.poi_mm = scenario_.poi_offset_mm + out.heartbeat_mm + out.breathing_mm;

  const double emd = scenario_.heart.motion.emd_s;
  const int beat = BeatIndexAt(t_s);
  if (beat >= 0) {
    const Beat& b = beats_[static_cast<std::size_t>(beat)];
    out.beat_index = beat;
    out.last_r_s = b.r_time_s;
    out.rr_s = b.rr_s;
    const double since_r = t_s - b.r_time_s;
    out.beat_phase = std::clamp(since_r / b.rr_s, 0.0, 0.999999);
    out.arrhythmia = b.type != 'N';
    const double ts = systole_fraction_ * reference_rr_s_ * std::sqrt(b.rr_s / reference_rr_s_);
    const double p_wave = b.rr_s - 0.16 * std::sqrt(b.rr_s);  // P wave of the next beat (see ecg.cpp)
    if (out.arrhythmia) out.state = CardiacState::kIrregularity;
    else if (since_r < emd + 0.05) out.state = CardiacState::kIsovolumicContraction;
    else if (since_r < emd + ts) out.state = CardiacState::kEjection;
    else if (since_r < emd + ts + 0.08) out.state = CardiacState::kIsovolumicRelaxation;
    else if (since_r < p_wave) out.state = CardiacState::kVentricularFilling;
    else out.state = CardiacState::kAtrialSystole;
  }
  return out;
}

PoiRegressor HeartSimulator::RegressorAt(double t_s) const {
  // heartbeat = gain (baseline + sum_h Re(z_h (e^{i h 2 pi phase} - 1))), as in At().
  PoiRegressor r;
  double breath_phase = 0.0;
  const double breathing = BreathingMm(t_s, &breath_phase);
  double phase = 0.0, gain = 0.0, carry_mm = 0.0;
  r.motion_beat = MotionAt(t_s, breath_phase, &phase, &gain, &carry_mm);
  r.breathing_mm = breathing;
  if (r.motion_beat < 0) {
    r.offset_mm = scenario_.poi_offset_mm + breathing + scale_mm_ * baseline_;
    return r;
  }
  // The wall position a cut-short beat handed over is the previous beat's, known by now.
  r.offset_mm = scenario_.poi_offset_mm + breathing + gain * baseline_ + carry_mm;
  const std::size_t harmonics = template_.size() - 1;
  r.row.resize(2 * harmonics);
  for (std::size_t h = 1; h <= harmonics; ++h) {
    const double a = kTwoPi * static_cast<double>(h) * phase;
    r.row[2 * (h - 1)] = gain * (std::cos(a) - 1.0);
    r.row[2 * (h - 1) + 1] = -gain * std::sin(a);
  }
  return r;
}

std::vector<double> HeartSimulator::BeatCoefficients(int beat) const {
  const Beat& b = beats_.at(static_cast<std::size_t>(beat));
  std::vector<double> z(2 * (b.shape.size() - 1));
  for (std::size_t h = 1; h < b.shape.size(); ++h) {
    const std::complex<double> c = b.amplitude * b.shape[h];
    z[2 * (h - 1)] = c.real();
    z[2 * (h - 1) + 1] = c.imag();
  }
  return z;
}

BeatCoefficientPrior HeartSimulator::CoefficientPrior(int beat) const {
  // z_h = a g_h e^{i phi_h} c_h (DrawBeatVariation), a ~ N(1, amplitude_sd), g_h ~ N(1, shape_sd),
  // phi_h ~ N(0, shape_sd): mean c_h e^{-shape_sd^2 / 2}; about it, dz_h = c_h (da + dg_h + i dphi_h),
  // so the amplitude moves every harmonic along c_h together and each harmonic moves on its own
  // by shape_sd |c_h| in every direction. A premature ventricular beat is c_h scaled and turned.
  const BeatMotionConfig& m = scenario_.heart.motion;
  const bool ventricular = beats_.at(static_cast<std::size_t>(beat)).type == 'V';
  const std::size_t harmonics = template_.size() - 1, n = 2 * harmonics;
  std::vector<std::complex<double>> c(harmonics + 1);
  for (std::size_t h = 1; h <= harmonics; ++h) {
    c[h] = template_[h];
    if (ventricular) c[h] *= 0.6 * std::exp(std::complex<double>(0.0, 0.3 * static_cast<double>(h)));
  }
  BeatCoefficientPrior p;
  p.mean.resize(n);
  p.covariance.assign(n * n, 0.0);
  const double mean_factor = std::exp(-0.5 * m.shape_sd * m.shape_sd);
  std::vector<double> direction(n);
  for (std::size_t h = 1; h <= harmonics; ++h) {
    direction[2 * (h - 1)] = c[h].real();
    direction[2 * (h - 1) + 1] = c[h].imag();
    p.mean[2 * (h - 1)] = mean_factor * c[h].real();
    p.mean[2 * (h - 1) + 1] = mean_factor * c[h].imag();
  }
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) p.covariance[i * n + j] = m.amplitude_sd * m.amplitude_sd * direction[i] * direction[j];
  for (std::size_t h = 1; h <= harmonics; ++h) {
    const double v = std::norm(c[h]) * m.shape_sd * m.shape_sd;
    p.covariance[(2 * (h - 1)) * n + 2 * (h - 1)] += v;
    p.covariance[(2 * (h - 1) + 1) * n + 2 * (h - 1) + 1] += v;
  }
  return p;
}

double ToolStartMm(const HeartSimulator& heart, const Scenario& scenario) {
  return heart.PoiMm(0) + scenario.surgeon.initial_offset_mm;
}

}  // namespace beatsync::sim
