# Bebek & Cavusoglu, IEEE T-RO 2007 (paper 002), sec. II-B and V, Table I.
# Porcine heart at ~120 bpm with breathing at 0.37 Hz (breathing RMS 2.86 mm, heartbeat RMS
# 4.18 mm, peak 12.1 mm from the mean, RMS 5.1 mm), ECG, position sensed by sonomicrometry at
# 257 Hz, control at 2 kHz, receding horizon of 50 steps (25 ms), sixth-order offset correction.
# Table I (56 s, simulation): RMS 0.295 mm exact reference, 0.726 mm previous cycle, 0.533 mm with ECG.
name: bebek2007-ecg
source: paper 002 (Bebek & Cavusoglu 2007) sec. II-B, V, Table I
paper: bebek2007
seed: 1
duration_s: 56
heart:
  rate_bpm: 120
  motion:
    rms_mm: 4.18
    # At 120 bpm systole takes a larger share of the beat.
    systole_s: 0.22
breathing:
  rate_hz: 0.37
  rms_mm: 2.86
  amplitude_modulation: 0.1
ecg:
  sample_rate_hz: 257
sensor:
  rate_hz: 257
  # Sonomicrometry: time-of-flight, no image processing; one sample of transport delay.
  delay_s: 0.0039
  # 24 um resolution, 250 um absolute accuracy.
  noise_mm: 0.05
surgeon:
  # The robot follows the heart; no surgeon offset.
  initial_offset_mm: 0

# The system it runs under: the loop (plant, control rate, horizon), the nominal sensor
# timing and the method the live nodes run (config/system/bebek2007-ecg.yaml).
system: bebek2007-ecg
