# beatsync-imaging: the POI tracker (paper 000 sec. IV-A) and its frame source.
# Every key optional; these are the defaults. `beatsync-imaging --help` for the options.
source: topic            # topic (us/frame), file (a video or image sequence), v4l2 (a capture device)
source_path: ""          # file path or /dev/videoN for file and v4l2
source_latency_s: 0.0    # acquisition-to-capture latency of a file or device source
axis_offset_mm: 0.0      # robot-frame position = registered axis position - this
calibration_file: ""     # a scanner calibration file (registration + axis_offset_mm) replacing both
tracker:
  threshold: 100
  tool_angle_deg: 25.0
  arc_deg: 45.0
  stride: 3
  robust_fit: true
  subpixel: true
  min_frame_change: 0.05  # a frame this close to the one before (mean absolute, grey levels) is a repeat: invalid (0: off)
  min_neighbour_correlation: 0.3  # a frame whose neighbouring pixels correlate less is not an image (random bytes): invalid (-1: off)
