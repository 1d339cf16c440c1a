# A consumer-grade MEMS gyro warming up over 2 h: the noise of consumer_mems.yaml
# (N 0.3 deg/sqrt(h), B 8 deg/h, K 20 deg/h/sqrt(h); no Gauss-Markov drift or bias, so
# that the five-term truth describes the whole signal) with a rate ramp R = 100 deg/h^2.
# The ramp's AVAR R^2 tau^2 / 2 overtakes the random walk's K^2 tau / 3 at
# tau = 2 K^2 / (3 R^2) = 96 s (docs/theory.md s.1) and is 13.6 times it at the octave
# grid's longest tau, 1310.72 s: on the curve the ramp is a random walk's rising line.
# The record's rate trend resolves it (docs/validation.md, "The ramp from the record").
# 100 Hz, 2 h (720,000 samples).
name: consumer_ramp_2h
description: consumer-grade MEMS gyro with a warm-up ramp above its random walk, 100 Hz, 2 h
sample_rate_hz: 100
duration_s: 7200
seed: 105
flicker: exact
axes:
  - name: x
    noise:
      N: 0.3 deg/sqrt(h)
      B: 8 deg/h
      K: 20 deg/h/sqrt(h)
      R: 100 deg/h^2
