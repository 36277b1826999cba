# Our method on a 2 kHz loop (paper 002's sonomicrometry setup): the ECG-locked beat template
# and receding-horizon LQ tracking over paper 002's 50-step horizon (25 ms). Weights as for the
# 100 Hz loop (lq-mpc-ecg-template.yaml). Input limits are the plant file's.
label: LQ-MPC, ECG-template
description: ECG-locked beat template + receding-horizon LQ tracking, paper 002's 50-step horizon
estimator:
  kind: beat_template
law:
  law: rhmpc
  rhmpc:
    horizon: 50
    q_output: 1.0e+7
    q_rest: 0
    r: 1
