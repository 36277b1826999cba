# beatsync-ping parameters (every key optional; these are the defaults).
rate_hz: 100.0          # publish rate, Hz
payload_bytes: 64       # payload size per sample, bytes
report_period_s: 1.0    # subscriber progress report period, s
wait_for_readers: 0  # pub, pingpong: start publishing once this many readers matched (0: at once)
wait_for_readers_s: 10.0  # pub, pingpong: ... or after this long, s
