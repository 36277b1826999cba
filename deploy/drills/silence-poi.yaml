# The imaging node's us/poi falls silent while the node runs on (a stuck writer): 50 ms is
# ridden through (us/poi's line is its 100 ms deadline); 500 ms retracts, and the system tracks
# again once the measurements return.
name: silence-poi
description: us/poi silent for 0.05 s at 10 s and for 0.5 s at 14 s
scenario: bowthorpe2016-us
duration_s: 22
steps:
  - {at_s: 10.0, action: silence, node: imaging, topic: us/poi, duration_s: 0.05}
  - {at_s: 14.0, action: silence, node: imaging, topic: us/poi, duration_s: 0.5}
