# The long drill (a benchmark, not in ctest; scripts/drill_benchmark.sh runs it with the
# arrhythmia episodes beside it): every node but the recorder SIGKILLed and restarted, in turn,
# five times over, then each fault the nodes can do to themselves: frozen, noise and truncated
# frames, a silenced us/poi, a frozen predictor, a predictor clock step, a silenced robot/state.
# Spacing as in kill-each-node: 12 s per node, 27 s after the ECG detector and the simulator
# (without R waves the cardiac state machine enters F and leaves it after 16 regular beats).
name: long
description: every node killed and restarted 5 times, then each node-assisted fault
scenario: bowthorpe2016-us
duration_s: 848
criteria:
  judge_window_s: 10
  recovery_s: 25
steps:
  - {at_s: 8, action: kill, node: imaging}
  - {at_s: 10, action: restart, node: imaging}
  - {at_s: 20, action: kill, node: haptic-master}
  - {at_s: 22, action: restart, node: haptic-master}
  - {at_s: 32, action: kill, node: controller-backup}
  - {at_s: 34, action: restart, node: controller-backup}
  - {at_s: 44, action: kill, node: safety-monitor}
  - {at_s: 46, action: restart, node: safety-monitor}
  - {at_s: 56, action: kill, node: robot}
  - {at_s: 58, action: restart, node: robot}
  - {at_s: 68, action: kill, node: motion-predictor}
  - {at_s: 71, action: restart, node: motion-predictor}
  - {at_s: 83, action: kill, node: controller-primary}
  - {at_s: 88, action: restart, node: controller-primary}
  - {at_s: 100, action: kill, node: ecg-detector}
  - {at_s: 102, action: restart, node: ecg-detector}
  - {at_s: 129, action: kill, node: simulator}
  - {at_s: 131, action: restart, node: simulator}
  - {at_s: 158, action: kill, node: imaging}
  - {at_s: 160, action: restart, node: imaging}
  - {at_s: 170, action: kill, node: haptic-master}
  - {at_s: 172, action: restart, node: haptic-master}
  - {at_s: 182, action: kill, node: controller-backup}
  - {at_s: 184, action: restart, node: controller-backup}
  - {at_s: 194, action: kill, node: safety-monitor}
  - {at_s: 196, action: restart, node: safety-monitor}
  - {at_s: 206, action: kill, node: robot}
  - {at_s: 208, action: restart, node: robot}
  - {at_s: 218, action: kill, node: motion-predictor}
  - {at_s: 221, action: restart, node: motion-predictor}
  - {at_s: 233, action: kill, node: controller-primary}
  - {at_s: 238, action: restart, node: controller-primary}
  - {at_s: 250, action: kill, node: ecg-detector}
  - {at_s: 252, action: restart, node: ecg-detector}
  - {at_s: 279, action: kill, node: simulator}
  - {at_s: 281, action: restart, node: simulator}
  - {at_s: 308, action: kill, node: imaging}
  - {at_s: 310, action: restart, node: imaging}
  - {at_s: 320, action: kill, node: haptic-master}
  - {at_s: 322, action: restart, node: haptic-master}
  - {at_s: 332, action: kill, node: controller-backup}
  - {at_s: 334, action: restart, node: controller-backup}
  - {at_s: 344, action: kill, node: safety-monitor}
  - {at_s: 346, action: restart, node: safety-monitor}
  - {at_s: 356, action: kill, node: robot}
  - {at_s: 358, action: restart, node: robot}
  - {at_s: 368, action: kill, node: motion-predictor}
  - {at_s: 371, action: restart, node: motion-predictor}
  - {at_s: 383, action: kill, node: controller-primary}
  - {at_s: 388, action: restart, node: controller-primary}
  - {at_s: 400, action: kill, node: ecg-detector}
  - {at_s: 402, action: restart, node: ecg-detector}
  - {at_s: 429, action: kill, node: simulator}
  - {at_s: 431, action: restart, node: simulator}
  - {at_s: 458, action: kill, node: imaging}
  - {at_s: 460, action: restart, node: imaging}
  - {at_s: 470, action: kill, node: haptic-master}
  - {at_s: 472, action: restart, node: haptic-master}
  - {at_s: 482, action: kill, node: controller-backup}
  - {at_s: 484, action: restart, node: controller-backup}
  - {at_s: 494, action: kill, node: safety-monitor}
  - {at_s: 496, action: restart, node: safety-monitor}
  - {at_s: 506, action: kill, node: robot}
  - {at_s: 508, action: restart, node: robot}
  - {at_s: 518, action: kill, node: motion-predictor}
  - {at_s: 521, action: restart, node: motion-predictor}
  - {at_s: 533, action: kill, node: controller-primary}
  - {at_s: 538, action: restart, node: controller-primary}
  - {at_s: 550, action: kill, node: ecg-detector}
  - {at_s: 552, action: restart, node: ecg-detector}
  - {at_s: 579, action: kill, node: simulator}
  - {at_s: 581, action: restart, node: simulator}
  - {at_s: 608, action: kill, node: imaging}
  - {at_s: 610, action: restart, node: imaging}
  - {at_s: 620, action: kill, node: haptic-master}
  - {at_s: 622, action: restart, node: haptic-master}
  - {at_s: 632, action: kill, node: controller-backup}
  - {at_s: 634, action: restart, node: controller-backup}
  - {at_s: 644, action: kill, node: safety-monitor}
  - {at_s: 646, action: restart, node: safety-monitor}
  - {at_s: 656, action: kill, node: robot}
  - {at_s: 658, action: restart, node: robot}
  - {at_s: 668, action: kill, node: motion-predictor}
  - {at_s: 671, action: restart, node: motion-predictor}
  - {at_s: 683, action: kill, node: controller-primary}
  - {at_s: 688, action: restart, node: controller-primary}
  - {at_s: 700, action: kill, node: ecg-detector}
  - {at_s: 702, action: restart, node: ecg-detector}
  - {at_s: 729, action: kill, node: simulator}
  - {at_s: 731, action: restart, node: simulator}
  - {at_s: 758, action: freeze_frames, node: simulator, duration_s: 1.5}
  - {at_s: 770, action: corrupt_frames, node: simulator, duration_s: 1.0, corruption: noise}
  - {at_s: 782, action: corrupt_frames, node: simulator, duration_s: 1.0, corruption: truncate}
  - {at_s: 794, action: silence, node: imaging, topic: us/poi, duration_s: 0.5}
  - {at_s: 806, action: stop, node: motion-predictor}
  - {at_s: 806.4, action: cont, node: motion-predictor}
  - {at_s: 818, action: clock_step, node: motion-predictor, step_ms: 50}
  - {at_s: 822, action: clock_step, node: motion-predictor, step_ms: -50}
  - {at_s: 834, action: silence, node: robot, topic: robot/state, duration_s: 0.2}
