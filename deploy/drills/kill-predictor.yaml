# The motion predictor dies: the monitor must retract within motion/predicted's line plus its
# deadline, the tool never past the tissue; restarted, the system tracks again by itself.
name: kill-predictor
description: SIGKILL of motion-predictor at 10 s, restarted at 13 s
scenario: bowthorpe2016-us
duration_s: 24
steps:
  - {at_s: 10.0, action: kill, node: motion-predictor}
  - {at_s: 13.0, action: restart, node: motion-predictor}
