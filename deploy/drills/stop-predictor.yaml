# The motion predictor frozen (SIGSTOP), then continued: a 100 ms freeze is ridden through on
# the controllers' horizon (motion/predicted's line is 150 ms); a 400 ms one retracts, and the
# system tracks again once the predictor runs.
name: stop-predictor
description: SIGSTOP of motion-predictor for 100 ms at 10 s and for 400 ms at 16 s
scenario: bowthorpe2016-us
duration_s: 26
steps:
  - {at_s: 10.0, action: stop, node: motion-predictor}
  - {at_s: 10.1, action: cont, node: motion-predictor}
  - {at_s: 16.0, action: stop, node: motion-predictor}
  - {at_s: 16.4, action: cont, node: motion-predictor}
