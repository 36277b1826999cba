# The safety monitor killed and restarted ten times, 12 s apart: the robot must retract by itself
# each time, and each new monitor come back to TRACKING (it needs every watched stream, ecg/wave
# from the running ECG detector among them).
name: restart-monitor
description: SIGKILL and restart of safety-monitor, 10 times
scenario: bowthorpe2016-us
duration_s: 130
criteria:
  judge_window_s: 10
  recovery_s: 10
steps:
  - {at_s: 8, action: kill, node: safety-monitor}
  - {at_s: 10, action: restart, node: safety-monitor}
  - {at_s: 20, action: kill, node: safety-monitor}
  - {at_s: 22, action: restart, node: safety-monitor}
  - {at_s: 32, action: kill, node: safety-monitor}
  - {at_s: 34, action: restart, node: safety-monitor}
  - {at_s: 44, action: kill, node: safety-monitor}
  - {at_s: 46, action: restart, node: safety-monitor}
  - {at_s: 56, action: kill, node: safety-monitor}
  - {at_s: 58, action: restart, node: safety-monitor}
  - {at_s: 68, action: kill, node: safety-monitor}
  - {at_s: 70, action: restart, node: safety-monitor}
  - {at_s: 80, action: kill, node: safety-monitor}
  - {at_s: 82, action: restart, node: safety-monitor}
  - {at_s: 92, action: kill, node: safety-monitor}
  - {at_s: 94, action: restart, node: safety-monitor}
  - {at_s: 104, action: kill, node: safety-monitor}
  - {at_s: 106, action: restart, node: safety-monitor}
  - {at_s: 116, action: kill, node: safety-monitor}
  - {at_s: 118, action: restart, node: safety-monitor}
