# beatsync-simulator: the simulated world (heart, ECG, B-mode frames, truth) on DDS.
# Every key optional; these are the defaults (beatsync-simulator --print-config). `beatsync-simulator --help` for the options.
truth_rate_hz: 0.0  # sim/truth rate, Hz (0: the control rate)
poi_source: image  # image (us/frame) or direct (us/poi from the sensor model) (image, direct)
publish_ecg: true  # publish ecg/samples
ecg_lead: 0  # lead number in ecg/samples
render_priority: 2  # Real-time (SCHED_RR) priority of the frame renderer when the simulator runs real-time: below every node's loop, above a starting node's (beatsync/common/realtime_start.hpp), which at normal scheduling delayed frames by 250 ms (0: normal scheduling)
