# beatsync-recorder: every topic into one SQLite file per run.
# Every key optional; these are the defaults (beatsync-recorder --print-config). `beatsync-recorder --help` for the options.
topics: []  # topics to record (empty: all but ping)
exclude: []  # topics not to record
host_probe: true  # record the host's stalls into the host_stalls table
host_probe_priority: 90  # SCHED_FIFO priority of the stall probe (0: the recorder's scheduling)
host_stall_ms: 2.0  # a probe wake-up this late is a host stall, ms
bulk_topics: [us/frame]  # topics received on a second participant (every topic of a participant arrives through one shared-memory reception thread: a frame's copies there would hold up the 100 Hz streams)
bulk_priority: 32  # Real-time (SCHED_RR) priority of the bulk participant's threads when the recorder runs real-time (below the control loop's: a frame's copy must not delay the robot)
