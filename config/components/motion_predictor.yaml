# beatsync-motion-predictor: upsampling and prediction of the POI motion, us/poi + ecg/wave -> motion/predicted.
# Every key optional; these are the defaults (beatsync-motion-predictor --print-config). `beatsync-motion-predictor --help` for the options.
horizon_steps: 0  # predicted samples after now (0: the law's + 2)
rate_hz: 0.0  # publication rate, Hz (0: the control rate)
lead_s: 0.002  # publish this long before each control tick, s
max_coast_s: 0.3  # the prediction is valid only this long after the last valid us/poi arrived (0: no limit), s
