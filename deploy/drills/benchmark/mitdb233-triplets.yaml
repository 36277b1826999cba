# An MIT-BIH episode mid-run (a benchmark, with long.yaml; scripts/drill_benchmark.sh): 15 s of
# record 233 from 1343.7 s, PVCs, couplets and triplets,
# spliced into the simulated heart's sinus rhythm at 10 s, its first beat a normal one in place
# of the heart's next. The monitor must drop the
# prediction within a few beats, the tool stay off the tissue, and TRACKING come back by
# itself after the episode. Beats relax at the pace of the RR before them (diastole: paced).
name: mitdb233-triplets
description: MIT-BIH 233, 1343.7-1358.7 s of the record, at 10 s for 15 s
scenario: bowthorpe2016-us
scenario_sets: [heart.motion.diastole=paced]
duration_s: 55
steps:
  - {at_s: 10.0, action: arrhythmia, node: simulator, record: ../../../tests/data/mitdb/233, record_from_s: 1343.7, duration_s: 15}
