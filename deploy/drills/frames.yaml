# The ultrasound image stream goes bad while frames keep coming on time: first frozen (the same
# pixels, fresh stamps), then corrupted (noise, then frames cut short). Imaging must mark every
# such frame invalid from the first; a 150 ms freeze is coasted through on the predictor's
# forecast (max_coast_s 0.3 s); longer faults turn the predictions invalid after max_coast_s,
# the monitor retracts, and the system tracks again once good frames return.
name: frames
description: frozen frames at 10 s (0.15 s) and 13 s (1.5 s), noise at 18 s (1 s), truncated frames at 23 s (1 s)
scenario: bowthorpe2016-us
duration_s: 29
steps:
  - {at_s: 10.0, action: freeze_frames, node: simulator, duration_s: 0.15}
  - {at_s: 13.0, action: freeze_frames, node: simulator, duration_s: 1.5}
  - {at_s: 18.0, action: corrupt_frames, node: simulator, duration_s: 1.0, corruption: noise}
  - {at_s: 23.0, action: corrupt_frames, node: simulator, duration_s: 1.0, corruption: truncate}
