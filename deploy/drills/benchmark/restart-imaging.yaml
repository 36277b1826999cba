# Imaging killed and restarted eight times, 10 s apart, 2 s down each time: how fast a restarted
# imaging node tracks again (docs/results.md, "Failover drills", "Imaging restarted in quick
# succession": a restarted imaging node sometimes published no us/poi at all until it was
# killed again).
name: restart-imaging
description: imaging killed and restarted eight times
scenario: bowthorpe2016-us
duration_s: 90
criteria:
  judge_window_s: 4
  recovery_s: 8
steps:
  - {at_s: 8, action: kill, node: imaging}
  - {at_s: 10, action: restart, node: imaging}
  - {at_s: 18, action: kill, node: imaging}
  - {at_s: 20, action: restart, node: imaging}
  - {at_s: 28, action: kill, node: imaging}
  - {at_s: 30, action: restart, node: imaging}
  - {at_s: 38, action: kill, node: imaging}
  - {at_s: 40, action: restart, node: imaging}
  - {at_s: 48, action: kill, node: imaging}
  - {at_s: 50, action: restart, node: imaging}
  - {at_s: 58, action: kill, node: imaging}
  - {at_s: 60, action: restart, node: imaging}
  - {at_s: 68, action: kill, node: imaging}
  - {at_s: 70, action: restart, node: imaging}
  - {at_s: 78, action: kill, node: imaging}
  - {at_s: 80, action: restart, node: imaging}
