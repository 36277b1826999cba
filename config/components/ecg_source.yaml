# beatsync-ecg-source: a WFDB record (MIT-BIH) played onto ecg/samples.
# Every key optional; these are the defaults (beatsync-ecg-source --print-config). `beatsync-ecg-source --help` for the options.
block_s: 0.02  # duration of one block, s
speed: 1.0  # playback speed (1: real time)
start_s: 0.0  # start this far into the record, s
loop: false  # start over at the end
