# Bowthorpe & Tavakoli, "Physiological organ motion prediction and compensation based on
# multi-rate, delayed, and unregistered measurements" (paper 001), sec. IV and Table III.
# Optical tracker at 20 Hz with ~105 ms acquisition delay (~180 ms in all), 10 mm
# peak-to-peak, 63 bpm rising to 66 bpm at t = 10 s, control at 100 Hz, proportional gain 0.2.
name: bowthorpe-multirate
source: paper 001 (Bowthorpe & Tavakoli) sec. IV, Table III
paper: bowthorpe-multirate
seed: 1
duration_s: 40
heart:
  rate_bpm: 63
  rate_changes:
    - {t_s: 10, rate_bpm: 66, ramp_s: 0}
  motion:
    peak_to_peak_mm: 10
# A mechanical cam again: no breathing.
breathing:
  rms_mm: 0
  amplitude_modulation: 0
sensor:
  rate_hz: 20
  delay_s: 0.105
  # Micron Tracker HX60: sub-0.1 mm static noise on a marker.
  noise_mm: 0.05
surgeon:
  # Pericardiocentesis: approach the sac, hold, a purposeful move closer at 9 s and back.
  initial_offset_mm: -15
  moves:
    - {t_s: 1, target_mm: -6, move_s: 2}
    - {t_s: 9, target_mm: -3, move_s: 1}
    - {t_s: 15, target_mm: -6, move_s: 1.5}

# The system it runs under: the loop (plant, control rate, horizon), the nominal sensor
# timing and the method the live nodes run (config/system/bowthorpe-multirate.yaml).
system: bowthorpe-multirate
# The bench's own rows beside the paper's (config/methods/).
bench_methods: [p-ecg-template, lq-mpc-ecg-template]
