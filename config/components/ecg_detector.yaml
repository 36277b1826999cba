# beatsync-ecg-detector: the causal wavelet ECG wave detector (paper 002 sec. II-D), ecg/samples -> ecg/wave.
# Every key optional; these are the defaults (beatsync-ecg-detector --print-config). `beatsync-ecg-detector --help` for the options.
lead: -1  # lead to detect on (-1: the first that arrives)
detector:  # wavelet detector
  refractory_s: 0.2  # minimum QRS-to-QRS interval, s
  pair_window_s: 0.12  # max time between a QRS pair's maxima, s
  threshold_fraction: 0.3  # threshold between noise and signal level
  level_adaptation: 0.125  # EMA weight of a new peak
  t_wave_window_s: 0.36  # a candidate this soon after a QRS may be a T wave
  t_wave_slope_ratio: 0.5  # T wave if its slope is below this fraction
  searchback_rr: 1.66  # search back after this many RR intervals
  searchback_threshold: 0.3  # search-back threshold fraction
  detect_p_and_t: true  # also detect P and T waves
  pt_threshold_fraction: 0.35  # P/T pairs must exceed this fraction of their running level
