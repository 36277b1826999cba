# Every node's writes but the recorder's held for 1 s at once: the freeze LB5 met at an imaging
# kill (docs/results.md, "A write that waits"), where every node's writes waited on the
# shared-memory port of the killed process. What this drill is for is the robot: its loop must
# not wait (it retracts on its own watchdog, the tool off the tissue). Criteria that time what
# other nodes publish fail here by design, since those nodes' writes are what is held: the
# standby's takeover, the monitor's publication, the detection of streams the monitor names
# only once its own writes go on. The verdict is FAIL; read the robot's step.
name: all-blocked
description: every node's writes but the recorder's held for 1 s at 12 s
scenario: bowthorpe2016-us
duration_s: 22
steps:
  - {at_s: 12.0, action: block_writes, node: controller-primary, duration_s: 1.0}
  - {at_s: 12.0, action: block_writes, node: controller-backup, duration_s: 1.0}
  - {at_s: 12.0, action: block_writes, node: motion-predictor, duration_s: 1.0}
  - {at_s: 12.0, action: block_writes, node: haptic-master, duration_s: 1.0}
  - {at_s: 12.0, action: block_writes, node: imaging, duration_s: 1.0}
  - {at_s: 12.0, action: block_writes, node: safety-monitor, duration_s: 1.0}
  - {at_s: 12.0, action: block_writes, node: ecg-detector, duration_s: 1.0}
  - {at_s: 12.0, action: block_writes, node: simulator, duration_s: 1.0}
  - {at_s: 12.0, action: block_writes, node: robot, duration_s: 1.0}
