# The ECG-locked beat template feeding paper 000's GPC (lambda = 3e-5, delta = 1, d = 2,
# N_u = 5: paper 000 sec. V), so that the estimate and the law can be compared apart.
label: GPC, ECG-template
description: ECG-locked beat template + GPC on the CARIMA model (paper 000 eq. 1-15)
estimator:
  kind: beat_template
law:
  law: gpc
  gpc:
    d: 2
    nu: 5
    lambda: 3.0e-5
    delta: 1
