# A quantization-dominated gyro: an optical gyro whose output is a count of angle
# pulses, so that angle quantization is its largest noise at short tau.
# Q = 0.5 arcsec is generated as white angle noise (IEEE Std 952 quantization term,
# AVAR = 3 Q^2 / tau^2 exactly; docs/theory.md s.2). A real quantizer (quantizer_step)
# would not do here: the white angle noise per sample, N * sqrt(1/fs) = 0.03 arcsec,
# is far below a 1.7 arcsec step, so the quantizer would not dither and its error
# would not be white.
# With N = 0.005 deg/sqrt(h) the Q and N asymptotes cross at tau = 3 Q^2 / N^2 = 8 s;
# B = 0.005 deg/h sets the floor past about 2 h.
# 100 Hz, 1 h.
name: quantization_dominated
description: quantization-dominated optical gyro, 100 Hz, 1 h
sample_rate_hz: 100
duration_s: 3600
seed: 103
flicker: exact
axes:
  - name: x
    noise:
      Q: 0.5 arcsec
      N: 0.005 deg/sqrt(h)
      B: 0.005 deg/h
