# beatsync-safety-monitor: streams, limits and the cardiac state machine -> safety/mode; ECG waves -> heart/state.
# Every key optional; these are the defaults (beatsync-safety-monitor --print-config). `beatsync-safety-monitor --help` for the options.
watch: [us/poi, ecg/wave, motion/predicted, robot/state, robot/command, surgeon/command]  # topics that must be alive and in deadline to track
require_valid: [motion/predicted]  # watched topics whose samples must also be valid (motion/predicted: a prediction without measurements)
latch: false  # a fault keeps RETRACT until restart
recovery_s: 1.0  # unlatched: every stream clean this long before tracking resumes, s
ride_through_s: 0.04  # a missed deadline retracts once the stream is this long silent (0: at once), s
ride_through_topics:  # per topic, the gap ridden through instead of ride_through_s
  - topic: motion/predicted  # a watched topic
    gap_s: 0.15  # its gaps up to this long are ridden through, s
  - topic: surgeon/command  # a watched topic
    gap_s: 0.15  # its gaps up to this long are ridden through, s
  - topic: us/poi  # a watched topic
    gap_s: 0.1  # its gaps up to this long are ridden through, s
resume_beats: 2  # after a retraction, QRS seen with every input healthy again before following (0: none)
publish_rate_hz: 10.0  # periodic publication rate, Hz
cardiac:  # the cardiac state machine (paper 002 Fig. 8) on the ECG waves
  isovolumic_contraction_s: 0.05  # A -> B this long after the R wave without an aortic-valve sensor, s
  t_wave_end_s: 0.08  # B -> C this long after the T peak without a sensor, s
  isovolumic_relaxation_s: 0.08  # C -> D after this without a mitral-valve sensor, s
  rr_history: 8  # beats in the running median RR
  min_rr_s: 0.25  # a shorter RR is out of bounds, s
  max_rr_s: 2.5  # a longer RR is out of bounds, s
  premature_fraction: 0.15  # premature: RR below (1 - this) x the median RR
  late_fraction: 0.35  # late: RR above (1 + this) x the median RR
  rr_change_fraction: 0.35  # sudden change: |RR - previous RR| above this x the median RR
  wide_qrs_ratio: 0.0  # a QRS this many times the median regular width is ventricular (0: off)
  min_template_match: 0.75  # a QRS correlating less with the dominant beat's shape is abnormal (-1: off)
  missing_qrs_rr: 2.0  # no QRS for this many median RR: a missing beat (0: off)
  overdue_latency_beats: 64  # a beat without a QRS by the late limit plus the longest latency of this many recent QRS is late now (0: at its QRS only)
  overdue_margin_s: 0.03  # ... plus this margin, s
  cancel_when_qrs_regular: true  # an episode begun by an overdue or missing QRS ends when that QRS comes and is regular
  t_required: false  # a QRS before the last beat's T wave is out of sequence
  p_required: false  # a QRS without a P wave since the T wave is out of sequence
  settle_beats: 40  # regular beats in a row, at a rate other than before the episode, that end F
  recovery_beats: 16  # regular beats in a row that end F
limits:  # the limits checked on every sample received
  max_future_s: 0.005  # a stamp this far after now is from the future, s
  max_age_s: 0.5  # a sample acquired longer ago is stale, s
  tissue_margin_m: 0.0015  # the tool may not pass the predicted POI by more, m
  max_tracking_error_m: 0.01  # |tool - (POI + surgeon offset)| above this while tracking is a fault, m
  tracking_error_after_s: 5.0  # the tracking-error bound applies once tracking has lasted this long, s
  max_current_a: 3.05  # |command current| above this is a fault, A
  max_slew_a_per_s: 0.0  # command change faster than this is a fault, A/s (0: off; the laws here step rail to rail in a period)
  min_slew_interval_s: 0.01  # the slew is measured over at least this (the control period), s
forecast:  # the measured POI against the forecast the loop followed when it was acquired
  max_error_m: 0.003  # |measured POI - the forecast for its acquisition| above this while tracking stops the prediction, m (0: off)
  recover_error_m: 0.0015  # the forecast is right again once every error is at most this ...
  recover_s: 2.0  # ... for this long, s
  max_forecast_age_s: 0.05  # a measurement acquired longer after the newest forecast is not judged, s
  history_s: 1.0  # forecasts kept, s
command_writers: [controller-primary, controller-backup]  # the participants (node names) whose robot/command it accepts; any other writer retracts
