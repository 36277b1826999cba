# The ECG-locked beat template feeding paper 001's proportional law (gain 0.2 A/mm, paper 001
# sec. IV), so that the estimate and the law can be compared apart.
label: P, ECG-template
description: ECG-locked beat template + proportional control (paper 001 Fig. 2)
estimator:
  kind: beat_template
law:
  law: proportional
  gain_a_per_mm: 0.2
