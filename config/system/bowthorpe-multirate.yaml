# Paper 001's setup (Bowthorpe & Tavakoli, sec. IV): the voice-coil tool at 100 Hz, the POI
# sensed at 20 Hz with about 105 ms acquisition delay (about 180 ms in all with the upsampler).
name: bowthorpe-multirate
description: voice-coil tool at 100 Hz, POI at 20 Hz, 105 ms acquisition delay (paper 001 sec. IV)
loop:
  plant: voice-coil
  control_rate_hz: 100
  horizon_steps: 5
  tracking_start_s: 5
sensor:
  rate_hz: 20
  delay_s: 0.105
method: lq-mpc-ecg-template
