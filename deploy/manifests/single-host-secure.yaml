# single-host.yaml with DDS-Security: every node authenticates with its own certificate, may
# write only its own topics, and robot/command, safety/mode and surgeon/command are encrypted
# (deploy/security/make-keystore.sh; docs/operations.md, "Security"). A participant without a
# certificate of the keystore's authority cannot join.
#   deploy/security/make-keystore.sh init /etc/beatsync/keystore
#   beatsync-launch deploy/manifests/single-host-secure.yaml --var KEYSTORE=/etc/beatsync/keystore
#   beatsync-live --manifest deploy/manifests/single-host-secure.yaml --var KEYSTORE=...
name: single-host-secure
description: beatsync on one host with DDS-Security (authentication, access control, encryption)
base: single-host.yaml
# Normal scheduling: with DDS-Security and every node at SCHED_FIFO, the nodes' real-time threads
# took both cores of a 2-core host and the recorder could not record or stop in time
# (docs/results.md, "Security").
real_time: false
environment:
  # Each node joins as its --name in the keystore (DIR/nodes/NAME/security.xml).
  - BEATSYNC_SECURITY_DIR=${KEYSTORE}
variables:
  - KEYSTORE=/etc/beatsync/keystore
  - MANIFEST=single-host-secure
