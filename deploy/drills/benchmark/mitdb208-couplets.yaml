# An MIT-BIH episode mid-run (a benchmark, with long.yaml; scripts/drill_benchmark.sh): 15 s of
# record 208 from 461.8 s, ventricular couplets in bigeminy (NVV),
# spliced into the simulated heart's sinus rhythm at 10 s, its first beat a normal one in place
# of the heart's next. The monitor must drop the
# prediction within a few beats, the tool stay off the tissue, and TRACKING come back by
# itself after the episode. Beats relax at the pace of the RR before them (diastole: paced).
name: mitdb208-couplets
description: MIT-BIH 208, 461.8-476.8 s of the record, at 10 s for 15 s
scenario: bowthorpe2016-us
scenario_sets: [heart.motion.diastole=paced]
duration_s: 55
steps:
  - {at_s: 10.0, action: arrhythmia, node: simulator, record: ../../../tests/data/mitdb/208, record_from_s: 461.8, duration_s: 15}
