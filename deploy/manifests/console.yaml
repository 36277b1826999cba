# The console (beatsync-console) beside a running system: run with its manifest, e.g.
#   beatsync-live --manifest deploy/manifests/single-host.yaml --manifest deploy/manifests/console.yaml
# then open http://127.0.0.1:8765/ (or Foxglove: ws://127.0.0.1:8765). It is an observer: not
# required (its death does not stop the run), best-effort readers. It runs SCHED_FIFO below
# every node of the loop (25; frames at 20, its bulk_priority) but above the browser: a Fast
# DDS reception thread of its own preempted while it holds its shared-memory port stalls the
# writers on that port (the simulator's frames, the imaging node's POI); at normal scheduling,
# a browser starting beside it made us/poi half a second stale and the monitor retract.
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
