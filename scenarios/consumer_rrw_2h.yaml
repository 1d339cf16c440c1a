# consumer_ramp_2h.yaml without its ramp: the same N, B and K over 2 h at 100 Hz, where
# the random walk's rising line ends the curve. A fit that took that line for a ramp
# would report an R the truth does not have: the scenario counts such spurious R
# (docs/validation.md, "The ramp from the record").
name: consumer_rrw_2h
description: consumer-grade MEMS gyro, random walk at the longest taus, no ramp, 100 Hz, 2 h
sample_rate_hz: 100
duration_s: 7200
seed: 106
flicker: exact
axes:
  - name: x
    noise:
      N: 0.3 deg/sqrt(h)
      B: 8 deg/h
      K: 20 deg/h/sqrt(h)
