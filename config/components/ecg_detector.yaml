# beatsync-ecg-detector: the causal wavelet ECG wave detector (paper 002 sec. II-D), ecg/samples -> ecg/wave.
# Every key optional; these are the defaults (beatsync-ecg-detector --print-config). `beatsync-ecg-detector --help` for the options.
lead: -1  # lead to detect on (-1: the first that arrives)
use_second_lead: true  # fill the beats the lead misses from the blocks' second lead, when they carry one
detector:  # wavelet detector
  refractory_s: 0.2  # minimum QRS-to-QRS interval, s
  pair_window_s: 0.12  # max time between a QRS pair's maxima, s
  threshold_fraction: 0.3  # threshold between noise and signal level
  partner_fraction: 0.6  # a QRS pair's weaker maximum needs this fraction of the threshold
  lone_fraction: 0.05  # ... or this fraction of the strong one (a nearly monophasic QRS; 0: off)
  lone_strength: 1.2  # ... when the strong one is this many times the signal level
  level_adaptation: 0.125  # EMA weight of a new peak
  t_wave_window_s: 0.36  # a candidate this soon after a QRS may be a T wave
  t_wave_slope_ratio: 0.5  # T wave if its slope is below this fraction
  searchback_rr: 1.66  # search back after this many RR intervals
  searchback_threshold: 0.3  # search-back threshold fraction
  slow_ratio: 0.45  # hold a candidate slower than this (fine- over QRS-scale slope) in case a faster one follows
  small_fraction: 0.6  # hold a candidate smaller than this fraction of the signal level
  slow_hold_s: 0.3  # how long a slow or small candidate is held, s
  replace_ratio: 2.0  # a held candidate is replaced by one this many times faster
  early_rr: 0.85  # hold a candidate earlier than this fraction of RR; a later one nearer the expected beat replaces it (0: off)
  regular_spread: 2.0  # the rhythm is regular when the last 8 RR lie within this fraction of their mean
  on_time_amplitude: 0.5  # a later pair replacing an early one must be this large relative to it
  on_time_slope: 0.8  # ... and this steep at the fine scale relative to it
  replace_amplitude: 1.5  # a held candidate is replaced by one this many times larger
  revise_amplitude: 1.0  # a pair this many times larger inside the refractory period revises the QRS just reported (0: off)
  revise_slope: 1.2  # ... when it is also this many times steeper at the fine scale
  detect_p_and_t: true  # also detect P and T waves
  pt_threshold_fraction: 0.35  # P/T pairs must exceed this fraction of their running level
two_lead:  # two-lead detection
  decide_after_s: 0.45  # a second-lead QRS is decided this long after it, s (the primary's reports come by then)
  match_s: 0.15  # QRS of the two leads this close are one beat, s
  max_wait_rr: 1.5  # a second-lead QRS waits for the primary's next beat at most this many RR
  min_rr_fraction: 0.6  # a filled beat lies at least this fraction of RR from every beat reported
  rhythm_tolerance: 0.45  # ... and within this fraction of RR of one RR after the last beat before it
  min_precision: 1.0  # fraction of the second lead's recent QRS the primary also had, while beating
  size_ratio: 2.0  # a filled QRS is within this factor of the second lead's typical QRS size (0: any size)
  quality_beats: 16  # the second lead's agreement is judged over this many primary beats
  min_agreement: 0.8  # fraction of those the second lead must have seen before it may fill a beat
