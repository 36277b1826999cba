# The ECG detector killed at the times the long drill kills it (100, 250, 400, 550 and 700 s;
# the same seed's heart, so the same beats), each time restarted 2 s later, and 28 s after the
# last restart for its recovery. Until the monitor leaves TRACKING the template predictor
# forecasts the beat nobody saw, at the predicted RR; at 700 s the real beat came 80 ms later
# than that, and the early forecast of its systole took the tool past the tissue. A benchmark,
# not in ctest; long.yaml has the same kills among the others:
#   build/bin/beatsync-drill deploy/drills/benchmark/kill-ecg-detector.yaml
name: kill-ecg-detector
description: SIGKILL of ecg-detector at the long drill's five times, each restarted 2 s later
scenario: bowthorpe2016-us
duration_s: 730
criteria:
  judge_window_s: 10
  recovery_s: 25
steps:
  - {at_s: 100, action: kill, node: ecg-detector}
  - {at_s: 102, action: restart, node: ecg-detector}
  - {at_s: 250, action: kill, node: ecg-detector}
  - {at_s: 252, action: restart, node: ecg-detector}
  - {at_s: 400, action: kill, node: ecg-detector}
  - {at_s: 402, action: restart, node: ecg-detector}
  - {at_s: 550, action: kill, node: ecg-detector}
  - {at_s: 552, action: restart, node: ecg-detector}
  - {at_s: 700, action: kill, node: ecg-detector}
  - {at_s: 702, action: restart, node: ecg-detector}
