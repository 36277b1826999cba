# The console (beatsync-console) beside a running system: run with its manifest, e.g.
#   beatsync-live --manifest deploy/manifests/single-host.yaml --manifest deploy/manifests/console.yaml
# then open http://127.0.0.1:8765/ (or Foxglove: ws://127.0.0.1:8765). It is an observer: not
# required (its death does not stop the run), best-effort readers, normal scheduling, and no
# shared memory: its participants talk UDP alone (CONSOLE_DDS_PROFILE; robot_cart_observer when
# it runs on the robot cart of two), so that a writer of the loop never waits on a reception
# thread of the console's that a browser preempted (docs/results.md, "Console"). At SCHED_FIFO
# 25 it starved the browser beside it (the page redrew once a second).
# CONSOLE_ADDRESS is the one address it serves on; a site that wants the view on the cart's
# network names that cart's address here, never 0.0.0.0.
name: console
description: the live web view and Foxglove server
variables:
  - CONSOLE_ADDRESS=127.0.0.1
  - CONSOLE_PORT=8765
  - CONSOLE_DDS_PROFILE=single_host_observer
nodes:
  - name: console
    executable: beatsync-console
    args: [--set, "address=${CONSOLE_ADDRESS}", --set, "port=${CONSOLE_PORT}", --dds-profile, "${CONSOLE_DDS_PROFILE}"]
    role: robot-cart
    required: false
