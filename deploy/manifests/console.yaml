# The console (beatsync-console) beside a running system: run with its manifest, e.g.
#   beatsync-live --manifest deploy/manifests/single-host.yaml --manifest deploy/manifests/console.yaml
# then open http://127.0.0.1:8765/ (or Foxglove: ws://127.0.0.1:8765). It is an observer: not
# required (its death does not stop the run), best-effort readers. It runs SCHED_FIFO below
# every node of the loop (25; frames at 20, its bulk_priority), for the reason every node does:
# the loop's writers push into its shared-memory ports, and a reception thread preempted while
# it holds one stalls them. A browser on the same host is another matter (docs/results.md,
# "Console"): on a 2-core host it can still make the loop fall behind.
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
    rt_priority: 25
