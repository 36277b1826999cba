# The hot standby: SIGKILL the primary controller mid-run; the backup's commands must reach the
# robot within 3 control periods, with no jump above the law's own steps and the tracking error
# within 2x its running p99. Then the primary comes back and takes the command again (its
# ownership strength is the higher).
name: kill-primary
description: SIGKILL of controller-primary at 12 s, restarted at 17 s
scenario: bowthorpe2016-us
duration_s: 24
steps:
  - {at_s: 12.0, action: kill, node: controller-primary}
  - {at_s: 17.0, action: restart, node: controller-primary}
