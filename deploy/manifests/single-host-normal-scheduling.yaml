# single-host.yaml with every node at normal scheduling (no SCHED_FIFO, no locked memory): a
# host without the privilege, or the open system beside single-host-secure.yaml, which runs
# so (scripts/security_cost.sh compares them).
name: single-host-normal-scheduling
description: beatsync on one host, every node at normal scheduling
base: single-host.yaml
real_time: false
variables:
  - MANIFEST=single-host-normal-scheduling
