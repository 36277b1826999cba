# A node's system clock steps 50 ms ahead (an NTP step on its host), and back 4 s later.
# The motion predictor stamps its predictions with its own clock: they come from the future, and
# the monitor retracts on the first one; stepped back, the system tracks again by itself. The
# primary controller stamps its commands with the robot state's stamp, so its clock does not
# matter to the loop: the step is ridden through with the tracking error as it was.
name: clock-step
description: motion-predictor's clock +50 ms at 12 s and back at 16 s; controller-primary's +50 ms at 22 s and back at 25 s
scenario: bowthorpe2016-us
duration_s: 29
steps:
  - {at_s: 12.0, action: clock_step, node: motion-predictor, step_ms: 50}
  - {at_s: 16.0, action: clock_step, node: motion-predictor, step_ms: -50}
  - {at_s: 22.0, action: clock_step, node: controller-primary, step_ms: 50}
  - {at_s: 25.0, action: clock_step, node: controller-primary, step_ms: -50}
