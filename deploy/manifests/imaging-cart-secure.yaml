# imaging-cart.yaml with DDS-Security (as single-host-secure.yaml): both carts' nodes hold
# identities of one keystore's authorities. Each cart needs only its own nodes' folders of
# DIR/nodes/ and the public files of DIR (never DIR/private/; docs/operations.md, "Security").
#   beatsync-launch deploy/manifests/imaging-cart-secure.yaml --epoch-ns N --var KEYSTORE=/etc/beatsync/keystore
name: imaging-cart-secure
description: beatsync's imaging cart with DDS-Security
base: imaging-cart.yaml
# Normal scheduling: with DDS-Security and every node at SCHED_FIFO, the nodes' real-time threads
# took both cores of a 2-core host and the recorder could not record or stop in time
# (docs/results.md, "Security").
real_time: false
environment:
  - BEATSYNC_SECURITY_DIR=${KEYSTORE}
variables:
  - KEYSTORE=/etc/beatsync/keystore
  - MANIFEST=two-carts-secure
