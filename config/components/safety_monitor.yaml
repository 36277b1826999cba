# beatsync-safety-monitor: stream liveness/deadlines and the cardiac phase, safety/mode + heart/state.
# Every key optional; these are the defaults (beatsync-safety-monitor --print-config). `beatsync-safety-monitor --help` for the options.
watch: [us/poi, ecg/wave, motion/predicted, robot/state, robot/command, surgeon/command]  # topics that must be alive and in deadline to track
require_valid: [motion/predicted]  # watched topics whose samples must also be valid (motion/predicted: a prediction without measurements)
latch: false  # a fault keeps RETRACT until restart
recovery_s: 1.0  # unlatched: every stream clean this long before tracking resumes, s
ride_through_s: 0.04  # a missed deadline retracts once the stream is this long silent (0: at once), s
publish_rate_hz: 10.0  # periodic publication rate, Hz
cardiac:  # cardiac phase from the ECG waves
  isovolumic_contraction_s: 0.05  # A after the R wave, s
  t_wave_end_s: 0.08  # ejection ends this long after the T peak, s
  isovolumic_relaxation_s: 0.08  # C duration, s
  rr_tolerance: 0.2  # irregular above this relative RR deviation
  rr_history: 8  # beats in the running median
