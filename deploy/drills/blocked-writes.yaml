# A node whose DDS writes wait, as a Fast DDS 2.9 write does for 1 s when it meets the
# shared-memory port of a process killed while holding the port's lock (docs/results.md, "A
# write that waits"). The robot's control loop must not wait with it: its state goes silent,
# the monitor retracts, and the robot's own loop keeps the tool out of the tissue. The primary
# controller's held commands are a stopped owner's: the standby takes over.
name: blocked-writes
description: every write of the robot held for 1 s at 10 s; every write of the primary controller held for 1 s at 18 s
scenario: bowthorpe2016-us
duration_s: 26
steps:
  - {at_s: 10.0, action: block_writes, node: robot, duration_s: 1.0}
  - {at_s: 18.0, action: block_writes, node: controller-primary, duration_s: 1.0}
