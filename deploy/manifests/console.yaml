# The console (beatsync-console) beside a running system: run with its manifest, e.g.
#   beatsync-live --manifest deploy/manifests/single-host.yaml --manifest deploy/manifests/console.yaml
# then open http://127.0.0.1:8765/ (or Foxglove: ws://127.0.0.1:8765). It is an observer: not
# required (its death does not stop the run), best-effort readers, normal scheduling. At
# SCHED_FIFO 25 (below every node of the loop) the loop fell behind far more often with a
# browser on the same 2-core host (docs/results.md, "Console"), for a reason not yet known.
# CONSOLE_ADDRESS is the one address it serves on; a site that wants the view on the cart's
# network names that cart's address here, never 0.0.0.0.
name: console
description: the live web view and Foxglove server
variables:
  - CONSOLE_ADDRESS=127.0.0.1
  - CONSOLE_PORT=8765
nodes:
  - name: console
    executable: beatsync-console
    args: [--set, "address=${CONSOLE_ADDRESS}", --set, "port=${CONSOLE_PORT}"]
    role: robot-cart
    required: false
