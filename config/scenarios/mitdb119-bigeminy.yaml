# Real arrhythmia: the beat sequence of MIT-BIH record 119 (ventricular bigeminy and trigeminy)
# from 8:40 for 150 s: 25 s of sinus rhythm, then bigeminy for 105 s, 20 normal beats, and
# bigeminy again. The heart beats at the record's R-wave times; its PVCs have no P wave, a wide
# QRS and their own motion (the simulator's ventricular beat). Otherwise the heart, sensor and
# loop of bowthorpe2016-us. The bench and beatsync-live run the safety monitor's cardiac state
# machine: FEEDBACK_ONLY (prediction off) while it is in F.
name: mitdb119-bigeminy
source: MIT-BIH Arrhythmia Database record 119 (PhysioNet), 520-670 s; the loop of paper 000
seed: 1
duration_s: 150
heart:
  rate_bpm: 69
  motion:
    peak_to_peak_mm: 10
    # A beat relaxes at the pace of the RR before it; an early PVC cuts it short (not a motion
    # stretched over each beat's own, future, RR).
    diastole: paced
breathing:
  rms_mm: 0
  amplitude_modulation: 0
arrhythmia:
  record: ../../tests/data/mitdb/119
  record_from_s: 520
sensor:
  rate_hz: 34
  delay_s: 0.1112
  noise_mm: 0.1
surgeon:
  initial_offset_mm: -20
  moves:
    - {t_s: 1, target_mm: -4, move_s: 2.5}
    - {t_s: 20, target_mm: -3, move_s: 1.5}
system: bowthorpe2016-us
bench_safety_monitor: true
