# A real arrhythmia begins mid-run: 15 s of MIT-BIH record 119 from 9:04.5 (a normal beat, then
# PVCs among sinus beats: 545.3, 550.8 and 556.3 s) spliced into the simulated heart's sinus
# rhythm at 10 s. The episode starts on the record's normal beat, which takes the place of the
# heart's next one, so that the first PVC comes as early as it did in the record. The monitor must drop the
# prediction (FEEDBACK_ONLY) within a few beats, the tool never past the tissue, and TRACKING
# come back by itself after the episode (the cardiac state machine's recovery beats). The
# heart's beats relax at the pace of the RR before them (diastole: paced), so that an early PVC
# cuts a beat short as a real one does, instead of the whole beat being squeezed before it came.
name: arrhythmia
description: MIT-BIH 119, 544.5-559.5 s of the record (three PVCs), at 10 s for 15 s
scenario: bowthorpe2016-us
scenario_sets: [heart.motion.diastole=paced]
duration_s: 45
steps:
  - {at_s: 10.0, action: arrhythmia, node: simulator, record: ../../tests/data/mitdb/119, record_from_s: 544.5, duration_s: 15}
