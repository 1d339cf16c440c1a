# A MEMS gyro warming up: a rate ramp R = 60 deg/h^2 on top of its noise.
# AVAR of the ramp is R^2 tau^2 / 2 (IEEE Std 952; docs/theory.md s.1), i.e. ADEV
# R tau / sqrt(2): 7.1 deg/h at tau = 600 s, above the 0.664 B = 6.6 deg/h floor, so the
# +1 slope shows in the last octaves of a 2 h record.
# 100 Hz, 2 h.
name: rate_ramp
description: MEMS gyro with a rate ramp (warm-up drift), 100 Hz, 2 h
sample_rate_hz: 100
duration_s: 7200
seed: 104
flicker: exact
axes:
  - name: x
    noise:
      N: 0.5 deg/sqrt(h)
      B: 10 deg/h
      R: 60 deg/h^2
