# Paper 002's setup (Bebek & Cavusoglu, IEEE T-RO 2007, sec. V): the PHANToM axis at 2 kHz, the
# POI sensed by sonomicrometry at 257 Hz (3.9 ms), a 50-step prediction horizon.
name: bebek2007-ecg
description: PHANToM axis at 2 kHz, sonomicrometry at 257 Hz, 50-step horizon (paper 002 sec. V)
loop:
  plant: phantom-axis
  control_rate_hz: 2000
  horizon_steps: 50
  tracking_start_s: 5
sensor:
  rate_hz: 257
  delay_s: 0.0039
method: lq-mpc-ecg-template-2khz
