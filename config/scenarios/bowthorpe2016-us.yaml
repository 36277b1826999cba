# Bowthorpe & Tavakoli, IEEE RA-L 2016 (paper 000), sec. V and Table I.
# 1-DOF voice-coil tool under ultrasound: 10 mm peak-to-peak, 64 bpm, images at 34 Hz,
# 170 ms acquisition + processing + upsampling delay, control at 100 Hz, GPC with
# lambda = 3e-5, delta = 1, d = 2, N_u = 5. Paper: MAE 1.27 mm, ISE 3.17 mm^2, PTE 7.18 mm.
name: bowthorpe2016-us
source: paper 000 (Bowthorpe & Tavakoli 2016) sec. V, Table I
paper: bowthorpe2016
seed: 1
duration_s: 60
heart:
  rate_bpm: 64
  motion:
    peak_to_peak_mm: 10
# The paper's heart was a mechanical cam replaying one clinical trajectory: no breathing.
breathing:
  rms_mm: 0
  amplitude_modulation: 0
sensor:
  rate_hz: 34
  # 170 ms in all minus the cubic upsampler's two frames (2 / 34 Hz = 58.8 ms).
  delay_s: 0.1112
  # 4.5 cm deep 640x480 image: about 0.09 mm per pixel.
  noise_mm: 0.1
surgeon:
  # The user study: move the tool toward the moving tissue, hold, deploy, withdraw a little.
  initial_offset_mm: -20
  moves:
    - {t_s: 1, target_mm: -4, move_s: 2.5}
    - {t_s: 20, target_mm: -2, move_s: 1.5}
    - {t_s: 35, target_mm: -5, move_s: 2.0}
    - {t_s: 48, target_mm: -3, move_s: 1.5}

# The system it runs under: the loop (plant, control rate, horizon), the nominal sensor
# timing and the method the live nodes run (config/system/bowthorpe2016-us.yaml).
system: bowthorpe2016-us
# The bench's own rows beside the paper's (config/methods/).
bench_methods: [gpc-ecg-template, lq-mpc-ecg-template]
