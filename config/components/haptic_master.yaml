# beatsync-haptic-master: the surgeon's offset (script, replay, evdev) on surgeon/command.
# Every key optional; these are the defaults (beatsync-haptic-master --print-config). `beatsync-haptic-master --help` for the options.
source: script  # where the offset comes from (script, replay, evdev)
rate_hz: 0.0  # surgeon/command rate, Hz (0: the control rate)
lead_s: 0.002  # publish this long before each tick, s
replay_path: ""  # recording to replay (source replay)
evdev:  # input device (source evdev)
  device: ""  # input device, /dev/input/eventN
  axis_code: 1  # absolute axis code (linux/input-event-codes.h)
  center: 0.0  # axis value of the initial offset
  mm_per_count: 0.01  # offset per axis count, mm
  initial_offset_mm: -20.0  # offset at the axis centre, mm
  min_offset_mm: -40.0  # lowest offset, mm
  max_offset_mm: 5.0  # highest offset, mm
  engage_key: -1  # key to hold to engage (-1: always)
script:  # scripted surgeon (source script)
  initial_offset_mm: -20.0  # tool offset from the POI at t = 0, mm
  moves:  # approach, hold and purposeful moves
    []
script_file: ""  # script file replacing `script` (source script)
