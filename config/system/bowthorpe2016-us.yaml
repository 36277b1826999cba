# Paper 000's setup (Bowthorpe & Tavakoli, IEEE RA-L 2016, sec. V): the voice-coil tool at
# 100 Hz under ultrasound at 34 Hz with 170 ms in all (acquisition + processing 111.2 ms, and the
# cubic upsampler's two frames, 2 / 34 Hz = 58.8 ms). The scenario of the same name simulates it.
name: bowthorpe2016-us
description: voice-coil tool at 100 Hz, ultrasound at 34 Hz, 170 ms delay (paper 000 sec. V)
loop:
  plant: voice-coil
  control_rate_hz: 100
  # GPC costs the output over N1 = d + 1 .. N2 = d + N_u = 7 steps: predictions are judged that far.
  horizon_steps: 7
  tracking_start_s: 5
sensor:
  rate_hz: 34
  delay_s: 0.1112
method: lq-mpc-ecg-template
