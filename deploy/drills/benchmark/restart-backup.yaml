# The backup controller, which writes nothing the loop needs while the primary runs, killed and
# restarted three times, 10 s apart: a restart of a node the loop does not miss should not
# disturb the loop (docs/results.md, "Failover drills", LB4: it retracted 0.2-0.6 s after most
# such restarts in the long benchmark).
name: restart-backup
description: the backup controller killed and restarted three times
scenario: bowthorpe2016-us
duration_s: 38
criteria:
  judge_window_s: 6
  recovery_s: 25
steps:
  - {at_s: 8, action: kill, node: controller-backup}
  - {at_s: 10, action: restart, node: controller-backup}
  - {at_s: 18, action: kill, node: controller-backup}
  - {at_s: 20, action: restart, node: controller-backup}
  - {at_s: 28, action: kill, node: controller-backup}
  - {at_s: 30, action: restart, node: controller-backup}
