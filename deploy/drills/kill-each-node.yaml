# Each node of the loop killed in turn (SIGKILL) and restarted 2 s later: the monitor must
# detect each loss (the safety monitor's own: the robot retracts by itself), the tool stay off
# the tissue, nothing of the surviving writers be lost, and the system track again by itself
# after each restart. The ECG detector and the simulator go last, 27 s apart: without R waves
# the cardiac state machine enters F (a missing QRS), and it leaves F after 16 regular beats.
name: kill-each-node
description: SIGKILL and restart of every node but the recorder, one at a time
scenario: bowthorpe2016-us
duration_s: 120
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
  - {at_s: 68, action: kill, node: ecg-detector}
  - {at_s: 70, action: restart, node: ecg-detector}
  - {at_s: 95, action: kill, node: simulator}
  - {at_s: 97, action: restart, node: simulator}
