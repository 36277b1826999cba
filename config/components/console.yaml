# beatsync-console: the live web view and Foxglove WebSocket server (docs/console.md).
# Every key optional; these are the defaults (beatsync-console --print-config). `beatsync-console --help` for the options.
address: 127.0.0.1  # the one IP address it serves on (127.0.0.1: this machine only; a site that wants the view on its network names the cart's address, never 0.0.0.0 by default)
port: 8765  # HTTP and WebSocket port (0: any free one, logged)
topics: []  # topics to serve (empty: all but ping and clock/*)
exclude: []  # topics not to serve
bulk_topics: [us/frame]  # topics read on a second participant, so that encoding a frame never holds up the 100 Hz streams
bulk_priority: 20  # Real-time (SCHED_RR) priority of the bulk participant's threads when the console runs real-time (below its other threads: a frame's JPEG must not delay the small streams)
max_rate_hz: 100.0  # each channel at most this many messages a second
frame_rate_hz: 30.0  # us/frame at most this many a second
frame_max_width: 320  # frames are downscaled to this width, px
jpeg_quality: 75  # frames' JPEG quality
nodes_rate_hz: 5.0  # console/nodes (per-node health) this many times a second
client_queue_kib: 2048  # a client's data messages are dropped while its send queue holds this much, KiB
client_drop_kib: 8192  # a client whose send queue passes this anyway is disconnected, KiB
