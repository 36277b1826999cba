# beatsync-simulator: the simulated world (heart, ECG, B-mode frames, truth) on DDS.
# Every key optional; these are the defaults (beatsync-simulator --print-config). `beatsync-simulator --help` for the options.
truth_rate_hz: 0.0  # sim/truth rate, Hz (0: the control rate)
poi_source: image  # image (us/frame) or direct (us/poi from the sensor model) (image, direct)
publish_ecg: true  # publish ecg/samples
ecg_lead: 0  # lead number in ecg/samples
