# Our method on a 100 Hz loop: the ECG-locked beat template (docs/algorithms.md, "ECG template")
# predicts the POI; receding-horizon LQ tracking (paper 002 eq. 4-16) follows it 20 control
# periods ahead: with the voice coil's 20 ms drive delay a shorter horizon cannot act in time
# (docs/results.md). Q2 = 1e7 per m^2 against R = 1 per A^2: chosen on seed 99's
# exact-reference row (docs/results.md). Input limits are the plant file's.
label: LQ-MPC, ECG-template
description: ECG-locked beat template + receding-horizon LQ tracking, 20-period horizon
estimator:
  kind: beat_template
  beat_template:
    # The image tracker's rare large errors (0.8 mm against a 0.1 mm sd, on the fast strokes)
    # are left out of the fits unless the next frame confirms them (docs/results.md).
    outlier_gate_sd: 4
law:
  law: rhmpc
  rhmpc:
    horizon: 20
    q_output: 1.0e+7
    q_rest: 0
    r: 1
