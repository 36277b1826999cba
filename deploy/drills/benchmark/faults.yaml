# Each fault the nodes can do to themselves, one after the other (the fault section of
# long.yaml, alone: there a latched ESTOP from the ECG detector's kill came first): frozen,
# scrambled and truncated frames, a silenced us/poi, a frozen predictor, a predictor clock step,
# a silenced robot/state.
name: faults
description: each node-assisted fault in turn, 12 s apart
scenario: bowthorpe2016-us
duration_s: 100
criteria:
  judge_window_s: 10
  recovery_s: 10
steps:
  - {at_s: 10, action: freeze_frames, node: simulator, duration_s: 1.5}
  - {at_s: 22, action: corrupt_frames, node: simulator, duration_s: 1.0, corruption: noise}
  - {at_s: 34, action: corrupt_frames, node: simulator, duration_s: 1.0, corruption: truncate}
  - {at_s: 46, action: silence, node: imaging, topic: us/poi, duration_s: 0.5}
  - {at_s: 58, action: stop, node: motion-predictor}
  - {at_s: 58.4, action: cont, node: motion-predictor}
  - {at_s: 70, action: clock_step, node: motion-predictor, step_ms: 50}
  - {at_s: 74, action: clock_step, node: motion-predictor, step_ms: -50}
  - {at_s: 86, action: silence, node: robot, topic: robot/state, duration_s: 0.2}
