# beatsync-recorder: every topic into one SQLite file per run.
# Every key optional; these are the defaults (beatsync-recorder --print-config). `beatsync-recorder --help` for the options.
topics: []  # topics to record (empty: all but ping)
exclude: []  # topics not to record
