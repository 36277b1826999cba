# beatsync-robot: the robot drive (simulated continuous plant), robot/command -> robot/state, with a local watchdog.
# Every key optional; these are the defaults (beatsync-robot --print-config). `beatsync-robot --help` for the options.
plant: ""  # plant file (empty: the system's loop.plant)
mode: track  # track (follow robot/command) or excitation (sysid experiment) (track, excitation)
rate_hz: 0.0  # robot/state rate, Hz (0: the control rate)
watchdog_s: 0.05  # retract after this long without a command, s
follow_safety_mode: true  # follow commands only in safety mode TRACKING
retract_distance_m: 0.01  # retract this far back, m
hold_bandwidth_hz: 2.0  # local position loop bandwidth, Hz
max_command_age_s: 0.1  # a robot/command computed on a robot/state older than this when it arrives is not applied, s
initial_position_m: 0.0  # sim backend: where the simulated tool starts, m
seed: 1  # sim backend: encoder noise seed
excitation:  # system-identification experiment (mode excitation)
  kind: multisine  # excitation signal (chirp, multisine, prbs)
  amplitude_a: 0.3  # peak excitation current, A
  f_min_hz: 0.5  # lowest frequency, Hz
  f_max_hz: 40.0  # highest frequency, Hz
  duration_s: 60.0  # experiment length, s
  prbs_bit_s: 0.005  # PRBS bit length, s
  multisine_lines: 30  # multisine frequency lines
  hold_gain_a_per_m: 20.0  # stabilising position gain, A/m
  seed: 1  # PRBS seed
